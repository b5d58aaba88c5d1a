"""The render command's shape options: order of targets, fit, offset, levels, patterns, errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image
from shapes_helpers import DATA, golden, write_svg

from afterimage_video.cli.main import build_parser, main
from afterimage_video.cli.options.target import parse_pattern, targets_from_options
from afterimage_video.shapes.target import GridTarget, ImageTarget, PatternTarget, SvgTarget

SMALL_ARGS = ["--size", "200x160", "--square", "10", "--blur", "9"]


def _targets(tmp_path: Path, *args: str) -> list[np.ndarray]:
    out = tmp_path / "out.mp4"
    assert main(["render", *SMALL_ARGS, *args, "-o", str(out)]) == 0
    manifest = json.loads(out.with_suffix(".json").read_text(encoding="utf-8"))
    return [np.array(target) for target in manifest["targets"]]


def _error(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    with pytest.raises(SystemExit) as exit_info:
        main(["render", *SMALL_ARGS, *args])
    assert exit_info.value.code == 2
    return the_error_line(capsys.readouterr().err)


@pytest.mark.slow
def test_targets_keep_the_command_line_order(tmp_path: Path) -> None:
    grid = tmp_path / "g.txt"
    grid.write_text("2\n", encoding="utf-8")
    targets = _targets(
        tmp_path,
        "--pattern",
        "checkerboard:2",
        "--svg",
        str(DATA / "fillrule.svg"),
        "--grid",
        str(grid),
        "--fit",
        "20",
        "--rules",
        "f6",
    )
    assert len(targets) == 3
    assert targets[0][8:10, 10:12].tolist() == [[1, 1], [1, 1]] and targets[0][8, 12] == 2
    np.testing.assert_array_equal(targets[1], golden("fillrule.txt"))
    assert targets[2].sum() == targets[2].size + 1  # one a2 cell on a1


def test_the_order_is_the_order_given_not_by_kind() -> None:
    args = build_parser().parse_args(
        ["render", "--svg", "a.svg", "--text", "x", "--image", "b.png", "--svg", "c.svg"]
    )
    assert [kind for kind, _ in args.targets] == ["svg", "text", "image", "svg"]
    specs = targets_from_options(args)
    assert specs[0] == SvgTarget(Path("a.svg")) and specs[3] == SvgTarget(Path("c.svg"))
    assert specs[2] == ImageTarget(Path("b.png"))


@pytest.mark.parametrize(("fit", "expected"), [("cells", None), ("grid", None), ("7", 7)])
def test_fit_cells_fits_the_grid_of_cells_and_grid_is_its_synonym(
    fit: str, expected: int | None
) -> None:
    args = build_parser().parse_args(["render", "--svg", "a.svg", "--fit", fit])
    assert targets_from_options(args) == (SvgTarget(Path("a.svg"), expected),)


def test_the_help_names_fit_cells(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        build_parser().parse_args(["render", "--help"])
    assert "--fit cells|N" in capsys.readouterr().out


def test_the_help_gives_the_background_level_each_kind_of_shape_takes(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        build_parser().parse_args(["render", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    start = text.index("--background-level N level")
    said = text[start : text.index("--thresholds T,... --image")]
    for default in ("most ambiguous level", "background rectangle", "edge", "a1 for grids"):
        assert default in said
    assert "default 1;" not in said


def test_options_apply_to_their_kinds() -> None:
    args = build_parser().parse_args(
        [
            "render",
            "--svg",
            "a.svg",
            "--image",
            "b.png",
            "--grid",
            "c.txt",
            "--fit",
            "12",
            "--offset=-3,2",
            "--background-level",
            "2",
            "--thresholds",
            "0.4,0.8",
        ]
    )
    svg, image, grid = targets_from_options(args)
    assert svg == SvgTarget(Path("a.svg"), 12, (-3, 2), background=2)
    assert image == ImageTarget(Path("b.png"), 12, (-3, 2), (0.4, 0.8), 2)
    assert grid == GridTarget(Path("c.txt"), offset=(-3, 2), background=2)


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("checkerboard", PatternTarget("checkerboard")),
        ("checkerboard:2", PatternTarget("checkerboard", 2)),
        ("checkerboard:1:1/3", PatternTarget("checkerboard", 1, levels=(1, 3))),
        ("stripes:3:horizontal", PatternTarget("stripes", 3, "horizontal")),
        ("stripes:vertical:1/2/3", PatternTarget("stripes", 1, "vertical", (1, 2, 3))),
        ("solid:2", PatternTarget("solid", levels=(2,))),
        (
            "checkerboard:2:red/#00ffff",
            PatternTarget("checkerboard", 2, colours=("red", "#00ffff")),
        ),
        ("stripes:horizontal:lime", PatternTarget("stripes", 1, "horizontal", colours=("lime",))),
        ("solid:#ff0000", PatternTarget("solid", colours=("#ff0000",))),
    ],
)
def test_pattern_specs(spec: str, expected: PatternTarget) -> None:
    assert parse_pattern(spec) == expected


def test_three_tone_drawing_with_f3_shows_in_the_target_sheet(tmp_path: Path) -> None:
    stills = tmp_path / "stills"
    targets = _targets(
        tmp_path, "--svg", str(DATA / "threetone.svg"), "--fit", "20", "--rules", "f3",
        "--stills", str(stills),
    )  # fmt: skip
    np.testing.assert_array_equal(targets[0], golden("threetone.txt"))
    sheet = np.asarray(Image.open(stills / "target-1.png"))
    # Each cell's centre shows rank r of 3 as grey (r - 1) / 2: 0, 128, 255.
    centres = sheet[5::10, 5::10, 0]
    greys = {1: 0, 2: 128, 3: 255}
    np.testing.assert_array_equal(centres, np.vectorize(greys.get)(golden("threetone.txt")))


def test_a_logo_is_in_the_target_but_not_in_the_bias(tmp_path: Path) -> None:
    # f6 is bias-ambiguous: inside and outside the logo the bias takes both of its greys.
    logo = write_svg(tmp_path, '<circle cx="10" cy="8" r="6" fill="white"/>', name="logo.svg")
    stills = tmp_path / "stills"
    (target,) = _targets(tmp_path, "--svg", str(logo), "--stills", str(stills), "--seed", "3")
    bias = np.asarray(Image.open(stills / "bias.png"))[5::10, 5::10, 0]
    inside, outside = bias[target == 2], bias[target == 1]
    assert set(inside.tolist()) == set(outside.tolist()) == {0, 255}
    assert (target == 2).sum() > 80


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (["--pattern", "dots"], "--pattern 'dots': unknown pattern 'dots'"),
        (["--pattern", "checkerboard:two"], "cannot read 'two'"),
        (["--pattern", "stripes:2:2"], "cannot read '2'"),
        (["--svg", "a.svg", "--fit", "0"], "argument --fit: '0': give 'cells' or a whole number"),
        (["--svg", "a.svg", "--offset", "3"], "argument --offset: '3': give COLUMNS,ROWS"),
        (["--image", "a.png", "--thresholds", "x"], "argument --thresholds: 'x'"),
        (["--image", "a.png", "--thresholds", "0.7,0.2"], "must rise strictly"),
        (["--text", "x", "--text-level", "0"], "argument --text-level: '0': give a level"),
        (["--svg", "missing.svg"], "missing.svg: SVG file not found"),
        (["--grid", "missing.txt"], "missing.txt: ASCII grid file not found"),
        (["--image", "missing.png"], "missing.png: image file not found"),
        ([], "no target given: use --text WORD, --svg FILE"),
    ],
)
def test_bad_options_are_one_error_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], match: str
) -> None:
    line = _error(capsys, *args, "-o", str(tmp_path / "out.mp4"))
    assert match in line
    assert not (tmp_path / "out.json").exists()


def test_pattern_levels_outside_the_rule_set(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    line = _error(capsys, "--pattern", "checkerboard:1:1/3", "-o", str(tmp_path / "o.mp4"))
    assert "pattern checkerboard: level 3 is outside 1..2" in line
