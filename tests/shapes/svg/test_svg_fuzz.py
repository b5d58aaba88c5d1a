"""Any bytes at all, and any small XML-ish document, end in a drawing or a ShapeError: never
another exception (the CLI would print a traceback and exit 1)."""

from __future__ import annotations

import contextlib
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapes_helpers import SMALL

from afterimage_video.errors import ShapeError
from afterimage_video.shapes.svg.drawing import CONTAINERS, SHAPES, SvgDrawing, parse_svg
from afterimage_video.shapes.svg.style import PROPERTIES
from afterimage_video.shapes.target import SvgTarget, target_layer

NUMBERS = st.one_of(
    st.integers(-1000, 1000).map(str),
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
    st.sampled_from(["1e308", "-1e308", "1e-310", "1e999", "0", "-0", ".5", "5.", "1e", "+-1"]),
)
LENGTHS = st.builds(
    lambda number, unit: number + unit,
    NUMBERS,
    st.sampled_from(["", "", "px", "mm", "in", "%", "em", " "]),
)
COLOURS = st.one_of(
    st.sampled_from(
        [
            "white",
            "black",
            "none",
            "currentColor",
            "transparent",
            "#fff",
            "#0008",
            "#123456",
            "#12345678",
            "url(#g)",
            "inherit",
        ]
    ),
    st.builds(
        lambda name, args, sep: f"{name}({sep.join(args)})",
        st.sampled_from(["rgb", "rgba", "hsl", "hsla", "RGB", "hwb"]),
        st.lists(
            st.one_of(NUMBERS, NUMBERS.map(lambda n: n + "%"), st.just("/"), st.just("deg")),
            max_size=5,
        ),
        st.sampled_from([",", " ", ", ", "/"]),
    ),
)
TRANSFORMS = st.builds(
    lambda name, args: f"{name}({' '.join(args)})",
    st.sampled_from(["matrix", "translate", "scale", "rotate", "skewX", "skewY", "bogus"]),
    st.lists(NUMBERS, max_size=7),
)
PATH_DATA = st.lists(
    st.one_of(st.sampled_from(list("MmLlHhVvCcSsQqTtAaZz")), NUMBERS), max_size=20
).map(" ".join)
POINTS = st.lists(NUMBERS, max_size=12).map(" ".join)
STYLES = st.lists(
    st.builds(
        lambda key, value: f"{key}:{value}",
        st.sampled_from(sorted(PROPERTIES)),
        st.one_of(COLOURS, LENGTHS, st.sampled_from(["evenodd", "round", "none", "hidden"])),
    ),
    max_size=4,
).map(";".join)
ATTRIBUTES = {
    "x": LENGTHS,
    "y": LENGTHS,
    "width": LENGTHS,
    "height": LENGTHS,
    "cx": LENGTHS,
    "cy": LENGTHS,
    "r": LENGTHS,
    "rx": LENGTHS,
    "ry": LENGTHS,
    "x1": LENGTHS,
    "y2": LENGTHS,
    "fill": COLOURS,
    "stroke": COLOURS,
    "color": COLOURS,
    "stroke-width": LENGTHS,
    "stroke-linejoin": st.sampled_from(["miter", "round", "bevel", "arcs", "x"]),
    "stroke-linecap": st.sampled_from(["butt", "round", "square", "x"]),
    "stroke-miterlimit": NUMBERS,
    "fill-rule": st.sampled_from(["nonzero", "evenodd", "odd"]),
    "opacity": NUMBERS,
    "fill-opacity": NUMBERS,
    "transform": TRANSFORMS,
    "d": PATH_DATA,
    "points": POINTS,
    "style": STYLES,
    "viewBox": st.lists(NUMBERS, max_size=5).map(" ".join),
}
TAGS = [*sorted(SHAPES | CONTAINERS), "svg", "text", "style", "defs", "foo"]


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace('"', "&quot;")


@st.composite
def elements(draw: st.DrawFn, depth: int = 0) -> str:
    tag = draw(st.sampled_from(TAGS))
    keys = draw(st.lists(st.sampled_from(sorted(ATTRIBUTES)), max_size=5, unique=True))
    attributes = "".join(f' {key}="{_escape(draw(ATTRIBUTES[key]))}"' for key in keys)
    children = draw(st.lists(elements(depth + 1), max_size=3)) if depth < 3 else []
    return f"<{tag}{attributes}>{''.join(children)}</{tag}>"


ENCODINGS = st.one_of(
    st.sampled_from(
        ["UTF-8", "utf8", "UTF-16", "latin1", "US-ASCII", "x", "UTF-32", "rot13", "idna", "hex"]
    ),
    st.text(max_size=12),
)


@st.composite
def documents(draw: st.DrawFn) -> bytes:
    head = ""
    if draw(st.booleans()):
        head = f'<?xml version="1.0" encoding="{draw(ENCODINGS)}"?>'
    root_keys = draw(st.lists(st.sampled_from(["viewBox", "width", "height", "transform"])))
    attributes = "".join(f' {key}="{_escape(draw(ATTRIBUTES[key]))}"' for key in root_keys)
    body = "".join(draw(st.lists(elements(), max_size=4)))
    text = f'{head}<svg xmlns="http://www.w3.org/2000/svg"{attributes}>{body}</svg>'
    encoding = draw(st.sampled_from(["utf-8", "utf-8", "utf-16", "latin-1"]))
    data = text.encode(encoding, "replace")
    cut = draw(st.one_of(st.none(), st.integers(0, len(data))))
    return data if cut is None else data[:cut]


MAGNITUDES = st.one_of(
    st.integers(-30, 30).map(str),
    st.sampled_from(["1e308", "-1e308", "1e200", "1e-310", "1e-300", "0.001", "1e15", "-7.5"]),
)
SHAPE_GEOMETRY = {
    "rect": ("x", "y", "width", "height", "rx"),
    "circle": ("cx", "cy", "r"),
    "ellipse": ("cx", "cy", "rx", "ry"),
    "line": ("x1", "y1", "x2", "y2"),
}


@st.composite
def plausible_shapes(draw: st.DrawFn) -> str:
    """Shapes that parse, with numbers from tiny to nearly the float limit."""
    tag = draw(st.sampled_from([*SHAPE_GEOMETRY, "path", "polygon"]))
    if tag == "path":
        numbers = draw(st.lists(MAGNITUDES, min_size=2, max_size=8))
        geometry = f' d="M {" ".join(numbers[:2])} C {" ".join((numbers * 3)[:6])} Z"'
    elif tag == "polygon":
        geometry = f' points="{" ".join(draw(st.lists(MAGNITUDES, min_size=2, max_size=8)))}"'
    else:
        geometry = "".join(f' {key}="{draw(MAGNITUDES)}"' for key in SHAPE_GEOMETRY[tag])
    paint = draw(st.sampled_from(['fill="white"', 'fill="#808080"', 'stroke="white"']))
    width = draw(st.one_of(st.just(""), MAGNITUDES.map(lambda n: f' stroke-width="{n}"')))
    shape = f"<{tag}{geometry} {paint}{width.replace('-', '')}/>"
    if draw(st.booleans()):
        shape = f'<g transform="{draw(TRANSFORMS)}">{shape}</g>'
    return shape


@st.composite
def plausible_drawings(draw: st.DrawFn) -> bytes:
    shapes = "".join(draw(st.lists(plausible_shapes(), min_size=1, max_size=3)))
    return f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 16">{shapes}</svg>'.encode()


def _outcome(data: bytes) -> SvgDrawing | None:
    try:
        return parse_svg(data, "f.svg")
    except ShapeError:
        return None


@pytest.mark.slow
@settings(max_examples=1000, deadline=None)
@given(st.binary(max_size=400))
def test_arbitrary_bytes_are_a_drawing_or_a_shape_error(data: bytes) -> None:
    _outcome(data)


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(st.sampled_from([b"", b"<?xml version='1.0'?>", b"\xef\xbb\xbf"]), st.binary(max_size=200))
def test_bytes_after_an_svg_start_are_a_drawing_or_a_shape_error(head: bytes, tail: bytes) -> None:
    _outcome(head + b'<svg xmlns="http://www.w3.org/2000/svg">' + tail)


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(documents())
def test_xml_ish_documents_are_a_drawing_or_a_shape_error(data: bytes) -> None:
    _outcome(data)


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(documents(), plausible_drawings()), st.sampled_from([None, 1, 7, 20]))
def test_xml_ish_documents_become_a_target_or_a_shape_error(data: bytes, fit: int | None) -> None:
    """The whole way to the grid: fitting and rasterising too take any drawing or refuse it."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "f.svg"
        path.write_bytes(data)
        with contextlib.suppress(ShapeError):
            target_layer(SvgTarget(path, fit=fit), SMALL, 3)
