/*
 * vgpu_plugin.h: the C ABI of vgpu-bench renderer plugins, versions 1 and 2.
 *
 * A C plugin is a shared library exporting one function,
 *
 *     const void *vgpu_plugin_entry(void);
 *
 * that returns a pointer to a static table: a `vgpu_plugin_v2` (or, from older plugins, a
 * `vgpu_plugin_v1`). The host reads `abi_version` and `struct_size` first and refuses a table
 * of a version it does not read, naming the versions it reads. Later versions of a table only
 * append fields, so `struct_size` tells the host which fields exist.
 *
 * Version 2 gives the renderer either the host's display list (`VGPU_INPUT_SCENE`: resolved
 * paths, paints, strokes, layers, clips, masks and images as plain C structs below) or the SVG
 * source (`VGPU_INPUT_SVG`), init options (font folders, system fonts, generic families,
 * backend), knobs, counters, device properties, an error from `create`, and a declared pixel
 * format (RGBA8 or BGRA8, straight or premultiplied, any row stride): the host converts after
 * the timed readback.
 *
 * The contract (both versions):
 * - Call order: create, init once, then per scene prepare followed by any number of render,
 *   read_pixels and stats calls; prepare may come again (another scene, size or knobs; every
 *   measured dry frame is a prepare plus a render). read_pixels does not follow every render.
 *   destroy ends the instance.
 * - Threads: every call of one instance comes from the same thread, one at a time.
 * - Lifetimes: everything the host passes (scene, SVG bytes, strings, options, knob values) is
 *   read-only and valid until the next `prepare` of that instance (or `destroy`); the table,
 *   its strings and everything `info` points to must stay valid for the life of the process.
 *   The pixels `read_pixels` hands out must stay valid until the next call on the instance.
 * - Output size: draw the scene canvas (`width` x `height` CSS px, the SVG's intrinsic size,
 *   viewBox already applied by the host for display-list input) scaled to the output size
 *   asked for, x and y apart (the host keeps the aspect ratio when it picks the size). A
 *   plugin that reads SVG source scales the SVG's own size the same way.
 * - Errors: a failing call returns a VGPU_ERR_* code and writes one lowercase line, without a
 *   trailing period, into `err->message`. VGPU_ERR_UNSUPPORTED's message is shown as
 *   written after `unsupported: ` ("needs blend:hue", "scenes wider than 8192 px").
 * - No unwinding: no C++ exception and no Rust panic may leave a call (catch them and return
 *   VGPU_ERR_INTERNAL). One that escapes kills the worker; the host reads the message from
 *   the worker's stderr and records `panicked: ...`, but the instance is gone.
 * - Every call runs in a worker process of its own: a crash costs that worker, and the host
 *   records it.
 *
 * Build:  cc -shared -fPIC -O2 -I plugin-api/include my_renderer.c -o libmy_renderer.so
 * Use:    drop the .so into plugins/ and run `host list`, then `host run --plugin NAME`.
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#ifndef VGPU_PLUGIN_H
#define VGPU_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The newest table version; a v1 plugin names VGPU_C_ABI_V1. */
#define VGPU_C_ABI_VERSION 2u
#define VGPU_C_ABI_V1 1u

/* Return codes of every call that can fail. */
#define VGPU_OK 0
#define VGPU_ERR_UNSUPPORTED 1  /* the scene or setting is outside what it draws */
#define VGPU_ERR_INVALID_INPUT 2
#define VGPU_ERR_DEVICE 3       /* no device, lost device */
#define VGPU_ERR_INTERNAL 4

/* Renderer kinds. */
#define VGPU_KIND_CPU 0u
#define VGPU_KIND_GPU 1u

/* Where a failing call explains itself: a NUL-terminated message, cut to fit. */
typedef struct vgpu_error {
    char message[512];
} vgpu_error;

typedef struct vgpu_plugin_v1 {
    uint32_t abi_version;  /* VGPU_C_ABI_V1 */
    uint32_t struct_size;  /* sizeof(vgpu_plugin_v1) */

    const char *name;      /* short unique name, used on the command line */
    const char *version;   /* the renderer's own version */
    uint32_t kind;         /* VGPU_KIND_CPU or VGPU_KIND_GPU */
    /* Space-separated names of every feature it draws correctly, as `host list -v` prints
     * them ("fill:nonzero stroke paint:linear-gradient"; the table is in plugin-api's guide).
     * Scenes that use others are recorded as unsupported and never reach it. */
    const char *features;

    /* One instance. NULL means it could not be created. */
    void *(*create)(void);
    void (*destroy)(void *self);
    /* Devices and resources, once per instance. */
    int (*init)(void *self, vgpu_error *err);
    /* One scene at one output size: `svg` is the source (not NUL-terminated), `base_dir` the
     * folder relative references resolve against. Called again for every measured dry
     * frame: work done here is the renderer's setup cost. */
    int (*prepare)(void *self, const uint8_t *svg, size_t svg_len, const char *base_dir,
                   uint32_t width, uint32_t height, vgpu_error *err);
    /* One complete frame; a GPU renderer waits until the GPU has finished. */
    int (*render)(void *self, vgpu_error *err);
    /* Copies the last frame into `rgba` (width * height * 4 bytes, RGBA8, rows top to bottom)
     * and sets `*premultiplied` to 1 when colours are premultiplied by alpha. */
    int (*read_pixels)(void *self, uint8_t *rgba, size_t len, int *premultiplied,
                       vgpu_error *err);
} vgpu_plugin_v1;

/* ---- Version 2 ------------------------------------------------------------------------ */

/* What the renderer reads. */
#define VGPU_INPUT_SCENE 0u  /* the display list (vgpu_scene's paths, commands, ...) */
#define VGPU_INPUT_SVG 1u    /* the SVG source (vgpu_scene's svg, base_dir) */

/* The display list. Its types mirror plugin-api's `scene` module; all transforms are absolute
 * (path space to canvas space), all paints are in the space of the path they paint. */
typedef struct vgpu_point { float x, y; } vgpu_point;
/* x' = a*x + c*y + e, y' = b*x + d*y + f */
typedef struct vgpu_transform { float a, b, c, d, e, f; } vgpu_transform;
/* sRGB, straight alpha, each channel 0..1 */
typedef struct vgpu_color { float r, g, b, a; } vgpu_color;

#define VGPU_VERB_MOVE_TO 0u  /* 1 point */
#define VGPU_VERB_LINE_TO 1u  /* 1 point */
#define VGPU_VERB_QUAD_TO 2u  /* 2 points: control, end */
#define VGPU_VERB_CUBIC_TO 3u /* 3 points: control 1, control 2, end */
#define VGPU_VERB_CLOSE 4u    /* 0 points */

typedef struct vgpu_path {
    const uint8_t *verbs;     /* VGPU_VERB_*, the first is MOVE_TO */
    size_t verb_count;
    const vgpu_point *points; /* consumed by the verbs in order */
    size_t point_count;
} vgpu_path;

typedef struct vgpu_stop {
    float offset;      /* 0..1, non-decreasing */
    vgpu_color color;  /* opacity folded in */
} vgpu_stop;

#define VGPU_PAINT_SOLID 0u
#define VGPU_PAINT_LINEAR 1u
#define VGPU_PAINT_RADIAL 2u  /* two-point conical, as SVG's radialGradient */

#define VGPU_SPREAD_PAD 0u
#define VGPU_SPREAD_REFLECT 1u
#define VGPU_SPREAD_REPEAT 2u

typedef struct vgpu_paint {
    uint32_t kind;            /* VGPU_PAINT_* */
    uint32_t spread;          /* gradients: VGPU_SPREAD_* */
    vgpu_color color;         /* SOLID */
    vgpu_point start, end;    /* LINEAR: offset 0 at start, 1 at end */
    vgpu_point focal, center; /* RADIAL: focal circle (offset 0), end circle (offset 1) */
    float focal_radius, radius;
    const vgpu_stop *stops;   /* gradients: at least one */
    size_t stop_count;
    vgpu_transform transform; /* gradients: gradient space to the path's space */
} vgpu_paint;

#define VGPU_FILL_NONZERO 0u
#define VGPU_FILL_EVENODD 1u

#define VGPU_CAP_BUTT 0u
#define VGPU_CAP_ROUND 1u
#define VGPU_CAP_SQUARE 2u

#define VGPU_JOIN_MITER 0u       /* bevelled past the miter limit (SVG's miter) */
#define VGPU_JOIN_MITER_CLIP 1u
#define VGPU_JOIN_ROUND 2u
#define VGPU_JOIN_BEVEL 3u

typedef struct vgpu_stroke_style {
    float width;          /* > 0, in path units */
    uint32_t cap;         /* VGPU_CAP_* */
    uint32_t join;        /* VGPU_JOIN_* */
    float miter_limit;    /* >= 1, SVG's definition (ratio of miter length to width) */
    const float *dashes;  /* alternating on/off lengths, even count; NULL/0 for solid */
    size_t dash_count;
    float dash_offset;
} vgpu_stroke_style;

#define VGPU_CMD_FILL 0u
#define VGPU_CMD_STROKE 1u
#define VGPU_CMD_PUSH_LAYER 2u  /* everything until the matching POP_LAYER is one layer */
#define VGPU_CMD_POP_LAYER 3u
#define VGPU_CMD_IMAGE 4u

/* Blend modes of layers: the CSS names, in this order (0 = normal). */
#define VGPU_BLEND_NORMAL 0u
#define VGPU_BLEND_MULTIPLY 1u
#define VGPU_BLEND_SCREEN 2u
#define VGPU_BLEND_OVERLAY 3u
#define VGPU_BLEND_DARKEN 4u
#define VGPU_BLEND_LIGHTEN 5u
#define VGPU_BLEND_COLOR_DODGE 6u
#define VGPU_BLEND_COLOR_BURN 7u
#define VGPU_BLEND_HARD_LIGHT 8u
#define VGPU_BLEND_SOFT_LIGHT 9u
#define VGPU_BLEND_DIFFERENCE 10u
#define VGPU_BLEND_EXCLUSION 11u
#define VGPU_BLEND_HUE 12u
#define VGPU_BLEND_SATURATION 13u
#define VGPU_BLEND_COLOR 14u
#define VGPU_BLEND_LUMINOSITY 15u
#define VGPU_BLEND_PLUS_LIGHTER 16u

/* One drawing command; `kind` says which fields mean something. */
typedef struct vgpu_command {
    uint32_t kind;              /* VGPU_CMD_* */
    /* FILL, STROKE */
    uint32_t path;              /* index into vgpu_scene.paths */
    vgpu_transform transform;   /* FILL, STROKE: path space to canvas; IMAGE: pixels to canvas */
    vgpu_paint paint;
    float opacity;              /* FILL, STROKE: multiplied into the paint; PUSH_LAYER: group */
    uint32_t fill_rule;         /* FILL: VGPU_FILL_* */
    uint32_t anti_alias;        /* FILL, STROKE: 0 for shape-rendering="crispEdges" */
    vgpu_stroke_style stroke;   /* STROKE */
    /* PUSH_LAYER */
    uint32_t blend;             /* VGPU_BLEND_* */
    int32_t clip;               /* index into vgpu_scene.clips, -1 for none */
    int32_t mask;               /* index into vgpu_scene.masks, -1 for none */
    /* IMAGE */
    uint32_t image_width, image_height;
    const uint8_t *rgba8;       /* image_width * image_height * 4, straight alpha, top row first */
    uint32_t smooth;            /* 1: bilinear or better, 0: nearest */
} vgpu_command;

typedef struct vgpu_clip_shape {
    uint32_t path;             /* index into vgpu_scene.paths */
    vgpu_transform transform;  /* path space to canvas */
    uint32_t rule;             /* VGPU_FILL_* */
} vgpu_clip_shape;

/* A clip path: the union of its shapes, intersected with clip `clip` when that is >= 0. */
typedef struct vgpu_clip {
    const vgpu_clip_shape *shapes;
    size_t shape_count;
    int32_t clip;
} vgpu_clip;

#define VGPU_MASK_LUMINANCE 0u  /* coverage = luminance (linear coefficients) * alpha */
#define VGPU_MASK_ALPHA 1u      /* coverage = alpha */

/* A mask: its commands are drawn, turned into coverage and multiplied into the layer. */
typedef struct vgpu_mask {
    uint32_t kind;                  /* VGPU_MASK_* */
    float x, y, width, height;      /* outside this rectangle (after `transform`) coverage is 0 */
    vgpu_transform transform;
    const vgpu_command *commands;   /* with absolute transforms, like the main list */
    size_t command_count;
    int32_t mask;                   /* a mask applied to this mask's content, -1 for none */
} vgpu_mask;

/* One scene. Patterns and filters are not carried: a display-list C plugin cannot declare
 * them (the host refuses the table), so scenes using them never reach it. */
typedef struct vgpu_scene {
    float width, height;             /* canvas size in CSS px */
    const vgpu_path *paths;
    size_t path_count;
    const vgpu_command *commands;    /* paint order */
    size_t command_count;
    const vgpu_clip *clips;
    size_t clip_count;
    const vgpu_mask *masks;
    size_t mask_count;
    const uint8_t *svg;              /* the SVG source (decompressed), for VGPU_INPUT_SVG */
    size_t svg_len;
    const char *file_name;           /* for messages */
    const char *base_dir;            /* relative references resolve against it */
    const char *const *resource_roots; /* the only folders external files may be read from */
    size_t resource_root_count;
} vgpu_scene;

/* A key and a value. Init properties include `font_family.serif` (and `sans-serif`,
 * `cursive`, `fantasy`, `monospace`), `backend` when the user chose one, and `scene` (the
 * file name of the first scene, for logs). */
typedef struct vgpu_property {
    const char *key;
    const char *value;
} vgpu_property;

typedef struct vgpu_init_options {
    const char *const *font_dirs;  /* folders of font files */
    size_t font_dir_count;
    uint32_t system_fonts;         /* 1: load the system's fonts as well */
    const vgpu_property *properties;
    size_t property_count;
} vgpu_init_options;

/* What a plugin reports: device properties from init, counters from stats. */
typedef struct vgpu_property_out {
    char key[64];     /* lowercase with underscores: adapter, backend, driver */
    char value[256];
} vgpu_property_out;

typedef struct vgpu_counter {
    char name[64];    /* lowercase with underscores: triangles, bytes_uploaded */
    double value;     /* finite, >= 0 */
} vgpu_counter;

#define VGPU_KNOB_BOOL 0u
#define VGPU_KNOB_INT 1u
#define VGPU_KNOB_FLOAT 2u
#define VGPU_KNOB_CHOICE 3u

/* A quality knob, as `host list -v` shows it and `--knob NAME=VALUE` sets it. */
typedef struct vgpu_knob_spec {
    const char *name;               /* lowercase with underscores */
    const char *doc;                /* one line */
    uint32_t kind;                  /* VGPU_KNOB_* */
    const int64_t *int_choices;     /* INT: the allowed values, ascending */
    size_t int_choice_count;
    double min, max;                /* FLOAT: the range */
    uint32_t log_scale;             /* FLOAT: sweeps step logarithmically */
    const char *const *choices;     /* CHOICE: the names */
    size_t choice_count;
    double default_value;           /* BOOL 0/1, INT the value, FLOAT the value, CHOICE index */
} vgpu_knob_spec;

/* A knob's value in prepare: every declared knob is passed, defaults included. */
typedef struct vgpu_knob_value {
    const char *name;
    uint32_t kind;        /* VGPU_KNOB_* */
    int64_t int_value;    /* BOOL 0/1, INT the value, CHOICE the index */
    double float_value;   /* FLOAT */
    const char *text;     /* CHOICE: the name */
} vgpu_knob_value;

/* Pixel formats of read_pixels. */
#define VGPU_FORMAT_RGBA8 0u
#define VGPU_FORMAT_BGRA8 1u
#define VGPU_ALPHA_STRAIGHT 0u
#define VGPU_ALPHA_PREMULTIPLIED 1u

typedef struct vgpu_plugin_v2 {
    uint32_t abi_version;  /* VGPU_C_ABI_VERSION (2) */
    uint32_t struct_size;  /* sizeof(vgpu_plugin_v2) */

    const char *name;      /* short unique name, used on the command line */
    const char *version;   /* the renderer's own version */
    uint32_t kind;         /* VGPU_KIND_CPU or VGPU_KIND_GPU */
    uint32_t input;        /* VGPU_INPUT_SCENE or VGPU_INPUT_SVG */
    const char *features;  /* space-separated feature names, as in v1 */
    const vgpu_knob_spec *knobs;
    size_t knob_count;
    uint32_t pixel_format; /* VGPU_FORMAT_* of read_pixels */
    uint32_t alpha;        /* VGPU_ALPHA_* of read_pixels */

    /* One instance; NULL (with `err` filled) when it cannot be created. */
    void *(*create)(vgpu_error *err);
    void (*destroy)(void *self);
    /* Devices and resources, once per instance. Up to `cap` properties (adapter, driver, ...)
     * go into `props`; `*count` says how many. */
    int (*init)(void *self, const vgpu_init_options *options, vgpu_property_out *props,
                size_t cap, size_t *count, vgpu_error *err);
    /* One scene at one output size with these knob values: the renderer's setup cost. */
    int (*prepare)(void *self, const vgpu_scene *scene, uint32_t width, uint32_t height,
                   const vgpu_knob_value *knobs, size_t knob_count, vgpu_error *err);
    /* One complete frame; a GPU renderer waits until the GPU has finished. */
    int (*render)(void *self, vgpu_error *err);
    /* The last frame: `*pixels` points at height rows of `*stride` bytes (>= width * 4) in the
     * declared format, valid until the next call. This call and the host's copy of the rows
     * are timed as readback; the conversion to straight RGBA8 is recorded apart. */
    int (*read_pixels)(void *self, const uint8_t **pixels, size_t *stride, vgpu_error *err);
    /* Up to `cap` counters about the prepared scene and the last frame; may be NULL. */
    int (*stats)(void *self, vgpu_counter *counters, size_t cap, size_t *count,
                 vgpu_error *err);
} vgpu_plugin_v2;

/* The entry point the host looks up: a `const vgpu_plugin_v2 *` (or v1) as `const void *`. */
const void *vgpu_plugin_entry(void);

#ifdef __cplusplus
}
#endif

#endif /* VGPU_PLUGIN_H */
