"""How long the heaviest SVGs take that the parser's limits still accept, and how fast it refuses.

Run by hand: ``python bench/svg_limits.py [--4k]``. Prints each case's time to a
target grid (or to its error) at 800 x 600 px, m = 25 (and with --4k also at
3840 x 2160 px, m = 13, 296 x 168 cells), as a ratio to a one-rectangle drawing
and in seconds, with the rasterising work the limit counts (paint.raster_work).
Each case is near one limit: the element count, the outline points, the points
of one path, or the work of rasterising.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.fit import place_drawing
from afterimage_video.shapes.raster.paint import max_work, raster_work
from afterimage_video.shapes.raster.raster import MAX_OUTLINE_POINTS, union_bounds
from afterimage_video.shapes.svg.drawing import MAX_POINTS, read_svg
from afterimage_video.shapes.svg.xml import MAX_ELEMENTS
from afterimage_video.shapes.target import SvgTarget, target_layer

OPEN = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 1000 1000">'
FILLS = ("white", "black")
ELEMENTS = MAX_ELEMENTS - 1


def one_rect() -> str:
    return '<rect width="500" height="500" fill="white"/>'


def overlapping_rects() -> str:
    return "".join(
        f'<rect x="{k % 500}" y="{k % 400}" width="500" height="500" fill="{FILLS[k % 2]}"/>'
        for k in range(ELEMENTS)
    )


def concentric_circles() -> str:
    step = 500 / ELEMENTS
    return "".join(
        f'<circle cx="500" cy="500" r="{500 - k * step:.3f}" fill="{FILLS[k % 2]}"/>'
        for k in range(ELEMENTS)
    )


def frames() -> str:
    """Square rings (even-odd) over the whole drawing: no cell is ever covered outright."""

    def frame(k: int) -> str:
        o, s = k % 50, 1000 - 2 * (k % 50)
        outer = f"M {o} {o} h {s} v {s} h -{s} z"
        inner = f"M {o + 3} {o + 3} h {s - 6} v {s - 6} h -{s - 6} z"
        return f'<path fill-rule="evenodd" fill="{FILLS[k % 2]}" d="{outer} {inner}"/>'

    return "".join(frame(k) for k in range(ELEMENTS))


def nested_squares() -> str:
    """Paths of ten nested squares each (even-odd), up to the outline-point limit."""

    def path(k: int) -> str:
        squares = " ".join(
            f"M {k % 7 + 40 * j} {k % 7 + 40 * j} h {1000 - 2 * (k % 7) - 80 * j}"
            f" v {1000 - 2 * (k % 7) - 80 * j} h -{1000 - 2 * (k % 7) - 80 * j} z"
            for j in range(10)
        )
        return f'<path fill-rule="evenodd" fill="{FILLS[k % 2]}" d="{squares}"/>'

    return "".join(path(k) for k in range(MAX_POINTS // 50 - 1))


def longest_polygon() -> str:
    points = " ".join(f"{k * 37 % 1000},{k * 91 % 1000}" for k in range(MAX_OUTLINE_POINTS - 1))
    return f'<polygon points="{points}" fill="white"/>'


def long_stroke() -> str:
    points = " ".join(f"{k * 37 % 1000},{k * 91 % 1000}" for k in range(10_000))
    return f'<polyline points="{points}" fill="none" stroke="white" stroke-width="3"/>'


def zigzag() -> str:
    """Polygons of a thousand near-vertical teeth: FreeType's slowest kind of outline."""
    points = " ".join(f"{i * 1000 / 999:.2f},{0 if i % 2 else 1000}" for i in range(999))
    return "".join(f'<polygon points="{points}" fill="white"/>' for _ in range(99))


def path_over_the_limit() -> str:
    return '<path fill="white" d="M0 0' + " l1 1 -1 1" * 190_000 + '"/>'


def entity_bomb() -> str:
    return "<desc>&j;</desc>"


CASES: list[tuple[str, Callable[[], str]]] = [
    ("one rectangle (baseline)", one_rect),
    (f"{ELEMENTS:,} overlapping large rectangles", overlapping_rects),
    (f"{ELEMENTS:,} concentric circles", concentric_circles),
    (f"{ELEMENTS:,} square rings", frames),
    (f"{MAX_POINTS // 50 - 1:,} paths of 10 nested squares", nested_squares),
    (f"a polygon of {MAX_OUTLINE_POINTS - 1:,} points", longest_polygon),
    ("a 10,000-point polyline, stroked", long_stroke),
    ("99 polygons of 1,000 vertical teeth", zigzag),
    ("a 380,000-point path (refused)", path_over_the_limit),
]


def timed(path: Path, geometry: Geometry) -> tuple[float, str]:
    start = time.perf_counter()
    try:
        target_layer(SvgTarget(path, background=2), geometry, 3)
        outcome = "drawn"
    except ShapeError as error:
        outcome = "refused: " + str(error).split(": ", 2)[-1][:48]
    return time.perf_counter() - start, outcome


def work(path: Path, geometry: Geometry) -> str:
    try:
        drawing = read_svg(path)
    except ShapeError:
        return "-"
    paints = [(paint.outline, 1) for paint in drawing.paints]
    bounds = union_bounds(outline.bounds for outline, _ in paints)
    if bounds is None:
        return "-"
    placement = place_drawing(bounds, geometry, None, (0, 0), "bench")
    return f"{raster_work(paints, placement, geometry).total:.3g}"


def teeth(count: int) -> str:
    points = " ".join(f"{i * 1000 / count:.3f},{0 if i % 2 else 1000}" for i in range(count))
    return f'<polygon points="{points}" fill="white"/>'


def heaviest_teeth(geometry: Geometry, folder: Path) -> int:
    """The most teeth one polygon may have on this grid: the limit's own worst case."""
    low, high = 2, MAX_OUTLINE_POINTS - 1
    while high - low > 1:
        middle = (low + high) // 2
        path = folder / "teeth.svg"
        path.write_text(OPEN + teeth(middle) + "</svg>", encoding="utf-8")
        units = work(path, geometry)
        fits = units != "-" and float(units) <= max_work(geometry)
        low, high = (middle, high) if fits else (low, middle)
    return low


def run(geometry: Geometry, folder: Path) -> None:
    print(f"\n{geometry.width} x {geometry.height} px, m = {geometry.square}:")
    results = []
    count = heaviest_teeth(geometry, folder)
    cases = [*CASES, (f"one polygon of {count:,} teeth (at the limit)", lambda: teeth(count))]
    for label, body in cases:
        path = folder / "case.svg"
        path.write_text(OPEN + body() + "</svg>", encoding="utf-8")
        seconds, outcome = timed(path, geometry)
        results.append((label, path.stat().st_size, seconds, outcome, work(path, geometry)))
    bomb = folder / "bomb.svg"
    entities = "".join(
        f'<!ENTITY {chr(98 + k)} "{("&" + chr(97 + k) + ";") * 10}">' for k in range(9)
    )
    bomb.write_text(f'<!DOCTYPE svg [<!ENTITY a "lol">{entities}]>{OPEN}{entity_bomb()}</svg>')
    results.append(("billion laughs (refused)", bomb.stat().st_size, *timed(bomb, geometry), "-"))
    baseline = results[0][2]
    for label, size, seconds, outcome, units in results:
        ratio = seconds / baseline
        print(
            f"{label:<40} {size:>10,} B  work {units:>7}  x{ratio:>6.0f}  {seconds:7.3f} s"
            f"  {outcome}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--4k", dest="four_k", action="store_true", help="also at 3840x2160")
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp())
    run(Geometry(), folder)
    if args.four_k:
        run(Geometry(3840, 2160, 13), folder)


if __name__ == "__main__":
    main()
