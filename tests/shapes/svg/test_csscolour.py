"""CSS colour values, as CSS Color 4 defines them for the forms SVG files use."""

from __future__ import annotations

import pytest

from afterimage_video.errors import ShapeError
from afterimage_video.shapes.svg.csscolour import Colour, hsl_to_rgb, parse_colour
from afterimage_video.shapes.svg.drawing import parse_svg

WHITE = Colour(255, 255, 255)

# (text, the colour CSS gives it); channels 0..255, alpha 0..1.
COLOURS = [
    ("white", WHITE),
    ("  WHITE ", WHITE),
    ("RebeccaPurple", Colour(102, 51, 153)),
    ("grey", Colour(128, 128, 128)),
    ("transparent", Colour(0, 0, 0, 0)),
    ("#fff", WHITE),
    ("#FfF", WHITE),
    ("#ffff", WHITE),
    ("#fff0", Colour(255, 255, 255, 0)),
    ("#ffffff", WHITE),
    ("#ffffffff", WHITE),
    ("#ffffff00", Colour(255, 255, 255, 0)),
    ("#00000080", Colour(0, 0, 0, 128 / 255)),
    ("rgb(255,255,255)", WHITE),
    ("rgb( 255 , 255 , 255 )", WHITE),
    ("RGB(255,255,255)", WHITE),
    ("rgb(100%, 100%, 100%)", WHITE),
    ("rgb(50%, 0%, 0%)", Colour(127.5, 0, 0)),
    ("rgb(300, -5, 0)", Colour(255, 0, 0)),  # clamped
    ("rgb(127.5, 0, 0)", Colour(127.5, 0, 0)),
    ("rgb(255 255 255)", WHITE),
    ("rgb(100% 255 50%)", Colour(255, 255, 127.5)),  # the space syntax may mix them
    ("rgb(255 255 255 / 1)", WHITE),
    ("rgb(255 255 255 / 0.5)", Colour(255, 255, 255, 0.5)),
    ("rgb(255 255 255 / 50%)", Colour(255, 255, 255, 0.5)),
    ("rgb(none 255 255)", Colour(0, 255, 255)),
    ("rgba(255,255,255,1)", WHITE),
    ("rgba(255,255,255,1.0)", WHITE),
    ("rgba(255,255,255,0)", Colour(255, 255, 255, 0)),
    ("rgba(255,255,255,0.5)", Colour(255, 255, 255, 0.5)),
    ("rgba(255,255,255,100%)", WHITE),
    ("rgba(255,255,255,255)", WHITE),  # CSS clamps alpha to 1
    ("rgba(255,255,255,-1)", Colour(255, 255, 255, 0)),
    ("rgba(255 255 255 / 0)", Colour(255, 255, 255, 0)),
    ("rgb(255,255,255,0.25)", Colour(255, 255, 255, 0.25)),  # rgb() takes an alpha too
    ("hsl(0, 100%, 50%)", Colour(255, 0, 0)),
    ("hsl(120, 100%, 25%)", Colour(0, 127.5, 0)),
    ("hsl(240 100% 50%)", Colour(0, 0, 255)),
    ("hsl(60deg 100% 50%)", Colour(255, 255, 0)),
    ("hsl(0.5turn 100% 50%)", Colour(0, 255, 255)),
    ("hsl(200grad 100% 50%)", Colour(0, 255, 255)),
    ("hsl(-120, 100%, 50%)", Colour(0, 0, 255)),
    ("hsl(480, 100%, 50%)", Colour(0, 255, 0)),
    ("hsl(0, 0%, 100%)", WHITE),
    ("hsl(0 0 50)", Colour(127.5, 127.5, 127.5)),  # numbers as percentages, space syntax
    ("hsla(0, 0%, 100%, 1)", WHITE),
    ("hsla(0, 0%, 100%, 0)", Colour(255, 255, 255, 0)),
    ("HSLA(0 0% 100% / 40%)", Colour(255, 255, 255, 0.4)),
]

NOT_COLOURS = [
    "",
    "bluish",
    "#ff",
    "#fffff",
    "#ggg",
    "fff",
    "rgb(255, 255)",
    "rgb(255, 255, 255, 1, 1)",
    "rgb(255 255)",
    "rgb(255, 100%, 255)",  # the comma syntax takes all numbers or all percentages
    "rgb(255, 255 255)",
    "rgb(255 255 255 0.5)",
    "rgb(255 255 255 /)",
    "rgb(255, 255, 255 / 1)",
    "rgb(none, 255, 255)",
    "rgb(1deg 2 3)",
    "rgb(x, y, z)",
    "rgb(1e999, 0, 0)",
    "rgb (255, 255, 255)",
    "rgb(255, 255, 255",
    "hsl(0, 100, 50)",  # the comma syntax takes percentages
    "hsl(0%, 100%, 50%)",
    "hsl(0, 100%, 50%, 1deg)",
    "hwb(0 0% 0%)",
    "lab(50% 0 0)",
    "color(srgb 1 1 1)",
]


@pytest.mark.parametrize(("text", "expected"), COLOURS)
def test_css_colours(text: str, expected: Colour) -> None:
    colour = parse_colour(text)
    assert colour is not None
    got = (colour.red, colour.green, colour.blue, colour.alpha)
    assert got == pytest.approx((expected.red, expected.green, expected.blue, expected.alpha))


@pytest.mark.parametrize("text", NOT_COLOURS)
def test_not_colours(text: str) -> None:
    assert parse_colour(text) is None


def test_hsl_hue_radians() -> None:
    assert hsl_to_rgb(180, 1, 0.5) == pytest.approx((0, 255, 255))
    colour = parse_colour("hsl(3.141592653589793rad 100% 50%)")
    assert colour is not None
    assert (colour.red, colour.green, colour.blue) == pytest.approx((0, 255, 255))


# ---------------------------------------------------------------- in an SVG fill

SVG_OPEN = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 16">'


def _fill(colour: str) -> list[float]:
    body = f'<rect width="2" height="2" fill="{colour}"/>'
    return [paint.lightness for paint in parse_svg(f"{SVG_OPEN}{body}</svg>".encode(), "t").paints]


@pytest.mark.parametrize(
    ("colour", "outcome"),
    [
        ("rgba(255,255,255,1)", [1.0]),  # opaque
        ("rgba(255,255,255,255)", [1.0]),  # alpha clamped to 1, as in CSS
        ("rgb(255 255 255)", [1.0]),
        ("rgb(50%, 50%, 50%)", [0.5]),
        ("hsl(0, 0%, 50%)", [0.5]),
        ("hsla(0, 0%, 100%, 1)", [1.0]),
        ("hsl(120 100% 25%)", [0.7152 * 127.5 / 255]),  # Rec. 709 luma of (0, 127.5, 0)
        ("#ffffffff", [1.0]),
        ("rgba(255,255,255,0)", []),  # invisible
        ("hsla(0, 0%, 100%, 0%)", []),
        ("#fff0", []),
        ("transparent", []),
        ("none", []),
    ],
)
def test_fills_by_css_colour(colour: str, outcome: list[float]) -> None:
    assert _fill(colour) == pytest.approx(outcome)


@pytest.mark.parametrize(
    ("colour", "message"),
    [
        ("rgba(255,255,255,0.5)", r"fill 'rgba\(255,255,255,0.5\)' is partly transparent"),
        ("rgb(255 255 255 / 50%)", "is partly transparent"),
        ("hsla(0, 0%, 100%, 0.99)", "is partly transparent"),
        ("#ffffff80", "is partly transparent"),
        ("rgba(255,255)", r"fill 'rgba\(255,255\)' is not a colour \(a name, #rgb"),
        ("hwb(0 0% 0%)", "is not a colour"),
    ],
)
def test_partial_alpha_and_non_colours_are_refused(colour: str, message: str) -> None:
    with pytest.raises(ShapeError, match=message):
        _fill(colour)
