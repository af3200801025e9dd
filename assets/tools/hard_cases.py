#!/usr/bin/env python3
"""Writes assets/hard/: numerically hard cases for `host stability`.

Each file states in a comment what it exercises and what a correct result is. Run:
    python3 assets/tools/hard_cases.py
"""
import math
import os

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "hard")
NS = 'xmlns="http://www.w3.org/2000/svg"'
cases = {}


def case(name, what, correct, body, view="0 0 100 100", size=100):
    cases[name] = (
        f'<svg {NS} width="{size}" height="{size}" viewBox="{view}">\n'
        f"  <!-- exercises: {what} -->\n  <!-- correct: {correct} -->\n{body}\n</svg>\n"
    )


# Self-intersection and fill rules.
bowtie = "M10 10 L90 90 L90 10 L10 90 Z"
case("bowtie-nonzero", "self-intersecting bow-tie, nonzero", "two triangles, exact area 3200", f'  <path d="{bowtie}" fill-rule="nonzero"/>')
case("bowtie-evenodd", "self-intersecting bow-tie, even-odd", "two triangles, exact area 3200", f'  <path d="{bowtie}" fill-rule="evenodd"/>')
star = "M50 5 L79 95 L2 39 L98 39 L21 95 Z"
case("star-nonzero", "pentagram, nonzero (centre filled)", "filled star incl. the pentagon", f'  <path d="{star}" fill-rule="nonzero"/>')
case("star-evenodd", "pentagram, even-odd (centre hole)", "star points only, pentagon empty", f'  <path d="{star}" fill-rule="evenodd"/>')
case("nested-squares-evenodd", "concentric squares, same direction, even-odd", "a ring: outer 90x90 minus inner 60x60, exact area 4500", '  <path d="M5 5 H95 V95 H5 Z M20 20 H80 V80 H20 Z" fill-rule="evenodd"/>')
case("nested-squares-nonzero", "concentric squares, same direction, nonzero", "full outer square, exact area 8100", '  <path d="M5 5 H95 V95 H5 Z M20 20 H80 V80 H20 Z" fill-rule="nonzero"/>')
case("winding-2", "a square traced twice, nonzero", "one square, exact area 3600", '  <path d="M20 20 H80 V80 H20 Z M20 20 H80 V80 H20 Z"/>')
case("loop-spiral", "polyline crossing itself many times", "closed star polygon, no crash, no NaN", "  <path d=\"" + "M50 50 " + " ".join(f"L{50+45*math.cos(k*2.4):.3f} {50+45*math.sin(k*2.4):.3f}" for k in range(1, 60)) + ' Z" fill-rule="evenodd"/>')
# Coincident, overlapping, nearly parallel edges.
case("coincident-edges", "two squares sharing an edge", "one 80x40 rectangle, exact area 3200", '  <path d="M10 30 H50 V70 H10 Z M50 30 H90 V70 H50 Z"/>')
case("overlapping-edges", "edges that overlap along a segment", "union of two rectangles, exact area 2000+2000-400", '  <path d="M10 10 H60 V50 H10 Z"/>\n  <path d="M40 10 H90 V50 H40 Z"/>')
case("collinear-back-and-forth", "a zero-area spike going out and back", "a square, the spike draws nothing, exact area 3600", '  <path d="M20 20 H80 V50 H95 H80 V80 H20 Z"/>')
case("nearly-parallel", "edges one float step apart", "a very thin sliver, area ~0, no crash", '  <path d="M10 50 L90 50.000004 L90 50.000008 L10 50.000004 Z"/>')
case("many-edges-one-vertex", "200 triangles meeting at one vertex", "a filled disc-like fan", "  <path d=\"" + " ".join(f"M50 50 L{50+40*math.cos(2*math.pi*k/200):.4f} {50+40*math.sin(2*math.pi*k/200):.4f} L{50+40*math.cos(2*math.pi*(k+1)/200):.4f} {50+40*math.sin(2*math.pi*(k+1)/200):.4f} Z" for k in range(200)) + '"/>')
# Huge and tiny coordinates.
for e in [5, 10, 15, 20]:
    s = 10.0 ** e
    case(f"huge-coords-1e{e}", f"coordinates around 1e{e} with the viewBox following", "a centred square like the 100 px case", f'  <rect x="{s+20}" y="{s+20}" width="60" height="60"/>', view=f"{s} {s} 100 100")
for e in [5, 8, 12]:
    s = 10.0 ** -e
    case(f"tiny-coords-1e-{e}", f"a square of side 60e-{e} with the viewBox scaled to it", "a centred square like the 100 px case", f'  <rect x="{20*s}" y="{20*s}" width="{60*s}" height="{60*s}"/>', view=f"0 0 {100*s} {100*s}")
case("huge-path-offscreen", "a path with points at 1e30, crossing the canvas", "a wedge across the canvas, no NaN", '  <path d="M-1e30 50 L1e30 40 L1e30 60 Z"/>')
# Degenerate curves.
case("cubic-controls-on-endpoints", "cubic with both controls on its endpoints (a line)", "a triangle-like shape with straight sides", '  <path d="M10 90 C10 90 90 90 90 90 L50 10 Z"/>')
case("cubic-cusp", "cubic with a cusp", "a pointed shape, no NaN at the cusp", '  <path d="M10 80 C90 10 10 10 90 80 Z"/>')
case("cubic-loop", "cubic that loops over itself", "a filled loop", '  <path d="M10 50 C120 -20 120 120 10 50 Z" fill-rule="evenodd"/>')
case("cubic-flat", "cubic with all four points collinear", "zero area, draws nothing", '  <path d="M10 50 C30 50 60 50 90 50 Z"/>')
case("quad-degenerate", "quadratic with its control on an endpoint", "a triangle", '  <path d="M10 90 Q10 90 90 90 L50 10 Z"/>')
case("zero-length-segments", "repeated points and zero-length segments", "a square, exact area 3600", '  <path d="M20 20 L20 20 L80 20 L80 20 L80 80 L20 80 L20 80 Z"/>')
case("zero-length-stroke-round-cap", "a zero-length subpath with round caps", "a dot of diameter 20", '  <path d="M50 50 L50 50" stroke="black" stroke-width="20" stroke-linecap="round"/>')
case("thin-sliver", "a triangle 1e-3 px wide", "a nearly invisible sliver, no crash", '  <path d="M10 10 L90 90 L90.001 90 Z"/>')
case("tiny-subpaths", "10,000 subpaths far below a pixel", "draws almost nothing, no hang", "  <path d=\"" + " ".join(f"M{10+(k%100)*0.8:.2f} {10+(k//100)*0.8:.2f} h0.01 v0.01 h-0.01 Z" for k in range(10000)) + '"/>')
# Strokes.
case("very-wide-stroke", "stroke 10x wider than the path", "a large rounded blob covering the canvas", '  <path d="M45 45 L55 55" stroke="black" stroke-width="200" stroke-linecap="round"/>')
case("sharp-miter", "a 1-degree angle with a high miter limit", "a long spike, clipped at the limit", '  <path d="M10 50 L90 49 L10 48" fill="none" stroke="black" stroke-width="4" stroke-miterlimit="1000"/>')
case("sharp-miter-bevel", "a 1-degree angle at the default miter limit", "a bevel, no spike", '  <path d="M10 50 L90 49 L10 48" fill="none" stroke="black" stroke-width="4"/>')
case("hairline", "a stroke 0.01 px wide", "a faint line, not nothing, not a bold line", '  <path d="M10 50 L90 50" stroke="black" stroke-width="0.01"/>')
case("zero-width-stroke", "a stroke of width 0", "nothing drawn", '  <path d="M10 50 L90 50" stroke="black" stroke-width="0"/>')
case("dash-tiny-period", "dashes of 0.01 on a long path (10,000 dashes)", "a grey-looking line, no hang", '  <path d="M10 50 L90 50" stroke="black" stroke-width="4" stroke-dasharray="0.005 0.005"/>')
case("dash-huge-period", "a dash period of 1e9", "a solid line", '  <path d="M10 50 L90 50" stroke="black" stroke-width="4" stroke-dasharray="1e9 1e9"/>')
case("dash-zero-sum", "dash array summing to zero", "ignored: a solid line", '  <path d="M10 50 L90 50" stroke="black" stroke-width="4" stroke-dasharray="0 0"/>')
case("stroke-self-overlap", "a stroke crossing itself many times", "a scribble of uniform darkness", "  <path d=\"M10 10 " + " ".join(f"L{90 if k%2 else 10} {10+k*2}" for k in range(1, 40)) + '" fill="none" stroke="black" stroke-width="3" stroke-linejoin="round"/>')
case("curve-stroke-tight", "a stroke wider than the curve's radius", "a filled blob, no holes", '  <path d="M40 50 C40 30 60 30 60 50" fill="none" stroke="black" stroke-width="40"/>')
# Off-canvas geometry crossing the canvas.
case("offcanvas-crossing", "a huge triangle whose vertices are far off-canvas", "the canvas covered by the triangle's middle", '  <path d="M-100000 -100000 L100000 50 L-100000 100000 Z"/>')
case("offcanvas-stroke", "a stroke far off-canvas whose width reaches in", "a band across the top", '  <path d="M-1e6 -40 L1e6 -40" stroke="black" stroke-width="100"/>')
case("nan-like-values", "attributes with NaN and Infinity", "invalid values ignored, the valid square drawn", '  <rect x="NaN" width="Infinity" height="5"/>\n  <rect x="20" y="20" width="60" height="60"/>')
case("gradient-zero-length", "a linear gradient whose start equals its end", "the last stop colour (SVG rule)", '  <defs><linearGradient id="g" x1="0.5" x2="0.5"><stop offset="0" stop-color="red"/><stop offset="1" stop-color="blue"/></linearGradient></defs>\n  <rect x="10" y="10" width="80" height="80" fill="url(#g)"/>')
case("radial-focal-on-edge", "a radial gradient with its focal point on the circle", "a smooth cone, no NaN", '  <defs><radialGradient id="g" fx="1" fy="0.5"><stop offset="0" stop-color="yellow"/><stop offset="1" stop-color="green"/></radialGradient></defs>\n  <circle cx="50" cy="50" r="40" fill="url(#g)"/>')
case("transform-singular", "a transform that collapses to a line", "nothing drawn", '  <rect x="10" y="10" width="80" height="80" transform="matrix(1 1 1 1 0 0)"/>')


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    for name, text in cases.items():
        with open(os.path.join(OUT, name + ".svg"), "w") as f:
            f.write(text)
    print(f"wrote {len(cases)} cases to {OUT}")
