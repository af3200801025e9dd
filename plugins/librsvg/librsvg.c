/*
 * vgpu-bench renderer plugin: librsvg (GNOME's SVG renderer, on cairo), reading the SVG source
 * itself through the C ABI version 2 (plugin-api/include/vgpu_plugin.h).
 *
 *     cc -shared -fPIC -O2 -I plugin-api/include plugins/librsvg/librsvg.c \
 *        $(pkg-config --cflags --libs librsvg-2.0 cairo fontconfig) -o plugins/libvgpu_librsvg.so
 *
 * init: the font folders the host names become fontconfig's only fonts (plus the system's when
 * asked), so text is laid out with the fonts the reference used. prepare: the SVG is parsed
 * into an RsvgHandle (relative references against the scene's folder) and the ARGB32 target
 * allocated. render: the document is drawn into the cleared target, scaled to it. read_pixels:
 * premultiplied BGRA8 rows with cairo's stride; the host converts.
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <librsvg/rsvg.h>

#include "vgpu_plugin.h"

typedef struct renderer {
    RsvgHandle *handle;
    cairo_surface_t *target;
    uint32_t width, height;
    unsigned long frames;
} renderer;

static int fail(vgpu_error *err, int code, const char *msg)
{
    snprintf(err->message, sizeof err->message, "%s", msg);
    return code;
}

static void *create(vgpu_error *err)
{
    renderer *r = calloc(1, sizeof(renderer));
    if (!r)
        fail(err, VGPU_ERR_INTERNAL, "out of memory");
    return r;
}

static void destroy(void *self)
{
    renderer *r = self;
    if (r->handle)
        g_object_unref(r->handle);
    if (r->target)
        cairo_surface_destroy(r->target);
    free(r);
}

static int init(void *self, const vgpu_init_options *options, vgpu_property_out *props,
                size_t cap, size_t *count, vgpu_error *err)
{
    (void)self;
    *count = 0;
    if (options->font_dir_count > 0) {
        /* Only the fonts asked for (and the system's, when asked): a fresh configuration. */
        FcConfig *config = options->system_fonts ? FcInitLoadConfigAndFonts() : FcConfigCreate();
        if (!config)
            return fail(err, VGPU_ERR_INTERNAL, "fontconfig: cannot create a configuration");
        for (size_t i = 0; i < options->font_dir_count; i++)
            FcConfigAppFontAddDir(config, (const FcChar8 *)options->font_dirs[i]);
        FcConfigSetCurrent(config);
        FcConfigDestroy(config);
    }
    if (cap >= 1) {
        snprintf(props[0].key, sizeof props[0].key, "backend");
        snprintf(props[0].value, sizeof props[0].value, "cairo %s image surface",
                 cairo_version_string());
        *count = 1;
    }
    return VGPU_OK;
}

static int prepare(void *self, const vgpu_scene *scene, uint32_t width, uint32_t height,
                   const vgpu_knob_value *knobs, size_t knob_count, vgpu_error *err)
{
    renderer *r = self;
    (void)knobs;
    (void)knob_count;
    if (r->handle) {
        g_object_unref(r->handle);
        r->handle = NULL;
    }
    GInputStream *stream = g_memory_input_stream_new_from_data(scene->svg, scene->svg_len, NULL);
    /* librsvg resolves references against the base *file*'s folder, and reads only files
     * inside it: the scene's own path is that file. */
    char *base_path = g_build_filename(scene->base_dir, scene->file_name, NULL);
    GFile *base = g_file_new_for_path(base_path);
    g_free(base_path);
    GError *error = NULL;
    r->handle = rsvg_handle_new_from_stream_sync(stream, base, RSVG_HANDLE_FLAGS_NONE, NULL, &error);
    g_object_unref(stream);
    g_object_unref(base);
    if (!r->handle) {
        snprintf(err->message, sizeof err->message, "librsvg: %s",
                 error ? error->message : "cannot parse the SVG");
        if (error)
            g_error_free(error);
        return VGPU_ERR_INVALID_INPUT;
    }
    rsvg_handle_set_dpi(r->handle, 96.0);
    if (!r->target || r->width != width || r->height != height) {
        if (r->target)
            cairo_surface_destroy(r->target);
        r->target = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)width, (int)height);
        if (cairo_surface_status(r->target) != CAIRO_STATUS_SUCCESS) {
            cairo_surface_destroy(r->target);
            r->target = NULL;
            return fail(err, VGPU_ERR_INVALID_INPUT, "cairo cannot make a surface of that size");
        }
        r->width = width;
        r->height = height;
    }
    return VGPU_OK;
}

static int render(void *self, vgpu_error *err)
{
    renderer *r = self;
    if (!r->handle || !r->target)
        return fail(err, VGPU_ERR_INTERNAL, "render before prepare");
    cairo_t *cr = cairo_create(r->target);
    cairo_set_operator(cr, CAIRO_OPERATOR_CLEAR);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    RsvgRectangle viewport = {0, 0, r->width, r->height};
    GError *error = NULL;
    gboolean ok = rsvg_handle_render_document(r->handle, cr, &viewport, &error);
    cairo_destroy(cr);
    cairo_surface_flush(r->target);
    if (!ok) {
        snprintf(err->message, sizeof err->message, "librsvg: %s",
                 error ? error->message : "rendering failed");
        if (error)
            g_error_free(error);
        return VGPU_ERR_INTERNAL;
    }
    r->frames++;
    return VGPU_OK;
}

static int read_pixels(void *self, const uint8_t **pixels, size_t *stride, vgpu_error *err)
{
    renderer *r = self;
    if (!r->target)
        return fail(err, VGPU_ERR_INTERNAL, "read_pixels before prepare");
    *pixels = cairo_image_surface_get_data(r->target);
    *stride = (size_t)cairo_image_surface_get_stride(r->target);
    return VGPU_OK;
}

static int stats(void *self, vgpu_counter *counters, size_t cap, size_t *count,
                 vgpu_error *err)
{
    renderer *r = self;
    (void)err;
    *count = 0;
    if (cap >= 1) {
        snprintf(counters[0].name, sizeof counters[0].name, "frames");
        counters[0].value = (double)r->frames;
        *count = 1;
    }
    return VGPU_OK;
}

static char version[64];

static const vgpu_plugin_v2 table = {
    .abi_version = VGPU_C_ABI_VERSION,
    .struct_size = sizeof(vgpu_plugin_v2),
    .name = "librsvg",
    .version = version,
    .kind = VGPU_KIND_CPU,
    .input = VGPU_INPUT_SVG,
    /* Everything the suite tests: librsvg implements SVG 1.1 and most of SVG 2's painting. */
    .features = "fill:nonzero fill:evenodd stroke stroke:dash join:miter join:miter-clip "
                "join:round join:bevel cap:butt cap:round cap:square paint:solid "
                "paint:linear-gradient paint:radial-gradient spread:pad spread:reflect "
                "spread:repeat pattern group-opacity clip-path mask image text no-anti-alias "
                "blend:multiply blend:screen blend:overlay blend:darken blend:lighten "
                "blend:color-dodge blend:color-burn blend:hard-light blend:soft-light "
                "blend:difference blend:exclusion blend:hue blend:saturation blend:color "
                "blend:luminosity filter:feBlend filter:feColorMatrix filter:feComponentTransfer "
                "filter:feComposite filter:feConvolveMatrix filter:feDiffuseLighting "
                "filter:feDisplacementMap filter:feDropShadow filter:feFlood "
                "filter:feGaussianBlur filter:feImage filter:feMerge filter:feMorphology "
                "filter:feOffset filter:feSpecularLighting filter:feTile filter:feTurbulence",
    .knobs = NULL,
    .knob_count = 0,
    .pixel_format = VGPU_FORMAT_BGRA8,
    .alpha = VGPU_ALPHA_PREMULTIPLIED,
    .create = create,
    .destroy = destroy,
    .init = init,
    .prepare = prepare,
    .render = render,
    .read_pixels = read_pixels,
    .stats = stats,
};

const void *vgpu_plugin_entry(void)
{
    snprintf(version, sizeof version, "librsvg %d.%d.%d on cairo %s", LIBRSVG_MAJOR_VERSION,
             LIBRSVG_MINOR_VERSION, LIBRSVG_MICRO_VERSION, cairo_version_string());
    return &table;
}
