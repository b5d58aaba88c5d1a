"""How long the heaviest SVGs take that the parser's limits still accept, and how fast it refuses.

Run by hand: ``python bench/svg_limits.py``. Prints each case's time to a
target grid (or to its error) at 800 x 600 px, m = 25, as a ratio to a
one-rectangle drawing and in seconds.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from afterimage_video import svg
from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.raster import MAX_OUTLINE_POINTS
from afterimage_video.target import SvgTarget, target_grid

OPEN = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 1000 1000">'


def one_rect() -> str:
    return '<rect width="500" height="500" fill="white"/>'


def overlapping_rects() -> str:
    count = svg.MAX_ELEMENTS - 1
    fills = ("white", "black")
    return "".join(
        f'<rect x="{k % 500}" y="{k % 400}" width="500" height="500" fill="{fills[k % 2]}"/>'
        for k in range(count)
    )


def longest_polygon() -> str:
    points = " ".join(f"{k * 37 % 1000},{k * 91 % 1000}" for k in range(MAX_OUTLINE_POINTS - 1))
    return f'<polygon points="{points}" fill="white"/>'


def long_stroke() -> str:
    points = " ".join(f"{k * 37 % 1000},{k * 91 % 1000}" for k in range(20_000))
    return f'<polyline points="{points}" fill="none" stroke="white" stroke-width="3"/>'


def path_over_the_limit() -> str:
    return '<path fill="white" d="M0 0' + " l1 1 -1 1" * 190_000 + '"/>'


def entity_bomb() -> str:
    return "<desc>&j;</desc>"


CASES: list[tuple[str, Callable[[], str]]] = [
    ("one rectangle (baseline)", one_rect),
    (f"{svg.MAX_ELEMENTS - 1:,} overlapping large rectangles", overlapping_rects),
    (f"a polygon of {MAX_OUTLINE_POINTS - 1:,} points", longest_polygon),
    ("a 20,000-point polyline stroke", long_stroke),
    ("a 380,000-point path (refused)", path_over_the_limit),
]


def timed(path: Path) -> tuple[float, str]:
    start = time.perf_counter()
    try:
        target_grid(SvgTarget(path), Geometry(), 2)
        outcome = "grid"
    except ShapeError as error:
        outcome = "error: " + str(error).split(": ", 2)[-1][:50]
    return time.perf_counter() - start, outcome


def main() -> None:
    folder = Path(tempfile.mkdtemp())
    results = []
    for label, body in CASES:
        path = folder / "case.svg"
        path.write_text(OPEN + body() + "</svg>", encoding="utf-8")
        seconds, outcome = timed(path)
        results.append((label, path.stat().st_size, seconds, outcome))
    bomb = folder / "bomb.svg"
    entities = "".join(
        f'<!ENTITY {chr(98 + k)} "{("&" + chr(97 + k) + ";") * 10}">' for k in range(9)
    )
    bomb.write_text(f'<!DOCTYPE svg [<!ENTITY a "lol">{entities}]>{OPEN}{entity_bomb()}</svg>')
    results.append(("billion laughs (refused)", bomb.stat().st_size, *timed(bomb)))
    baseline = results[0][2]
    for label, size, seconds, outcome in results:
        ratio = seconds / baseline
        print(f"{label:<42} {size:>10,} B  x{ratio:>8.0f}  {seconds:7.3f} s  {outcome}")


if __name__ == "__main__":
    main()
