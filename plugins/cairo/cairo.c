/*
 * vgpu-bench renderer plugin: cairo's image backend (CPU), drawing the host's display list
 * through the C ABI version 2 (plugin-api/include/vgpu_plugin.h), built the way a third-party
 * author builds theirs:
 *
 *     cc -shared -fPIC -O2 -I plugin-api/include plugins/cairo/cairo.c \
 *        $(pkg-config --cflags --libs cairo) -o plugins/libvgpu_cairo.so
 *
 * (host/contrib/build-system-plugins.sh does this for every such plugin.)
 *
 * prepare: every path is converted once into a cairo path (quadratic curves raised to cubic),
 * gradients become cairo patterns, images premultiplied ARGB32 surfaces, and the ARGB32 target
 * is allocated. render: the display list is replayed onto the cleared target; layers are cairo
 * groups composited with their opacity and blend operator, clip paths of one shape are cairo
 * clips (nested ones intersect), clips of several shapes and masks are coverage surfaces
 * (A8) the group is masked with. read_pixels hands out the target's rows: premultiplied BGRA8
 * (cairo's ARGB32 on a little-endian machine) with cairo's stride; the host converts.
 *
 * Knobs: `tolerance` (cairo_set_tolerance, device pixels, default 0.1) and `antialias`
 * (`default`, `none`, `fast`, `good`, `best`).
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>

#include "vgpu_plugin.h"

#if __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "cairo's ARGB32 is BGRA8 in memory only on little-endian machines"
#endif

typedef struct renderer {
    const vgpu_scene *scene;
    uint32_t width, height;
    double tolerance;
    cairo_antialias_t antialias;
    cairo_surface_t *target;
    cairo_path_t **paths;      /* one per scene path, in path space */
    size_t path_count;
    cairo_surface_t **images;  /* one per IMAGE command of the main list, in order */
    size_t image_count;
    unsigned long frames;
    unsigned long groups;      /* layers drawn in the last frame */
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

static void release(renderer *r)
{
    for (size_t i = 0; i < r->path_count; i++)
        cairo_path_destroy(r->paths[i]);
    free(r->paths);
    r->paths = NULL;
    r->path_count = 0;
    for (size_t i = 0; i < r->image_count; i++)
        cairo_surface_destroy(r->images[i]);
    free(r->images);
    r->images = NULL;
    r->image_count = 0;
}

static void destroy(void *self)
{
    renderer *r = self;
    release(r);
    if (r->target)
        cairo_surface_destroy(r->target);
    free(r);
}

static int init(void *self, const vgpu_init_options *options, vgpu_property_out *props,
                size_t cap, size_t *count, vgpu_error *err)
{
    (void)self;
    (void)options;
    (void)err;
    *count = 0;
    if (cap >= 1) {
        snprintf(props[0].key, sizeof props[0].key, "backend");
        snprintf(props[0].value, sizeof props[0].value, "cairo image surface (pixman) %s",
                 cairo_version_string());
        *count = 1;
    }
    return VGPU_OK;
}

static cairo_matrix_t matrix(const vgpu_transform *t)
{
    cairo_matrix_t m;
    cairo_matrix_init(&m, t->a, t->b, t->c, t->d, t->e, t->f);
    return m;
}

/* A cairo path (in path space) from a display-list path. */
static cairo_path_t *build_path(cairo_t *scratch, const vgpu_path *p)
{
    cairo_new_path(scratch);
    size_t k = 0;
    double cx = 0, cy = 0;
    for (size_t i = 0; i < p->verb_count; i++) {
        const vgpu_point *q = p->points + k;
        switch (p->verbs[i]) {
        case VGPU_VERB_MOVE_TO:
            if (k + 1 > p->point_count)
                goto done;
            cairo_move_to(scratch, q[0].x, q[0].y);
            cx = q[0].x, cy = q[0].y;
            k += 1;
            break;
        case VGPU_VERB_LINE_TO:
            if (k + 1 > p->point_count)
                goto done;
            cairo_line_to(scratch, q[0].x, q[0].y);
            cx = q[0].x, cy = q[0].y;
            k += 1;
            break;
        case VGPU_VERB_QUAD_TO:
            if (k + 2 > p->point_count)
                goto done;
            /* A quadratic is the cubic with controls 2/3 of the way to its control point. */
            cairo_curve_to(scratch, cx + 2.0 / 3.0 * (q[0].x - cx), cy + 2.0 / 3.0 * (q[0].y - cy),
                           q[1].x + 2.0 / 3.0 * (q[0].x - q[1].x),
                           q[1].y + 2.0 / 3.0 * (q[0].y - q[1].y), q[1].x, q[1].y);
            cx = q[1].x, cy = q[1].y;
            k += 2;
            break;
        case VGPU_VERB_CUBIC_TO:
            if (k + 3 > p->point_count)
                goto done;
            cairo_curve_to(scratch, q[0].x, q[0].y, q[1].x, q[1].y, q[2].x, q[2].y);
            cx = q[2].x, cy = q[2].y;
            k += 3;
            break;
        case VGPU_VERB_CLOSE:
            cairo_close_path(scratch);
            break;
        default:
            goto done;
        }
    }
done:
    return cairo_copy_path(scratch);
}

/* A cairo pattern for a paint (in the path's space), or NULL for a solid colour. */
static cairo_pattern_t *gradient(const vgpu_paint *p, float opacity)
{
    cairo_pattern_t *g;
    if (p->kind == VGPU_PAINT_LINEAR)
        g = cairo_pattern_create_linear(p->start.x, p->start.y, p->end.x, p->end.y);
    else
        g = cairo_pattern_create_radial(p->focal.x, p->focal.y, p->focal_radius, p->center.x,
                                        p->center.y, p->radius);
    for (size_t i = 0; i < p->stop_count; i++) {
        const vgpu_stop *s = &p->stops[i];
        cairo_pattern_add_color_stop_rgba(g, s->offset, s->color.r, s->color.g, s->color.b,
                                          s->color.a * opacity);
    }
    cairo_pattern_set_extend(g, p->spread == VGPU_SPREAD_REFLECT  ? CAIRO_EXTEND_REFLECT
                                : p->spread == VGPU_SPREAD_REPEAT ? CAIRO_EXTEND_REPEAT
                                                                  : CAIRO_EXTEND_PAD);
    /* The pattern matrix maps user (path) space to pattern (gradient) space. */
    cairo_matrix_t m = matrix(&p->transform);
    if (cairo_matrix_invert(&m) != CAIRO_STATUS_SUCCESS) {
        cairo_pattern_destroy(g);
        return NULL;
    }
    cairo_pattern_set_matrix(g, &m);
    return g;
}

/* Sets the source for a paint; 0 when nothing should be drawn (a collapsed gradient). */
static int set_paint(cairo_t *cr, const vgpu_paint *p, float opacity)
{
    if (p->kind == VGPU_PAINT_SOLID) {
        cairo_set_source_rgba(cr, p->color.r, p->color.g, p->color.b, p->color.a * opacity);
        return 1;
    }
    if (p->stop_count == 0)
        return 0;
    /* SVG: a gradient without length paints its last stop. */
    int degenerate = p->stop_count < 2 ||
                     (p->kind == VGPU_PAINT_LINEAR && p->start.x == p->end.x &&
                      p->start.y == p->end.y) ||
                     (p->kind == VGPU_PAINT_RADIAL && p->radius <= 0);
    if (degenerate) {
        const vgpu_color *c = &p->stops[p->stop_count - 1].color;
        cairo_set_source_rgba(cr, c->r, c->g, c->b, c->a * opacity);
        return 1;
    }
    cairo_pattern_t *g = gradient(p, opacity);
    if (!g)
        return 0;
    cairo_set_source(cr, g);
    cairo_pattern_destroy(g);
    return 1;
}

static cairo_operator_t blend_operator(uint32_t blend)
{
    static const cairo_operator_t ops[] = {
        CAIRO_OPERATOR_OVER,        CAIRO_OPERATOR_MULTIPLY,    CAIRO_OPERATOR_SCREEN,
        CAIRO_OPERATOR_OVERLAY,     CAIRO_OPERATOR_DARKEN,      CAIRO_OPERATOR_LIGHTEN,
        CAIRO_OPERATOR_COLOR_DODGE, CAIRO_OPERATOR_COLOR_BURN,  CAIRO_OPERATOR_HARD_LIGHT,
        CAIRO_OPERATOR_SOFT_LIGHT,  CAIRO_OPERATOR_DIFFERENCE,  CAIRO_OPERATOR_EXCLUSION,
        CAIRO_OPERATOR_HSL_HUE,     CAIRO_OPERATOR_HSL_SATURATION, CAIRO_OPERATOR_HSL_COLOR,
        CAIRO_OPERATOR_HSL_LUMINOSITY, CAIRO_OPERATOR_ADD,
    };
    return blend < sizeof ops / sizeof ops[0] ? ops[blend] : CAIRO_OPERATOR_OVER;
}

typedef struct frame {
    renderer *r;
    cairo_matrix_t view;  /* canvas to output pixels */
} frame;

static void shape(cairo_t *cr, const frame *f, uint32_t path, const vgpu_transform *t)
{
    cairo_matrix_t m = matrix(t);
    cairo_matrix_multiply(&m, &m, &f->view);
    cairo_set_matrix(cr, &m);
    cairo_new_path(cr);
    if (path < f->r->path_count)
        cairo_append_path(cr, f->r->paths[path]);
}

static void draw_list(cairo_t *cr, const frame *f, const vgpu_command *cmds, size_t n,
                      size_t *image);

/* An A8 surface: the coverage of the union of a clip's shapes (intersected with its own
 * clip chain). */
static cairo_surface_t *clip_coverage(const frame *f, const vgpu_clip *clip);

/* Intersects the current clip with clip path `index` and the clips that clip it; clips of
 * several shapes are applied as coverage masks by the caller instead. Returns the coverage
 * surface of the first clip of several shapes met (NULL when all are single shapes). */
static cairo_surface_t *apply_clip(cairo_t *cr, const frame *f, int32_t index)
{
    const vgpu_scene *s = f->r->scene;
    for (int depth = 0; index >= 0 && (size_t)index < s->clip_count && depth < 64; depth++) {
        const vgpu_clip *c = &s->clips[index];
        if (c->shape_count != 1)
            return clip_coverage(f, c);
        const vgpu_clip_shape *sh = &c->shapes[0];
        shape(cr, f, sh->path, &sh->transform);
        cairo_set_fill_rule(cr, sh->rule == VGPU_FILL_EVENODD ? CAIRO_FILL_RULE_EVEN_ODD
                                                                : CAIRO_FILL_RULE_WINDING);
        cairo_identity_matrix(cr);
        cairo_clip(cr);
        index = c->clip;
    }
    return NULL;
}

static cairo_surface_t *clip_coverage(const frame *f, const vgpu_clip *clip)
{
    cairo_surface_t *a8 = cairo_image_surface_create(CAIRO_FORMAT_A8, f->r->width, f->r->height);
    cairo_t *cr = cairo_create(a8);
    cairo_set_antialias(cr, f->r->antialias);
    cairo_set_tolerance(cr, f->r->tolerance);
    cairo_surface_t *outer = apply_clip(cr, f, clip->clip);
    for (size_t i = 0; i < clip->shape_count; i++) {
        const vgpu_clip_shape *sh = &clip->shapes[i];
        shape(cr, f, sh->path, &sh->transform);
        cairo_set_fill_rule(cr, sh->rule == VGPU_FILL_EVENODD ? CAIRO_FILL_RULE_EVEN_ODD
                                                                : CAIRO_FILL_RULE_WINDING);
        cairo_set_source_rgba(cr, 0, 0, 0, 1);
        cairo_fill(cr);
    }
    if (outer) {
        /* Intersect with the outer clip of several shapes: keep coverage where it covers. */
        cairo_identity_matrix(cr);
        cairo_set_operator(cr, CAIRO_OPERATOR_DEST_IN);
        cairo_mask_surface(cr, outer, 0, 0);
        cairo_surface_destroy(outer);
    }
    cairo_destroy(cr);
    return a8;
}

/* An A8 surface: the coverage of mask `index` (luminance times alpha, or alpha). */
static cairo_surface_t *mask_coverage(const frame *f, int32_t index)
{
    const vgpu_scene *s = f->r->scene;
    const vgpu_mask *m = &s->masks[index];
    uint32_t w = f->r->width, h = f->r->height;
    cairo_surface_t *content = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cairo_t *cr = cairo_create(content);
    cairo_set_antialias(cr, f->r->antialias);
    cairo_set_tolerance(cr, f->r->tolerance);
    /* Outside its rectangle a mask covers nothing. */
    cairo_matrix_t mt = matrix(&m->transform);
    cairo_matrix_multiply(&mt, &mt, &f->view);
    cairo_set_matrix(cr, &mt);
    cairo_rectangle(cr, m->x, m->y, m->width, m->height);
    cairo_identity_matrix(cr);
    cairo_clip(cr);
    size_t no_images = (size_t)-1; /* masks with images are refused in prepare */
    draw_list(cr, f, m->commands, m->command_count, &no_images);
    cairo_destroy(cr);
    cairo_surface_flush(content);
    cairo_surface_t *a8 = cairo_image_surface_create(CAIRO_FORMAT_A8, w, h);
    const uint8_t *src = cairo_image_surface_get_data(content);
    uint8_t *dst = cairo_image_surface_get_data(a8);
    int ss = cairo_image_surface_get_stride(content), ds = cairo_image_surface_get_stride(a8);
    for (uint32_t y = 0; y < h; y++) {
        for (uint32_t x = 0; x < w; x++) {
            const uint8_t *p = src + y * ss + x * 4; /* premultiplied B, G, R, A */
            double v = m->kind == VGPU_MASK_ALPHA
                           ? p[3]
                           : 0.2125 * p[2] + 0.7154 * p[1] + 0.0721 * p[0];
            dst[y * ds + x] = (uint8_t)(v + 0.5 > 255 ? 255 : v + 0.5);
        }
    }
    cairo_surface_mark_dirty(a8);
    cairo_surface_destroy(content);
    if (m->mask >= 0 && (size_t)m->mask < s->mask_count && m->mask != index) {
        cairo_surface_t *inner = mask_coverage(f, m->mask);
        cairo_t *c2 = cairo_create(a8);
        cairo_set_operator(c2, CAIRO_OPERATOR_DEST_IN);
        cairo_mask_surface(c2, inner, 0, 0);
        cairo_destroy(c2);
        cairo_surface_destroy(inner);
    }
    return a8;
}

static void draw_list(cairo_t *cr, const frame *f, const vgpu_command *cmds, size_t n,
                      size_t *image)
{
    const vgpu_scene *s = f->r->scene;
    for (size_t i = 0; i < n; i++) {
        const vgpu_command *c = &cmds[i];
        switch (c->kind) {
        case VGPU_CMD_FILL:
            cairo_save(cr);
            shape(cr, f, c->path, &c->transform);
            cairo_set_fill_rule(cr, c->fill_rule == VGPU_FILL_EVENODD ? CAIRO_FILL_RULE_EVEN_ODD
                                                                        : CAIRO_FILL_RULE_WINDING);
            if (!c->anti_alias)
                cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
            if (set_paint(cr, &c->paint, c->opacity))
                cairo_fill(cr);
            cairo_restore(cr);
            break;
        case VGPU_CMD_STROKE:
            if (!(c->stroke.width > 0))
                break;
            cairo_save(cr);
            shape(cr, f, c->path, &c->transform);
            cairo_set_line_width(cr, c->stroke.width);
            cairo_set_line_cap(cr, c->stroke.cap == VGPU_CAP_ROUND    ? CAIRO_LINE_CAP_ROUND
                                   : c->stroke.cap == VGPU_CAP_SQUARE ? CAIRO_LINE_CAP_SQUARE
                                                                      : CAIRO_LINE_CAP_BUTT);
            cairo_set_line_join(cr, c->stroke.join == VGPU_JOIN_ROUND   ? CAIRO_LINE_JOIN_ROUND
                                    : c->stroke.join == VGPU_JOIN_BEVEL ? CAIRO_LINE_JOIN_BEVEL
                                                                        : CAIRO_LINE_JOIN_MITER);
            cairo_set_miter_limit(cr, c->stroke.miter_limit);
            if (c->stroke.dash_count > 0) {
                double dashes[64];
                size_t k = c->stroke.dash_count < 64 ? c->stroke.dash_count : 64;
                double sum = 0;
                for (size_t d = 0; d < k; d++)
                    sum += dashes[d] = c->stroke.dashes[d];
                if (sum > 0)
                    cairo_set_dash(cr, dashes, (int)k, c->stroke.dash_offset);
            }
            if (!c->anti_alias)
                cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
            if (set_paint(cr, &c->paint, c->opacity))
                cairo_stroke(cr);
            cairo_restore(cr);
            break;
        case VGPU_CMD_PUSH_LAYER: {
            /* Find the matching pop, draw the layer's content into a group, composite it. */
            size_t depth = 1, end = i + 1;
            for (; end < n && depth > 0; end++) {
                if (cmds[end].kind == VGPU_CMD_PUSH_LAYER)
                    depth++;
                else if (cmds[end].kind == VGPU_CMD_POP_LAYER)
                    depth--;
            }
            f->r->groups++;
            cairo_push_group(cr);
            draw_list(cr, f, cmds + i + 1, end - i - 2, image);
            cairo_pattern_t *content = cairo_pop_group(cr);
            cairo_save(cr);
            cairo_identity_matrix(cr);
            cairo_surface_t *clip_cov = apply_clip(cr, f, c->clip);
            cairo_surface_t *mask_cov =
                c->mask >= 0 && (size_t)c->mask < s->mask_count ? mask_coverage(f, c->mask) : NULL;
            cairo_identity_matrix(cr);
            if (clip_cov || mask_cov) {
                /* content x clip coverage x mask coverage, then opacity and blend. */
                cairo_push_group(cr);
                cairo_set_source(cr, content);
                if (clip_cov && mask_cov) {
                    cairo_push_group(cr);
                    cairo_set_source(cr, content);
                    cairo_mask_surface(cr, clip_cov, 0, 0);
                    cairo_pattern_destroy(content);
                    content = cairo_pop_group(cr);
                    cairo_set_source(cr, content);
                }
                cairo_mask_surface(cr, mask_cov ? mask_cov : clip_cov, 0, 0);
                cairo_pattern_t *masked = cairo_pop_group(cr);
                cairo_set_source(cr, masked);
                cairo_pattern_destroy(masked);
            } else {
                cairo_set_source(cr, content);
            }
            cairo_set_operator(cr, blend_operator(c->blend));
            cairo_paint_with_alpha(cr, c->opacity);
            cairo_restore(cr);
            cairo_pattern_destroy(content);
            if (clip_cov)
                cairo_surface_destroy(clip_cov);
            if (mask_cov)
                cairo_surface_destroy(mask_cov);
            i = end - 1;
            break;
        }
        case VGPU_CMD_IMAGE: {
            if (*image >= f->r->image_count)
                break;
            cairo_surface_t *img = f->r->images[(*image)++];
            cairo_save(cr);
            cairo_matrix_t m = matrix(&c->transform);
            cairo_matrix_multiply(&m, &m, &f->view);
            cairo_set_matrix(cr, &m);
            cairo_set_source_surface(cr, img, 0, 0);
            cairo_pattern_set_filter(cairo_get_source(cr),
                                     c->smooth ? CAIRO_FILTER_GOOD : CAIRO_FILTER_NEAREST);
            cairo_rectangle(cr, 0, 0, c->image_width, c->image_height);
            cairo_fill(cr);
            cairo_restore(cr);
            break;
        }
        default:
            break;
        }
    }
}

/* A premultiplied ARGB32 surface from straight RGBA8 pixels. */
static cairo_surface_t *image_surface(const vgpu_command *c)
{
    cairo_surface_t *s =
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, c->image_width, c->image_height);
    uint8_t *dst = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    for (uint32_t y = 0; y < c->image_height; y++) {
        for (uint32_t x = 0; x < c->image_width; x++) {
            const uint8_t *p = c->rgba8 + ((size_t)y * c->image_width + x) * 4;
            uint8_t *q = dst + y * stride + x * 4;
            unsigned a = p[3];
            q[0] = (uint8_t)((p[2] * a + 127) / 255);
            q[1] = (uint8_t)((p[1] * a + 127) / 255);
            q[2] = (uint8_t)((p[0] * a + 127) / 255);
            q[3] = (uint8_t)a;
        }
    }
    cairo_surface_mark_dirty(s);
    return s;
}

static int prepare(void *self, const vgpu_scene *scene, uint32_t width, uint32_t height,
                   const vgpu_knob_value *knobs, size_t knob_count, vgpu_error *err)
{
    renderer *r = self;
    static const cairo_antialias_t modes[] = {CAIRO_ANTIALIAS_DEFAULT, CAIRO_ANTIALIAS_NONE,
                                              CAIRO_ANTIALIAS_FAST, CAIRO_ANTIALIAS_GOOD,
                                              CAIRO_ANTIALIAS_BEST};
    r->tolerance = 0.1;
    r->antialias = CAIRO_ANTIALIAS_DEFAULT;
    for (size_t i = 0; i < knob_count; i++) {
        if (strcmp(knobs[i].name, "tolerance") == 0)
            r->tolerance = knobs[i].float_value;
        else if (strcmp(knobs[i].name, "antialias") == 0 && knobs[i].int_value >= 0 &&
                 knobs[i].int_value < 5)
            r->antialias = modes[knobs[i].int_value];
    }
    /* Mask content is drawn from the scene at render time, without the image surfaces built
     * here for the main list: refuse rather than draw such a mask wrong. */
    for (size_t m = 0; m < scene->mask_count; m++)
        for (size_t i = 0; i < scene->masks[m].command_count; i++)
            if (scene->masks[m].commands[i].kind == VGPU_CMD_IMAGE)
                return fail(err, VGPU_ERR_UNSUPPORTED, "needs an image inside a mask");
    release(r);
    r->scene = scene;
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
    cairo_surface_t *tiny = cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1);
    cairo_t *scratch = cairo_create(tiny);
    r->paths = calloc(scene->path_count ? scene->path_count : 1, sizeof(cairo_path_t *));
    if (!r->paths) {
        cairo_destroy(scratch);
        cairo_surface_destroy(tiny);
        return fail(err, VGPU_ERR_INTERNAL, "out of memory");
    }
    for (size_t i = 0; i < scene->path_count; i++)
        r->paths[r->path_count++] = build_path(scratch, &scene->paths[i]);
    cairo_destroy(scratch);
    cairo_surface_destroy(tiny);
    size_t images = 0;
    for (size_t i = 0; i < scene->command_count; i++)
        images += scene->commands[i].kind == VGPU_CMD_IMAGE;
    r->images = calloc(images ? images : 1, sizeof(cairo_surface_t *));
    if (!r->images)
        return fail(err, VGPU_ERR_INTERNAL, "out of memory");
    for (size_t i = 0; i < scene->command_count; i++)
        if (scene->commands[i].kind == VGPU_CMD_IMAGE)
            r->images[r->image_count++] = image_surface(&scene->commands[i]);
    return VGPU_OK;
}

static int render(void *self, vgpu_error *err)
{
    renderer *r = self;
    if (!r->target || !r->scene)
        return fail(err, VGPU_ERR_INTERNAL, "render before prepare");
    cairo_t *cr = cairo_create(r->target);
    cairo_set_operator(cr, CAIRO_OPERATOR_CLEAR);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    cairo_set_antialias(cr, r->antialias);
    cairo_set_tolerance(cr, r->tolerance);
    frame f = {.r = r};
    cairo_matrix_init_scale(&f.view, r->width / (r->scene->width > 0 ? r->scene->width : 1),
                            r->height / (r->scene->height > 0 ? r->scene->height : 1));
    size_t image = 0;
    r->groups = 0;
    draw_list(cr, &f, r->scene->commands, r->scene->command_count, &image);
    cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_flush(r->target);
    if (status != CAIRO_STATUS_SUCCESS)
        return fail(err, VGPU_ERR_INTERNAL, cairo_status_to_string(status));
    r->frames++;
    return VGPU_OK;
}

static int read_pixels(void *self, const uint8_t **pixels, size_t *stride, vgpu_error *err)
{
    renderer *r = self;
    if (!r->target)
        return fail(err, VGPU_ERR_INTERNAL, "read_pixels before prepare");
    cairo_surface_flush(r->target);
    *pixels = cairo_image_surface_get_data(r->target);
    *stride = (size_t)cairo_image_surface_get_stride(r->target);
    return VGPU_OK;
}

static int stats(void *self, vgpu_counter *counters, size_t cap, size_t *count,
                 vgpu_error *err)
{
    renderer *r = self;
    (void)err;
    const char *names[] = {"paths", "layers", "frames"};
    double values[] = {(double)r->path_count, (double)r->groups, (double)r->frames};
    *count = 0;
    for (size_t i = 0; i < 3 && i < cap; i++) {
        snprintf(counters[i].name, sizeof counters[i].name, "%s", names[i]);
        counters[i].value = values[i];
        *count = i + 1;
    }
    return VGPU_OK;
}

static const char *const antialias_choices[] = {"default", "none", "fast", "good", "best"};

static const vgpu_knob_spec knobs[] = {
    {
        .name = "tolerance",
        .doc = "flattening tolerance in device pixels (cairo_set_tolerance)",
        .kind = VGPU_KNOB_FLOAT,
        .min = 0.001,
        .max = 10,
        .log_scale = 1,
        .default_value = 0.1,
    },
    {
        .name = "antialias",
        .doc = "cairo's anti-aliasing mode",
        .kind = VGPU_KNOB_CHOICE,
        .choices = antialias_choices,
        .choice_count = 5,
        .default_value = 0,
    },
};

static char version[64];

static const vgpu_plugin_v2 table = {
    .abi_version = VGPU_C_ABI_VERSION,
    .struct_size = sizeof(vgpu_plugin_v2),
    .name = "cairo",
    .version = version,
    .kind = VGPU_KIND_CPU,
    .input = VGPU_INPUT_SCENE,
    .features = "fill:nonzero fill:evenodd stroke stroke:dash join:miter join:round join:bevel "
                "cap:butt cap:round cap:square paint:solid paint:linear-gradient "
                "paint:radial-gradient spread:pad spread:reflect spread:repeat group-opacity "
                "clip-path mask image text no-anti-alias blend:multiply blend:screen "
                "blend:overlay blend:darken blend:lighten blend:color-dodge blend:color-burn "
                "blend:hard-light blend:soft-light blend:difference blend:exclusion blend:hue "
                "blend:saturation blend:color blend:luminosity blend:plus-lighter",
    .knobs = knobs,
    .knob_count = 2,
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
    snprintf(version, sizeof version, "cairo %s", cairo_version_string());
    return &table;
}
