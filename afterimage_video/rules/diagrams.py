"""Rule-set diagrams like the paper's Figures 4 to 10, as PNG and SVG.

Three columns of grey swatches: the bias intensities B, the trigger
intensities T and the afterimage levels A (drawn as greys (r - 1)/(|A| - 1)),
light at the top and dark at the bottom, each swatch labelled with its value.
Every pair is one chain of two arrows, b -> t -> a, in a colour of its own, so
a chain can be followed through a trigger that several pairs share.

:func:`diagram` lays the picture out once as a :class:`Scene` of plain shapes;
:func:`scene_png` and :func:`scene_svg` draw the same scene.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from html import escape
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, ImageDraw

from afterimage_video.arrays import RGB
from afterimage_video.errors import OutputError
from afterimage_video.rules.properties import classification, properties
from afterimage_video.rules.ruleset import Pair, RuleSet, describe_pair, to_grey
from afterimage_video.shapes.text.lettering import drawable, label_font

Colour = tuple[int, int, int]
Point = tuple[float, float]

WHITE: Colour = (255, 255, 255)
INK: Colour = (34, 34, 34)
MUTED: Colour = (110, 110, 110)
OUTLINE: Colour = (85, 85, 85)

# Okabe & Ito's colour-blind-safe palette without its yellow, which vanishes on white.
PAIR_COLOURS: tuple[Colour, ...] = (
    (0, 114, 178),
    (213, 94, 0),
    (0, 158, 115),
    (204, 121, 167),
    (230, 159, 0),
    (86, 180, 233),
    (0, 0, 0),
)

FONT_FAMILY = "DejaVu Sans, Helvetica, Arial, sans-serif"


@dataclass(frozen=True)
class Rect:
    x: float
    y: float
    width: float
    height: float
    fill: Colour
    outline: Colour | None = None


@dataclass(frozen=True)
class Text:
    x: float
    y: float
    text: str
    size: float
    colour: Colour = INK
    anchor: str = "middle"  # "start", "middle" or "end"; y is the text's vertical middle


@dataclass(frozen=True)
class Curve:
    """A cubic Bezier curve from start to end, leaving and arriving horizontally."""

    start: Point
    control1: Point
    control2: Point
    end: Point
    colour: Colour
    width: float


@dataclass(frozen=True)
class Arrowhead:
    """A filled triangle pointing right, its tip at (x, y)."""

    x: float
    y: float
    length: float
    colour: Colour

    def corners(self) -> tuple[Point, Point, Point]:
        half = self.length * 0.42
        back = self.x - self.length
        return (self.x, self.y), (back, self.y - half), (back, self.y + half)


Shape = Rect | Text | Curve | Arrowhead


@dataclass(frozen=True)
class Scene:
    width: float
    height: float
    shapes: tuple[Shape, ...]
    background: Colour = WHITE


# Layout, in scene units (1 unit = 1 px of a PNG at scale 1).
WIDTH = 640.0
COLUMN_X = {"bias": 130.0, "trigger": 320.0, "afterimage": 510.0}
SWATCH_WIDTH, SWATCH_HEIGHT = 84.0, 34.0
SWATCH_GAP = 10.0
PLOT_TOP = 122.0
PLOT_HEIGHT = 320.0
ARROW_LENGTH = 9.0
LINE_WIDTH = 2.2
PORT_STEP = 7.0


@dataclass(frozen=True)
class SwatchSize:
    """How tall the swatches are, how far apart, the size of their labels, and how much of
    a swatch's edge the arrows spread over."""

    height: float
    gap: float
    font: float
    port_span: float


# A column of many intensities (a rule set of hundreds of pairs) gets smaller swatches,
# so that the diagram grows by about 16 units, not 44, a swatch.
SWATCH_SIZES = (
    (8, SwatchSize(SWATCH_HEIGHT, SWATCH_GAP, 15.0, SWATCH_HEIGHT - 10)),
    (40, SwatchSize(20.0, 4.0, 12.0, 14.0)),
    (None, SwatchSize(14.0, 2.0, 10.0, 10.0)),
)


def swatch_size(count: int) -> SwatchSize:
    """The size for a tallest column of `count` swatches."""
    for most, size in SWATCH_SIZES:
        if most is None or count <= most:
            return size
    raise AssertionError  # the last size takes any count


def spread(ideal: Sequence[float], gap: float, low: float, high: float) -> list[float]:
    """Positions as near the ideal ones (ascending) as can be while at least `gap` apart.

    Overlapping neighbours are merged into clusters centred on their ideals'
    mean, and kept within [low, high], until no clusters overlap.
    """
    clusters: list[list[int]] = [[index] for index in range(len(ideal))]

    def start(cluster: list[int]) -> float:
        centre = sum(ideal[i] for i in cluster) / len(cluster)
        first = centre - (len(cluster) - 1) * gap / 2
        return min(max(first, low), high - (len(cluster) - 1) * gap)

    merged = True
    while merged:
        merged = False
        for k in range(len(clusters) - 1):
            here, after = clusters[k], clusters[k + 1]
            if start(here) + len(here) * gap > start(after) + 1e-9:
                clusters[k : k + 2] = [here + after]
                merged = True
                break
    return [start(cluster) + j * gap for cluster in clusters for j in range(len(cluster))]


@dataclass(frozen=True)
class Swatch:
    column: str
    key: float | int  # an intensity, or a level's rank
    label: str
    grey: int
    x: float  # centre
    y: float  # centre


def _column(
    column: str,
    keys: Sequence[float | int],
    shade: Callable[[Any], float],
    plot: tuple[float, float],
    label: Callable[[Any], str],
    size: SwatchSize,
) -> list[Swatch]:
    """Swatches for one column, placed by their grey: 1 at the top of the plot, 0 at the bottom.

    `plot` is the plot's top and height.
    """
    top, height = plot
    bottom = top + height
    ordered = sorted(keys, key=lambda key: -shade(key))  # light first: top of the scene
    ideal = [bottom - shade(key) * height for key in ordered]
    gap = size.height + size.gap
    ys = spread(ideal, gap, top, bottom)
    return [
        Swatch(column, key, label(key), to_grey(shade(key)), COLUMN_X[column], y)
        for key, y in zip(ordered, ys, strict=True)
    ]


def _level_shade(levels: int) -> Callable[[Any], float]:
    return lambda rank: (rank - 1) / (levels - 1)


def _ports(links: Sequence[tuple[int, float]], centre: float, span: float) -> dict[int, float]:
    """Spread the ends of several arrows along one swatch edge, ordered by the far end's y."""
    ordered = sorted(links, key=lambda link: (link[1], link[0]))
    step = min(PORT_STEP, span / max(len(ordered) - 1, 1))
    first = centre - step * (len(ordered) - 1) / 2
    return {pair_index: first + k * step for k, (pair_index, _) in enumerate(ordered)}


def _arrow(start: Point, end: Point, colour: Colour) -> list[Shape]:
    (x1, y1), (x2, y2) = start, end
    shaft_end = x2 - ARROW_LENGTH
    pull = (shaft_end - x1) / 2
    return [
        Curve(start, (x1 + pull, y1), (shaft_end - pull, y2), (shaft_end, y2), colour, LINE_WIDTH),
        Arrowhead(x2, y2, ARROW_LENGTH, colour),
    ]


def _edges(
    pairs: Sequence[Pair],
    sources: dict[Any, Swatch],
    targets: dict[Any, Swatch],
    source_key: Callable[[Pair], Any],
    target_key: Callable[[Pair], Any],
    span: float,
) -> list[Shape]:
    """One arrow per pair from its swatch in one column to its swatch in the next."""
    outs: dict[Any, list[tuple[int, float]]] = {}
    ins: dict[Any, list[tuple[int, float]]] = {}
    for index, pair in enumerate(pairs):
        source, target = sources[source_key(pair)], targets[target_key(pair)]
        outs.setdefault(source.key, []).append((index, target.y))
        ins.setdefault(target.key, []).append((index, source.y))
    out_y = {key: _ports(links, sources[key].y, span) for key, links in outs.items()}
    in_y = {key: _ports(links, targets[key].y, span) for key, links in ins.items()}
    shapes: list[Shape] = []
    for index, pair in enumerate(pairs):
        source, target = sources[source_key(pair)], targets[target_key(pair)]
        start = (source.x + SWATCH_WIDTH / 2, out_y[source.key][index])
        end = (target.x - SWATCH_WIDTH / 2, in_y[target.key][index])
        shapes += _arrow(start, end, PAIR_COLOURS[index % len(PAIR_COLOURS)])
    return shapes


def _swatch_shapes(swatch: Swatch, size: SwatchSize) -> list[Shape]:
    text_colour = INK if swatch.grey >= 128 else WHITE
    return [
        Rect(
            swatch.x - SWATCH_WIDTH / 2,
            swatch.y - size.height / 2,
            SWATCH_WIDTH,
            size.height,
            (swatch.grey, swatch.grey, swatch.grey),
            OUTLINE,
        ),
        Text(swatch.x, swatch.y, swatch.label, size.font, text_colour),
    ]


LEGEND_COLUMN = 186.0
LEGEND_ROW = 24.0
# The pairs the legend lists at most; a longer rule set is listed in full by `rules show`.
LEGEND_MOST = 45


def _legend(pairs: Sequence[Pair], top: float) -> tuple[list[Shape], float]:
    """The pairs in their arrow colours, in balanced centred rows; returns shapes and bottom.

    Beyond LEGEND_MOST pairs a last line says how many more there are.
    """
    listed = pairs[:LEGEND_MOST]
    most = max(1, int((WIDTH - 60) // LEGEND_COLUMN))
    rows = -(-len(listed) // most)
    per_row = -(-len(listed) // rows)
    shapes: list[Shape] = []
    for index, pair in enumerate(listed):
        row, place = divmod(index, per_row)
        in_row = min(per_row, len(listed) - row * per_row)
        x = (WIDTH - in_row * LEGEND_COLUMN) / 2 + place * LEGEND_COLUMN + 14
        y = top + row * LEGEND_ROW
        colour = PAIR_COLOURS[index % len(PAIR_COLOURS)]
        shapes.append(Curve((x, y), (x + 8, y), (x + 14, y), (x + 22, y), colour, 3.0))
        shapes.append(Text(x + 30, y, describe_pair(pair), 13, INK, "start"))
    bottom = top + (rows - 1) * LEGEND_ROW + 12
    if len(pairs) > len(listed):
        more = len(pairs) - len(listed)
        line = f"... and {more} more pairs (afterimage-video rules show lists them all)"
        shapes.append(Text(WIDTH / 2, bottom + LEGEND_ROW - 12, line, 13, MUTED))
        bottom += LEGEND_ROW
    return shapes, bottom


TITLE_SIZE = 20.0
TITLE_LINE = 26.0
TITLE_LINES_MOST = 3
# Labels are measured in the PNG's font, the shipped DejaVu Sans (shapes/text/lettering.py);
# SVG viewers draw DejaVu Sans or Helvetica, or another sans up to a fifth wider, so a line
# is given that much room to spare.
WIDER_FONTS = 1.2


def text_width(text: str, size: float) -> float:
    """A generous estimate of the text's width in scene units, in any of FONT_FAMILY."""
    return float(label_font(size).getlength(drawable(text))) * WIDER_FONTS


def wrap_title(text: str, size: float, width: float) -> list[str]:
    """The title in lines no wider than `width`, broken at spaces (inside a word where one
    word is too long), at most TITLE_LINES_MOST lines, the last cut short with '...'."""
    lines: list[str] = []
    current = ""
    for word in text.split():
        candidate = f"{current} {word}" if current else word
        if text_width(candidate, size) <= width:
            current = candidate
            continue
        if current:
            lines.append(current)
        current = word
        while text_width(current, size) > width:  # one word too long for a line
            cut = len(current) - 1
            while cut > 1 and text_width(current[:cut], size) > width:
                cut -= 1
            lines.append(current[:cut])
            current = current[cut:]
    if current:
        lines.append(current)
    if len(lines) > TITLE_LINES_MOST:
        last = lines[TITLE_LINES_MOST - 1]
        while last and text_width(last + "...", size) > width:
            last = last[:-1]
        lines = [*lines[: TITLE_LINES_MOST - 1], last.rstrip() + "..."]
    return lines or [""]


def _header(rules: RuleSet, title: list[str], down: float) -> list[Shape]:
    """The title, the rule set's classification and the three column headings."""
    shapes: list[Shape] = [
        Text(WIDTH / 2, 30 + k * TITLE_LINE, line, TITLE_SIZE) for k, line in enumerate(title)
    ]
    shapes.append(Text(WIDTH / 2, 56 + down, classification(properties(rules)), 14, MUTED))
    for name, letter, words in (
        ("bias", "B", "bias"),
        ("trigger", "T", "trigger"),
        ("afterimage", "A", "afterimage"),
    ):
        shapes.append(Text(COLUMN_X[name], 92 + down, f"{letter}  {words}", 15))
    return shapes


def _pair_arrows(
    rules: RuleSet, by_key: dict[str, dict[Any, Swatch]], size: SwatchSize
) -> list[Shape]:
    """Every pair's arrows: from its bias to its trigger, and from its trigger to its level."""
    return [
        *_edges(
            rules.pairs,
            by_key["bias"],
            by_key["trigger"],
            lambda p: p.bias,
            lambda p: p.trigger,
            size.port_span,
        ),
        *_edges(
            rules.pairs,
            by_key["trigger"],
            by_key["afterimage"],
            lambda p: p.trigger,
            lambda p: p.rank,
            size.port_span,
        ),
    ]


def diagram(rules: RuleSet) -> Scene:
    """The rule set's diagram as a scene of swatches, labels and arrows."""
    count = max(len(rules.bias_intensities), len(rules.trigger_intensities), rules.levels)
    size = swatch_size(count)
    title = wrap_title(f"rule set {rules.name}", TITLE_SIZE, WIDTH - 40)
    down = (len(title) - 1) * TITLE_LINE  # what a title of several lines moves down
    plot = (PLOT_TOP + down, max(PLOT_HEIGHT, (count - 1) * (size.height + size.gap)))
    shade = _level_shade(rules.levels)
    columns = {
        "bias": _column("bias", rules.bias_intensities, float, plot, _label, size),
        "trigger": _column("trigger", rules.trigger_intensities, float, plot, _label, size),
        "afterimage": _column(
            "afterimage", list(range(1, rules.levels + 1)), shade, plot, lambda r: f"a{r}", size
        ),
    }
    by_key = {name: {s.key: s for s in swatches} for name, swatches in columns.items()}
    shapes = _header(rules, title, down) + _pair_arrows(rules, by_key, size)
    for swatches in columns.values():
        for swatch in swatches:
            shapes += _swatch_shapes(swatch, size)
    legend, bottom = _legend(rules.pairs, plot[0] + plot[1] + size.height / 2 + 34)
    shapes += legend
    return Scene(WIDTH, bottom + 18, tuple(shapes))


def _label(value: float) -> str:
    return f"{value:g}"


# -- drawing ---------------------------------------------------------------------------------

SUPERSAMPLE = 3
# A scene larger than this (in scene units squared; the built-in rule sets' are about a
# third of it) is drawn at 2 x supersampling, to keep the drawing's memory in bounds.
SUPERSAMPLE_AREA = 1_500_000
CURVE_STEPS = 48


def _bezier(curve: Curve, scale: float) -> list[Point]:
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = curve.start, curve.control1, curve.control2, curve.end
    points = []
    for step in range(CURVE_STEPS + 1):
        s = step / CURVE_STEPS
        u = 1 - s
        x = u**3 * x0 + 3 * u * u * s * x1 + 3 * u * s * s * x2 + s**3 * x3
        y = u**3 * y0 + 3 * u * u * s * y1 + 3 * u * s * s * y2 + s**3 * y3
        points.append((x * scale, y * scale))
    return points


def band(points: Sequence[Point], width: float) -> list[tuple[Point, Point, Point, Point]]:
    """A smooth polyline drawn `width` wide, as one quadrilateral a segment: its points moved
    half the width either side along the normal. (Pillow fills many small polygons far
    faster than a wide line with round joints, or one polygon as tall as the diagram.)"""
    half = width / 2
    sides: list[tuple[Point, Point]] = []
    normal = (0.0, -half)
    for k, (x, y) in enumerate(points):
        (ax, ay), (bx, by) = points[max(k - 1, 0)], points[min(k + 1, len(points) - 1)]
        length = math.hypot(bx - ax, by - ay)
        if length > 0:
            normal = (-(by - ay) / length * half, (bx - ax) / length * half)
        sides.append(((x + normal[0], y + normal[1]), (x - normal[0], y - normal[1])))
    return [(a[0], b[0], b[1], a[1]) for a, b in itertools.pairwise(sides)]


_ANCHORS = {"start": "lm", "middle": "mm", "end": "rm"}


def scene_png(scene: Scene, scale: float = 2.0) -> RGB:
    """The scene drawn by Pillow, supersampled and reduced by a box filter, so edges are smooth."""
    final = (round(scene.width * scale), round(scene.height * scale))
    times = SUPERSAMPLE if scene.width * scene.height <= SUPERSAMPLE_AREA else 2
    big = scale * times
    image = Image.new("RGB", (final[0] * times, final[1] * times), scene.background)
    draw = ImageDraw.Draw(image)
    for shape in scene.shapes:
        if isinstance(shape, Rect):
            box = (
                shape.x * big,
                shape.y * big,
                (shape.x + shape.width) * big,
                (shape.y + shape.height) * big,
            )
            draw.rectangle(box, fill=shape.fill, outline=shape.outline, width=round(big))
        elif isinstance(shape, Curve):
            for quad in band(_bezier(shape, big), shape.width * big):
                draw.polygon(quad, fill=shape.colour)
        elif isinstance(shape, Arrowhead):
            draw.polygon([(x * big, y * big) for x, y in shape.corners()], fill=shape.colour)
        else:
            draw.text(
                (shape.x * big, shape.y * big),
                drawable(shape.text),  # a rule set's name, in any script
                fill=shape.colour,
                font=label_font(shape.size * big),
                anchor=_ANCHORS[shape.anchor],
            )
    return np.asarray(image.reduce(times), dtype=np.uint8)


def _hex(colour: Colour) -> str:
    return "#{:02x}{:02x}{:02x}".format(*colour)


def _n(value: float) -> str:
    return f"{value:.2f}".rstrip("0").rstrip(".")


def scene_svg(scene: Scene) -> str:
    """The scene as SVG text."""
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" xml:space="preserve" width="{_n(scene.width)}"'
        f' height="{_n(scene.height)}" viewBox="0 0 {_n(scene.width)} {_n(scene.height)}">',
        f'<rect width="100%" height="100%" fill="{_hex(scene.background)}"/>',
    ]
    for shape in scene.shapes:
        lines.append(_svg_element(shape))
    lines.append("</svg>")
    return "\n".join(lines) + "\n"


def _svg_element(shape: Shape) -> str:
    if isinstance(shape, Rect):
        outline = "" if shape.outline is None else f' stroke="{_hex(shape.outline)}"'
        return (
            f'<rect x="{_n(shape.x)}" y="{_n(shape.y)}" width="{_n(shape.width)}"'
            f' height="{_n(shape.height)}" fill="{_hex(shape.fill)}"{outline}/>'
        )
    if isinstance(shape, Curve):
        (x0, y0), (x1, y1), (x2, y2), (x3, y3) = (
            shape.start,
            shape.control1,
            shape.control2,
            shape.end,
        )
        path = f"M {_n(x0)} {_n(y0)} C {_n(x1)} {_n(y1)}, {_n(x2)} {_n(y2)}, {_n(x3)} {_n(y3)}"
        return (
            f'<path d="{path}" fill="none" stroke="{_hex(shape.colour)}"'
            f' stroke-width="{_n(shape.width)}" stroke-linecap="round"/>'
        )
    if isinstance(shape, Arrowhead):
        points = " ".join(f"{_n(x)},{_n(y)}" for x, y in shape.corners())
        return f'<polygon points="{points}" fill="{_hex(shape.colour)}"/>'
    # The baseline sits a third of the font size below the text's middle (cap height about
    # 0.7 em); dominant-baseline would say this directly, but not every renderer honours it.
    baseline = shape.y + shape.size * 0.35
    return (
        f'<text x="{_n(shape.x)}" y="{_n(baseline)}" font-family="{escape(FONT_FAMILY)}"'
        f' font-size="{_n(shape.size)}" fill="{_hex(shape.colour)}"'
        f' text-anchor="{shape.anchor}">{escape(shape.text, quote=False)}</text>'
    )


# -- writers ---------------------------------------------------------------------------------

DIAGRAM_FORMATS = (".png", ".svg")


def diagram_writer(rules: RuleSet, path: Path) -> Callable[[Path], None]:
    """A writer for :func:`~afterimage_video.output.export.atomic.write_all`; the suffix is
    the format."""
    suffix = path.suffix.lower()
    if suffix not in DIAGRAM_FORMATS:
        message = f"{path}: a diagram is written as .png or .svg, not {suffix or 'no suffix'!r}"
        raise OutputError(message)
    scene = diagram(rules)
    if suffix == ".svg":
        text = scene_svg(scene)

        def write_svg(target: Path) -> None:
            target.write_text(text, encoding="utf-8")

        return write_svg
    pixels = scene_png(scene)

    def write_png(target: Path) -> None:
        Image.fromarray(pixels, mode="RGB").save(target, format="PNG")

    return write_png
