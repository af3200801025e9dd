/*
 * vgpu-bench renderer plugin: Qt 5's QPainter on a QImage (the raster paint engine, CPU),
 * drawing the host's display list through the C ABI version 2
 * (plugin-api/include/vgpu_plugin.h). No QGuiApplication is needed to paint on a QImage.
 *
 *     c++ -shared -fPIC -O2 -I plugin-api/include plugins/qpainter/qpainter.cpp \
 *         $(pkg-config --cflags --libs Qt5Gui) -o plugins/libvgpu_qpainter.so
 *
 * prepare: paths become QPainterPaths once, images QImages. render: the list is replayed onto
 * the cleared ARGB32_Premultiplied target; layers are offscreen QImages composited with their
 * opacity and composition mode; clip paths are Qt clip paths (the union of a clip's shapes,
 * nested clips intersected); masks are rendered offscreen and multiplied in (DestinationIn)
 * from their luminance or alpha. read_pixels: premultiplied BGRA8 (Qt's ARGB32 on a
 * little-endian machine), Qt's stride; the host converts. Every entry point catches C++
 * exceptions: none may unwind into the host.
 *
 * SPDX-License-Identifier: MIT OR Apache-2.0
 */
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <vector>

#include <QImage>
#include <QLinearGradient>
#include <QPainter>
#include <QPainterPath>
#include <QRadialGradient>

#include "vgpu_plugin.h"

namespace {

struct Renderer {
    const vgpu_scene *scene = nullptr;
    int width = 0, height = 0;
    bool antialias = true;
    QImage target;
    std::vector<QPainterPath> paths;
    std::vector<QImage> images;
    unsigned long frames = 0, layers = 0;
};

int fail(vgpu_error *err, int code, const char *msg)
{
    std::snprintf(err->message, sizeof err->message, "%s", msg);
    return code;
}

/* Runs `f`, turning any C++ exception into VGPU_ERR_INTERNAL: nothing unwinds into C. */
template <typename F> int guarded(vgpu_error *err, F f)
{
    try {
        return f();
    } catch (const std::exception &e) {
        return fail(err, VGPU_ERR_INTERNAL, e.what());
    } catch (...) {
        return fail(err, VGPU_ERR_INTERNAL, "an unknown C++ exception");
    }
}

QTransform transform(const vgpu_transform &t)
{
    return QTransform(t.a, t.b, t.c, t.d, t.e, t.f);
}

QColor color(const vgpu_color &c, float opacity)
{
    QColor q;
    q.setRgbF(c.r, c.g, c.b, std::min(1.0f, std::max(0.0f, c.a * opacity)));
    return q;
}

QPainterPath build_path(const vgpu_path &p)
{
    QPainterPath out;
    size_t k = 0;
    for (size_t i = 0; i < p.verb_count; i++) {
        const vgpu_point *q = p.points + k;
        switch (p.verbs[i]) {
        case VGPU_VERB_MOVE_TO:
            if (k + 1 > p.point_count) return out;
            out.moveTo(q[0].x, q[0].y);
            k += 1;
            break;
        case VGPU_VERB_LINE_TO:
            if (k + 1 > p.point_count) return out;
            out.lineTo(q[0].x, q[0].y);
            k += 1;
            break;
        case VGPU_VERB_QUAD_TO:
            if (k + 2 > p.point_count) return out;
            out.quadTo(q[0].x, q[0].y, q[1].x, q[1].y);
            k += 2;
            break;
        case VGPU_VERB_CUBIC_TO:
            if (k + 3 > p.point_count) return out;
            out.cubicTo(q[0].x, q[0].y, q[1].x, q[1].y, q[2].x, q[2].y);
            k += 3;
            break;
        case VGPU_VERB_CLOSE:
            out.closeSubpath();
            break;
        default:
            return out;
        }
    }
    return out;
}

QBrush brush(const vgpu_paint &p, float opacity)
{
    if (p.kind == VGPU_PAINT_SOLID)
        return QBrush(color(p.color, opacity));
    if (p.stop_count == 0)
        return QBrush(Qt::NoBrush);
    const vgpu_color &last = p.stops[p.stop_count - 1].color;
    bool degenerate = p.stop_count < 2 ||
                      (p.kind == VGPU_PAINT_LINEAR && p.start.x == p.end.x && p.start.y == p.end.y) ||
                      (p.kind == VGPU_PAINT_RADIAL && p.radius <= 0);
    if (degenerate) /* SVG: a gradient without length paints its last stop */
        return QBrush(color(last, opacity));
    std::unique_ptr<QGradient> g;
    if (p.kind == VGPU_PAINT_LINEAR)
        g.reset(new QLinearGradient(p.start.x, p.start.y, p.end.x, p.end.y));
    else
        g.reset(new QRadialGradient(QPointF(p.center.x, p.center.y), p.radius,
                                    QPointF(p.focal.x, p.focal.y), p.focal_radius));
    for (size_t i = 0; i < p.stop_count; i++)
        g->setColorAt(std::min(1.0f, std::max(0.0f, p.stops[i].offset)),
                      color(p.stops[i].color, opacity));
    g->setSpread(p.spread == VGPU_SPREAD_REFLECT  ? QGradient::ReflectSpread
                 : p.spread == VGPU_SPREAD_REPEAT ? QGradient::RepeatSpread
                                                  : QGradient::PadSpread);
    QBrush b(*g);
    b.setTransform(transform(p.transform));
    return b;
}

QPainter::CompositionMode mode(uint32_t blend)
{
    static const QPainter::CompositionMode modes[] = {
        QPainter::CompositionMode_SourceOver, QPainter::CompositionMode_Multiply,
        QPainter::CompositionMode_Screen,     QPainter::CompositionMode_Overlay,
        QPainter::CompositionMode_Darken,     QPainter::CompositionMode_Lighten,
        QPainter::CompositionMode_ColorDodge, QPainter::CompositionMode_ColorBurn,
        QPainter::CompositionMode_HardLight,  QPainter::CompositionMode_SoftLight,
        QPainter::CompositionMode_Difference, QPainter::CompositionMode_Exclusion,
    };
    return blend < sizeof modes / sizeof modes[0] ? modes[blend] : QPainter::CompositionMode_Plus;
}

struct Frame {
    Renderer *r;
    QTransform view;
};

QImage blank(const Frame &f)
{
    QImage img(f.r->width, f.r->height, QImage::Format_ARGB32_Premultiplied);
    img.fill(Qt::transparent);
    return img;
}

void draw_list(QPainter &p, const Frame &f, const vgpu_command *cmds, size_t n, size_t *image);

/* Intersects the painter's clip with clip `index` and the clips that clip it. */
void apply_clip(QPainter &p, const Frame &f, int32_t index)
{
    const vgpu_scene *s = f.r->scene;
    for (int depth = 0; index >= 0 && (size_t)index < s->clip_count && depth < 64; depth++) {
        const vgpu_clip &c = s->clips[index];
        QPainterPath united;
        for (size_t i = 0; i < c.shape_count; i++) {
            const vgpu_clip_shape &sh = c.shapes[i];
            if (sh.path >= f.r->paths.size())
                continue;
            QPainterPath one = f.r->paths[sh.path];
            one.setFillRule(sh.rule == VGPU_FILL_EVENODD ? Qt::OddEvenFill : Qt::WindingFill);
            one = (transform(sh.transform) * f.view).map(one);
            united = c.shape_count == 1 ? one : united.united(one);
        }
        p.setClipPath(united, p.hasClipping() ? Qt::IntersectClip : Qt::ReplaceClip);
        index = c.clip;
    }
}

/* Multiplies `layer` by the coverage of mask `index` (luminance times alpha, or alpha). */
void apply_mask(QImage &layer, const Frame &f, int32_t index)
{
    const vgpu_scene *s = f.r->scene;
    const vgpu_mask &m = s->masks[index];
    QImage content = blank(f);
    {
        QPainter p(&content);
        p.setRenderHint(QPainter::Antialiasing, f.r->antialias);
        QPainterPath rect;
        rect.addRect(m.x, m.y, m.width, m.height);
        p.setClipPath((transform(m.transform) * f.view).map(rect));
        size_t no_images = static_cast<size_t>(-1);
        draw_list(p, f, m.commands, m.command_count, &no_images);
    }
    if (m.mask >= 0 && (size_t)m.mask < s->mask_count && m.mask != index)
        apply_mask(content, f, m.mask);
    /* Coverage as an alpha-only image, then DestinationIn. */
    QImage coverage(f.r->width, f.r->height, QImage::Format_ARGB32_Premultiplied);
    for (int y = 0; y < f.r->height; y++) {
        const QRgb *src = reinterpret_cast<const QRgb *>(content.constScanLine(y));
        QRgb *dst = reinterpret_cast<QRgb *>(coverage.scanLine(y));
        for (int x = 0; x < f.r->width; x++) {
            QRgb c = src[x]; /* premultiplied */
            double v = m.kind == VGPU_MASK_ALPHA
                           ? qAlpha(c)
                           : 0.2125 * qRed(c) + 0.7154 * qGreen(c) + 0.0721 * qBlue(c);
            int a = std::min(255, static_cast<int>(v + 0.5));
            dst[x] = qRgba(0, 0, 0, a);
        }
    }
    QPainter p(&layer);
    p.setCompositionMode(QPainter::CompositionMode_DestinationIn);
    p.drawImage(0, 0, coverage);
}

void draw_list(QPainter &p, const Frame &f, const vgpu_command *cmds, size_t n, size_t *image)
{
    const vgpu_scene *s = f.r->scene;
    for (size_t i = 0; i < n; i++) {
        const vgpu_command &c = cmds[i];
        switch (c.kind) {
        case VGPU_CMD_FILL: {
            if (c.path >= f.r->paths.size())
                break;
            QPainterPath path = f.r->paths[c.path];
            path.setFillRule(c.fill_rule == VGPU_FILL_EVENODD ? Qt::OddEvenFill : Qt::WindingFill);
            p.save();
            p.setTransform(transform(c.transform) * f.view);
            if (!c.anti_alias)
                p.setRenderHint(QPainter::Antialiasing, false);
            p.fillPath(path, brush(c.paint, c.opacity));
            p.restore();
            break;
        }
        case VGPU_CMD_STROKE: {
            if (c.path >= f.r->paths.size() || !(c.stroke.width > 0))
                break;
            QPen pen(brush(c.paint, c.opacity), c.stroke.width);
            pen.setCapStyle(c.stroke.cap == VGPU_CAP_ROUND    ? Qt::RoundCap
                            : c.stroke.cap == VGPU_CAP_SQUARE ? Qt::SquareCap
                                                              : Qt::FlatCap);
            pen.setJoinStyle(c.stroke.join == VGPU_JOIN_ROUND   ? Qt::RoundJoin
                             : c.stroke.join == VGPU_JOIN_BEVEL ? Qt::BevelJoin
                                                                : Qt::SvgMiterJoin);
            /* With Qt::SvgMiterJoin the limit is SVG's (Qt::MiterJoin would count from the
             * join point, SVG 4 = Qt 2): halving it here made the zigzag check 1.4% off. */
            pen.setMiterLimit(c.stroke.miter_limit);
            if (c.stroke.dash_count > 0) {
                /* Qt's dashes are in units of the pen width. */
                QVector<qreal> dashes;
                double sum = 0;
                for (size_t d = 0; d < c.stroke.dash_count; d++) {
                    dashes << c.stroke.dashes[d] / c.stroke.width;
                    sum += c.stroke.dashes[d];
                }
                if (sum > 0) {
                    pen.setDashPattern(dashes);
                    pen.setDashOffset(c.stroke.dash_offset / c.stroke.width);
                }
            }
            p.save();
            p.setTransform(transform(c.transform) * f.view);
            if (!c.anti_alias)
                p.setRenderHint(QPainter::Antialiasing, false);
            p.strokePath(f.r->paths[c.path], pen);
            p.restore();
            break;
        }
        case VGPU_CMD_PUSH_LAYER: {
            size_t depth = 1, end = i + 1;
            for (; end < n && depth > 0; end++) {
                if (cmds[end].kind == VGPU_CMD_PUSH_LAYER)
                    depth++;
                else if (cmds[end].kind == VGPU_CMD_POP_LAYER)
                    depth--;
            }
            f.r->layers++;
            QImage layer = blank(f);
            {
                QPainter lp(&layer);
                lp.setRenderHint(QPainter::Antialiasing, f.r->antialias);
                lp.setRenderHint(QPainter::SmoothPixmapTransform, true);
                draw_list(lp, f, cmds + i + 1, end - i - 2, image);
            }
            if (c.mask >= 0 && (size_t)c.mask < s->mask_count)
                apply_mask(layer, f, c.mask);
            p.save();
            p.resetTransform();
            apply_clip(p, f, c.clip);
            p.setOpacity(c.opacity);
            p.setCompositionMode(mode(c.blend));
            p.drawImage(0, 0, layer);
            p.restore();
            i = end - 1;
            break;
        }
        case VGPU_CMD_IMAGE: {
            if (*image >= f.r->images.size())
                break;
            const QImage &img = f.r->images[(*image)++];
            p.save();
            p.setTransform(transform(c.transform) * f.view);
            p.setRenderHint(QPainter::SmoothPixmapTransform, c.smooth != 0);
            p.drawImage(QRectF(0, 0, c.image_width, c.image_height), img);
            p.restore();
            break;
        }
        default:
            break;
        }
    }
}

void *create(vgpu_error *err)
{
    try {
        return new Renderer();
    } catch (...) {
        fail(err, VGPU_ERR_INTERNAL, "out of memory");
        return nullptr;
    }
}

void destroy(void *self)
{
    delete static_cast<Renderer *>(self);
}

int init(void *self, const vgpu_init_options *options, vgpu_property_out *props, size_t cap,
         size_t *count, vgpu_error *err)
{
    (void)self;
    (void)options;
    (void)err;
    *count = 0;
    if (cap >= 1) {
        std::snprintf(props[0].key, sizeof props[0].key, "backend");
        std::snprintf(props[0].value, sizeof props[0].value, "QPainter raster engine (Qt %s)",
                      qVersion());
        *count = 1;
    }
    return VGPU_OK;
}

int prepare(void *self, const vgpu_scene *scene, uint32_t width, uint32_t height,
            const vgpu_knob_value *knobs, size_t knob_count, vgpu_error *err)
{
    return guarded(err, [&] {
        Renderer *r = static_cast<Renderer *>(self);
        r->antialias = true;
        for (size_t i = 0; i < knob_count; i++)
            if (std::strcmp(knobs[i].name, "antialias") == 0)
                r->antialias = knobs[i].int_value != 0;
        /* Mask content is drawn without the main list's images: refuse such masks rather
         * than draw them wrong. */
        for (size_t m = 0; m < scene->mask_count; m++)
            for (size_t i = 0; i < scene->masks[m].command_count; i++)
                if (scene->masks[m].commands[i].kind == VGPU_CMD_IMAGE)
                    return fail(err, VGPU_ERR_UNSUPPORTED, "needs an image inside a mask");
        r->scene = scene;
        if (r->target.isNull() || r->width != (int)width || r->height != (int)height) {
            r->target = QImage((int)width, (int)height, QImage::Format_ARGB32_Premultiplied);
            if (r->target.isNull())
                return fail(err, VGPU_ERR_INVALID_INPUT, "Qt cannot make an image of that size");
            r->width = (int)width;
            r->height = (int)height;
        }
        r->paths.clear();
        r->paths.reserve(scene->path_count);
        for (size_t i = 0; i < scene->path_count; i++)
            r->paths.push_back(build_path(scene->paths[i]));
        r->images.clear();
        for (size_t i = 0; i < scene->command_count; i++) {
            const vgpu_command &c = scene->commands[i];
            if (c.kind != VGPU_CMD_IMAGE)
                continue;
            QImage straight(c.rgba8, (int)c.image_width, (int)c.image_height,
                            (int)c.image_width * 4, QImage::Format_RGBA8888);
            r->images.push_back(straight.convertToFormat(QImage::Format_ARGB32_Premultiplied));
        }
        return VGPU_OK;
    });
}

int render(void *self, vgpu_error *err)
{
    return guarded(err, [&] {
        Renderer *r = static_cast<Renderer *>(self);
        if (!r->scene || r->target.isNull())
            return fail(err, VGPU_ERR_INTERNAL, "render before prepare");
        r->target.fill(Qt::transparent);
        Frame f{r, QTransform::fromScale(r->width / (r->scene->width > 0 ? r->scene->width : 1),
                                         r->height / (r->scene->height > 0 ? r->scene->height : 1))};
        r->layers = 0;
        QPainter p(&r->target);
        p.setRenderHint(QPainter::Antialiasing, r->antialias);
        p.setRenderHint(QPainter::SmoothPixmapTransform, true);
        size_t image = 0;
        draw_list(p, f, r->scene->commands, r->scene->command_count, &image);
        p.end();
        r->frames++;
        return VGPU_OK;
    });
}

int read_pixels(void *self, const uint8_t **pixels, size_t *stride, vgpu_error *err)
{
    Renderer *r = static_cast<Renderer *>(self);
    if (r->target.isNull())
        return fail(err, VGPU_ERR_INTERNAL, "read_pixels before prepare");
    *pixels = r->target.constBits();
    *stride = static_cast<size_t>(r->target.bytesPerLine());
    return VGPU_OK;
}

int stats(void *self, vgpu_counter *counters, size_t cap, size_t *count, vgpu_error *err)
{
    (void)err;
    Renderer *r = static_cast<Renderer *>(self);
    const char *names[] = {"paths", "layers", "frames"};
    double values[] = {(double)r->paths.size(), (double)r->layers, (double)r->frames};
    *count = 0;
    for (size_t i = 0; i < 3 && i < cap; i++) {
        std::snprintf(counters[i].name, sizeof counters[i].name, "%s", names[i]);
        counters[i].value = values[i];
        *count = i + 1;
    }
    return VGPU_OK;
}

const vgpu_knob_spec knobs[] = {{
    "antialias", "QPainter::Antialiasing on every draw", VGPU_KNOB_BOOL, nullptr, 0, 0, 0, 0,
    nullptr, 0, 1,
}};

char version[64];

vgpu_plugin_v2 make_table()
{
    vgpu_plugin_v2 t{};
    t.abi_version = VGPU_C_ABI_VERSION;
    t.struct_size = sizeof(vgpu_plugin_v2);
    t.name = "qpainter";
    t.version = version;
    t.kind = VGPU_KIND_CPU;
    t.input = VGPU_INPUT_SCENE;
    /* Qt's plus-lighter, hue, saturation, color and luminosity modes do not exist. */
    t.features = "fill:nonzero fill:evenodd stroke stroke:dash join:miter join:round join:bevel "
                 "cap:butt cap:round cap:square paint:solid paint:linear-gradient "
                 "paint:radial-gradient spread:pad spread:reflect spread:repeat group-opacity "
                 "clip-path mask image text no-anti-alias blend:multiply blend:screen "
                 "blend:overlay blend:darken blend:lighten blend:color-dodge blend:color-burn "
                 "blend:hard-light blend:soft-light blend:difference blend:exclusion";
    t.knobs = knobs;
    t.knob_count = 1;
    t.pixel_format = VGPU_FORMAT_BGRA8;
    t.alpha = VGPU_ALPHA_PREMULTIPLIED;
    t.create = create;
    t.destroy = destroy;
    t.init = init;
    t.prepare = prepare;
    t.render = render;
    t.read_pixels = read_pixels;
    t.stats = stats;
    return t;
}

const vgpu_plugin_v2 table = make_table();

} // namespace

extern "C" const void *vgpu_plugin_entry(void)
{
    std::snprintf(version, sizeof version, "Qt %s QPainter", qVersion());
    return &table;
}
