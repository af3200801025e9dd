/*
 * vgpu_plugin.h: the C ABI of vgpu-bench renderer plugins, version 1.
 *
 * A C plugin is a shared library exporting one function,
 *
 *     const vgpu_plugin_v1 *vgpu_plugin_entry(void);
 *
 * that returns a pointer to a static table. The host reads `abi_version` and `struct_size`
 * first and refuses a table of another version, naming both. Later versions only append
 * fields, so `struct_size` tells the host which fields exist.
 *
 * The renderer gets the scene as SVG source (it parses the SVG itself, like librsvg, ThorVG
 * or NanoSVG do) and draws it scaled to the requested size. Every call runs in a worker
 * process of its own: a crash costs that worker, and the host records it.
 *
 * Build:  cc -shared -fPIC -O2 -I plugin-api/include my_renderer.c -o libmy_renderer.so
 * Use:    drop the .so into plugins/ and run `host list`.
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

#define VGPU_C_ABI_VERSION 1u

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
    uint32_t abi_version;  /* VGPU_C_ABI_VERSION */
    uint32_t struct_size;  /* sizeof(vgpu_plugin_v1) */

    const char *name;      /* short unique name, used on the command line */
    const char *version;   /* the renderer's own version */
    uint32_t kind;         /* VGPU_KIND_CPU or VGPU_KIND_GPU */
    /* Space-separated names of every feature it draws correctly, as `host list -v` prints
     * them for other renderers ("fill stroke gradient:linear ..."). Scenes that use others
     * are recorded as unsupported and never reach it. */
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

/* The entry point the host looks up. */
const vgpu_plugin_v1 *vgpu_plugin_entry(void);

#ifdef __cplusplus
}
#endif

#endif /* VGPU_PLUGIN_H */
