/*
 * A minimal vgpu-bench renderer in C (C ABI version 2, display-list input): solid fills under
 * both fill rules, curves flattened into 16 segments, 4 x 4 samples per pixel. Everything else
 * is left out of `features`, so the host never sends it such a scene.
 *
 * Build it out of tree against a checkout of vgpu-bench, then check it:
 *
 *     cc -shared -fPIC -O2 -I /path/to/vgpu-bench/plugin-api/include renderer.c \
 *        -o /path/to/vgpu-bench/plugins/libmy_c_renderer.so
 *     /path/to/vgpu-bench/target/release/host check-plugin plugins/libmy_c_renderer.so
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#include <stdlib.h>
#include <string.h>

#include "vgpu_plugin.h"

typedef struct edge { double x0, y0, x1, y1; } edge;

typedef struct renderer {
    const vgpu_scene *scene;  /* valid until the next prepare (the header's rule) */
    uint32_t width, height;
    uint8_t *pixels;          /* premultiplied RGBA8, width * height * 4 */
    edge *edges;
    size_t edge_count, edge_cap;
} renderer;

static void *create(vgpu_error *err) { (void)err; return calloc(1, sizeof(renderer)); }

static void destroy(void *self)
{
    renderer *r = self;
    free(r->pixels);
    free(r->edges);
    free(r);
}

static int init(void *self, const vgpu_init_options *o, vgpu_property_out *props, size_t cap,
                size_t *count, vgpu_error *err)
{
    (void)self, (void)o, (void)props, (void)cap, (void)err;
    *count = 0;
    return VGPU_OK;
}

static int prepare(void *self, const vgpu_scene *scene, uint32_t width, uint32_t height,
                   const vgpu_knob_value *knobs, size_t knob_count, vgpu_error *err)
{
    renderer *r = self;
    (void)knobs, (void)knob_count, (void)err;
    r->scene = scene;
    if (r->width != width || r->height != height || !r->pixels) {
        free(r->pixels);
        r->pixels = malloc((size_t)width * height * 4);
        r->width = width, r->height = height;
    }
    return r->pixels ? VGPU_OK : VGPU_ERR_INTERNAL;
}

static void add_edge(renderer *r, double x0, double y0, double x1, double y1)
{
    if (y0 == y1)
        return;
    if (r->edge_count == r->edge_cap) {
        r->edge_cap = r->edge_cap ? r->edge_cap * 2 : 64;
        r->edges = realloc(r->edges, r->edge_cap * sizeof(edge));
    }
    r->edges[r->edge_count++] = (edge){x0, y0, x1, y1};
}

/* The path's edges in output pixels, every subpath closed. */
static void flatten(renderer *r, const vgpu_path *p, const vgpu_transform *t, double sx, double sy)
{
    double px = 0, py = 0, start_x = 0, start_y = 0;
    size_t k = 0;
#define MAP(q, X, Y) (X = (t->a * (q).x + t->c * (q).y + t->e) * sx, Y = (t->b * (q).x + t->d * (q).y + t->f) * sy)
    for (size_t i = 0; i < p->verb_count; i++) {
        uint8_t v = p->verbs[i];
        size_t need = v == VGPU_VERB_QUAD_TO ? 2 : v == VGPU_VERB_CUBIC_TO ? 3 : v == VGPU_VERB_CLOSE ? 0 : 1;
        if (k + need > p->point_count)
            break;
        double x[4] = {px}, y[4] = {py};
        for (size_t j = 0; j < need; j++)
            MAP(p->points[k + j], x[j + 1], y[j + 1]);
        k += need;
        if (v == VGPU_VERB_MOVE_TO) {
            add_edge(r, px, py, start_x, start_y);
            px = start_x = x[1], py = start_y = y[1];
        } else if (v == VGPU_VERB_LINE_TO) {
            add_edge(r, px, py, x[1], y[1]);
            px = x[1], py = y[1];
        } else if (v == VGPU_VERB_CLOSE) {
            add_edge(r, px, py, start_x, start_y);
            px = start_x, py = start_y;
        } else {
            for (int s = 1; s <= 16; s++) {
                double u = s / 16.0, w = 1 - u, qx, qy;
                if (v == VGPU_VERB_QUAD_TO) {
                    qx = w * w * x[0] + 2 * w * u * x[1] + u * u * x[2];
                    qy = w * w * y[0] + 2 * w * u * y[1] + u * u * y[2];
                } else {
                    qx = w * w * w * x[0] + 3 * w * w * u * x[1] + 3 * w * u * u * x[2] + u * u * u * x[3];
                    qy = w * w * w * y[0] + 3 * w * w * u * y[1] + 3 * w * u * u * y[2] + u * u * u * y[3];
                }
                add_edge(r, px, py, qx, qy);
                px = qx, py = qy;
            }
        }
    }
    add_edge(r, px, py, start_x, start_y);
#undef MAP
}

typedef struct crossing { double x; int dir; } crossing;

static int by_x(const void *a, const void *b)
{
    double d = ((const crossing *)a)->x - ((const crossing *)b)->x;
    return d < 0 ? -1 : d > 0;
}

static void fill(renderer *r, const vgpu_color *c, float opacity, int evenodd)
{
    uint32_t w = r->width;
    float *coverage = calloc(w, sizeof(float));
    crossing *xs = malloc((r->edge_count + 1) * sizeof(crossing));
    float a = c->a * opacity;
    for (uint32_t y = 0; y < r->height; y++) {
        memset(coverage, 0, w * sizeof(float));
        for (int sub = 0; sub < 4; sub++) {
            double sy = y + (sub + 0.5) / 4;
            size_t n = 0;
            for (size_t e = 0; e < r->edge_count; e++) {
                const edge *g = &r->edges[e];
                if ((sy >= g->y0) != (sy >= g->y1))
                    xs[n++] = (crossing){g->x0 + (sy - g->y0) * (g->x1 - g->x0) / (g->y1 - g->y0),
                                         g->y1 > g->y0 ? 1 : -1};
            }
            qsort(xs, n, sizeof(crossing), by_x);
            int winding = 0;
            for (size_t i = 0; i + 1 < n; i++) {
                winding += xs[i].dir;
                if (evenodd ? !(winding & 1) : winding == 0)
                    continue;
                /* Samples at x + (j + 0.5) / 4 inside [xs[i].x, xs[i + 1].x). */
                for (long s = (long)(xs[i].x * 4 - 0.5) + 1; s >= 0 && s / 4 < (long)w; s++) {
                    double sx = (s + 0.5) / 4;
                    if (sx < xs[i].x) continue;
                    if (sx >= xs[i + 1].x) break;
                    coverage[s / 4] += 1.0f / 16;
                }
            }
        }
        for (uint32_t x = 0; x < w; x++) {
            float k = coverage[x] * a;
            if (k <= 0)
                continue;
            uint8_t *px = r->pixels + ((size_t)y * w + x) * 4;
            float src[4] = {c->r * k, c->g * k, c->b * k, k};
            for (int ch = 0; ch < 4; ch++)
                px[ch] = (uint8_t)(src[ch] * 255 + px[ch] * (1 - k) + 0.5f);
        }
    }
    free(coverage);
    free(xs);
}

static int render(void *self, vgpu_error *err)
{
    renderer *r = self;
    (void)err;
    const vgpu_scene *s = r->scene;
    memset(r->pixels, 0, (size_t)r->width * r->height * 4);
    double sx = r->width / s->width, sy = r->height / s->height;
    for (size_t i = 0; i < s->command_count; i++) {
        const vgpu_command *c = &s->commands[i];
        if (c->kind != VGPU_CMD_FILL || c->paint.kind != VGPU_PAINT_SOLID || c->path >= s->path_count)
            continue;
        r->edge_count = 0;
        flatten(r, &s->paths[c->path], &c->transform, sx, sy);
        fill(r, &c->paint.color, c->opacity, c->fill_rule == VGPU_FILL_EVENODD);
    }
    return VGPU_OK;
}

static int read_pixels(void *self, const uint8_t **pixels, size_t *stride, vgpu_error *err)
{
    renderer *r = self;
    (void)err;
    *pixels = r->pixels;
    *stride = (size_t)r->width * 4;
    return VGPU_OK;
}

static const vgpu_plugin_v2 table = {
    .abi_version = VGPU_C_ABI_VERSION,
    .struct_size = sizeof(vgpu_plugin_v2),
    .name = "my-c-renderer",
    .version = "0.1.0",
    .kind = VGPU_KIND_CPU,
    .input = VGPU_INPUT_SCENE,
    .features = "fill:nonzero fill:evenodd paint:solid",
    .pixel_format = VGPU_FORMAT_RGBA8,
    .alpha = VGPU_ALPHA_PREMULTIPLIED,
    .create = create,
    .destroy = destroy,
    .init = init,
    .prepare = prepare,
    .render = render,
    .read_pixels = read_pixels,
    .stats = NULL,
};

const void *vgpu_plugin_entry(void) { return &table; }
