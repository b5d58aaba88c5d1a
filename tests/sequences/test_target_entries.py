"""Preset target tables: every shape kind, the Video Example spellings, and clean errors."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from afterimage_video.errors import ShapeError
from afterimage_video.sequences.entries import target_from_entry
from afterimage_video.shapes.grids.asciigrid import BACKGROUND
from afterimage_video.shapes.target import (
    GridTarget,
    ImageTarget,
    PatternTarget,
    SvgTarget,
    TextTarget,
)

BASE = Path("/presets")
WHERE = "p.toml: targets[1]"


def entry(table: dict[str, Any]) -> Any:
    return target_from_entry(table, WHERE, BASE)


def test_video_example_one_checkerboard() -> None:
    assert entry({"pattern": "checkerboard", "period": 1}) == PatternTarget("checkerboard", 1)


def test_video_example_two_checkerboard_with_symbol() -> None:
    spec = entry({"pattern": "checkerboard", "period": 2, "symbol": "symbol.svg"})
    assert spec == PatternTarget("checkerboard", 2, symbol=SvgTarget(BASE / "symbol.svg"))


@pytest.mark.parametrize(
    ("table", "expected"),
    [
        ({"svg": "logo.svg"}, SvgTarget(BASE / "logo.svg")),
        (
            {"svg": "art/logo.svg", "fit": 12, "offset": [-2, 3], "level": 2, "background": 1},
            SvgTarget(BASE / "art/logo.svg", 12, (-2, 3), 2, 1),
        ),
        ({"svg": "/abs/logo.svg", "fit": "grid"}, SvgTarget(Path("/abs/logo.svg"))),
        ({"svg": "/abs/logo.svg", "fit": "cells"}, SvgTarget(Path("/abs/logo.svg"))),
        ({"image": "/abs/a.png", "fit": "cells"}, ImageTarget(Path("/abs/a.png"))),
        (
            {"image": "drawing.png", "thresholds": [0.3, 0.6], "fit": 20},
            ImageTarget(BASE / "drawing.png", 20, thresholds=(0.3, 0.6)),
        ),
        (
            {"grid": "shape.txt", "legend": {"#": 2, ".": "background"}, "offset": [1, 0]},
            GridTarget(BASE / "shape.txt", (("#", 2), (".", BACKGROUND)), (1, 0)),
        ),
        (
            {"pattern": "stripes", "period": 2, "direction": "vertical"},
            PatternTarget("stripes", 2, "vertical"),
        ),
        (
            {"pattern": "stripes", "direction": "horizontal", "levels": [1, 2, 3]},
            PatternTarget("stripes", 1, "horizontal", (1, 2, 3)),
        ),
        ({"pattern": "solid", "level": 2}, PatternTarget("solid", levels=(2,))),
        (
            {"pattern": "checkerboard", "symbol": "s.svg", "fit": 8, "offset": [0, 1]},
            PatternTarget("checkerboard", symbol=SvgTarget(BASE / "s.svg", 8, (0, 1))),
        ),
        (
            {"pattern": "checkerboard", "symbol": "s.png"},
            PatternTarget("checkerboard", symbol=ImageTarget(BASE / "s.png")),
        ),
        (
            {"pattern": "checkerboard", "symbol": {"text": "A", "level": 3}},
            PatternTarget("checkerboard", symbol=TextTarget("A", level=3)),
        ),
        (
            {"text": "hi", "font": "f.ttf", "letter_height": 8, "level": 3, "background": 2},
            TextTarget("hi", BASE / "f.ttf", 8.0, 3, 2),
        ),
        ({"text": "hi", "offset": [0, -3]}, TextTarget("hi", offset=(0, -3))),
    ],
)
def test_entries(table: dict[str, Any], expected: object) -> None:
    assert entry(table) == expected


@pytest.mark.parametrize(
    ("table", "match"),
    [
        ({}, "a target needs one shape key"),
        ({"svg": "a.svg", "text": "b"}, "has 'text' and 'svg'"),
        ({"svg": "a.svg", "colour": 1}, "unknown key 'colour' for an SVG target; known: "),
        ({"text": "hi", "letter_height": "big"}, "'letter_height' must be a positive number"),
        ({"text": "hi", "letter_height": True}, "'letter_height' must be a positive number"),
        ({"text": "hi", "letter_height": -1}, "'letter_height' must be a positive number"),
        ({"text": "hi", "letter_height": 10**400}, "'letter_height': letter height 1e\\+400 must"),
        ({"text": "hi", "letter_height": 9000}, "'letter_height': letter height 9000 must be"),
        ({"text": "hi", "level": 2.5}, "'level' must be a whole number"),
        ({"text": 3}, "'text' must be a string"),
        ({"text": "hi", "font": 7}, "'font' must be a non-empty string"),
        ({"svg": ""}, "'svg' must be a non-empty string"),
        ({"svg": "a.svg", "fit": 0}, "'fit' must be \"cells\" or a whole number"),
        ({"svg": "a.svg", "fit": 2.5}, "'fit' must be"),
        ({"svg": "a.svg", "offset": [1]}, "'offset' must be \\[columns, rows\\]"),
        ({"svg": "a.svg", "offset": [1, "2"]}, "'offset' must be"),
        ({"image": "a.png", "thresholds": "0.5"}, "'thresholds' must be a list"),
        ({"image": "a.png", "thresholds": [0.6, 0.3]}, "must rise strictly"),
        ({"image": "a.png", "thresholds": [1.5]}, "lie in \\[0, 1\\]"),
        ({"grid": "a.txt", "legend": {"##": 2}}, "legend key '##' must be one character"),
        ({"grid": "a.txt", "legend": {"#": 0}}, "give a level >= 1, 'background' or a CSS colour"),
        ({"grid": "a.txt", "legend": {"#": "reddish"}}, "legend '#' = 'reddish': give a level"),
        ({"grid": "a.txt", "legend": {"#": "transparent"}}, "legend '#' = 'transparent' is partly"),
        ({"pattern": "stripes", "colours": "red"}, "'colours' must be a list of CSS colours"),
        ({"pattern": "stripes", "colours": ["red", "reddish"]}, "'colours' 'reddish' is not a"),
        ({"pattern": "stripes", "colours": ["red"], "levels": [1]}, "give one of 'levels' and"),
        ({"pattern": "stripes", "colour": "red"}, "'colour' is for a solid pattern"),
        ({"grid": "a.txt", "legend": []}, "'legend' must be a table"),
        ({"pattern": "dots"}, "unknown pattern 'dots'"),
        ({"pattern": "checkerboard", "period": 0}, "'period' must be a whole number of cells"),
        ({"pattern": "checkerboard", "period": "2"}, "'period' must be"),
        ({"pattern": "checkerboard", "direction": "vertical"}, "for stripes only"),
        ({"pattern": "stripes", "direction": "diagonal"}, "'direction' is vertical, horizontal"),
        ({"pattern": "checkerboard", "levels": [1, "2"]}, "'levels' must be a list"),
        ({"pattern": "checkerboard", "level": 2}, "'level' is for a solid pattern"),
        ({"pattern": "checkerboard", "fit": 3}, "'fit' places a symbol, and this pattern has none"),
        ({"pattern": "checkerboard", "symbol": "s.doc"}, "must be an .svg, image or .txt"),
        (
            {"pattern": "checkerboard", "symbol": {"pattern": "solid"}},
            "a symbol cannot itself be a pattern",
        ),
        (
            {"pattern": "checkerboard", "symbol": {"svg": "s.svg"}, "fit": 3},
            "give 'fit' inside the symbol table",
        ),
        (
            {"pattern": "checkerboard", "symbol": {"svg": "s.svg", "bad": 1}},
            ": symbol: unknown key 'bad' for an SVG target",
        ),
    ],
)
def test_bad_entries_name_the_entry_and_key(table: dict[str, Any], match: str) -> None:
    with pytest.raises(ShapeError, match=f"^p.toml: targets\\[1\\].*{match}"):
        entry(table)


def test_a_non_table_entry() -> None:
    with pytest.raises(ShapeError, match="a target must be a table"):
        target_from_entry("hello", WHERE, BASE)  # type: ignore[arg-type]
