"""The colour options on the command line and in presets, end to end."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from clirun import run_main
from errorlines import the_error_line
from pagedata import decoded, page_data
from PIL import Image

from afterimage_video.grid import Geometry


def test_rules_show_flags_a_colour_rule_set_whose_luminance_shows_the_trigger(
    capsys: pytest.CaptureFixture[str],
) -> None:
    status, out, _ = run_main(["rules", "show", "f6", "--channels", "rgb"], capsys)
    assert status == 0
    assert out.count("== channel ") == 3
    assert "FLAGGED: every channel hides the target in the trigger image" in out
    status, out, _ = run_main(["rules", "show", "f6,f2,f6", "--json"], capsys)
    document = json.loads(out)
    assert [c["name"] for c in document["per_channel"]] == ["f6", "f2", "f6"]
    assert document["per_channel"][1]["bias_ambiguous"] is True
    assert document["luminance"]["bias_ambiguous"] is True
    # f2's trigger shows its target already in its own channel: not luminance's doing.
    assert document["luminance"]["flagged"] == []


def test_rules_show_refuses_two_rule_sets(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run_main(["rules", "show", "f6,f2"], capsys)
    assert status == 2
    assert err.strip().splitlines()[-1].startswith("afterimage-video: error: rules show 'f6,f2'")


@pytest.mark.parametrize(
    ("extra", "named"),
    [
        (["--text-colour", "reddish"], "--text-colour 'reddish' is not a CSS colour"),
        (["--background-colour", "#ff000080"], "--background-colour '#ff000080' is partly"),
        (["--rules", "f6,f9,f6"], "--rules: unknown rule set 'f9'"),
        (["--rules", "f6,f2", "--channels", "rgb"], "--rules 'f6,f2': give one rule set"),
        (["--text-colour", "#010101", "--background-colour", "black"], "both become black"),
        (["--text-colour", "red", "--text-level", "1"], "'level' (set by --text-level"),
    ],
)
def test_bad_colour_options_fail_in_one_line_and_write_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], named: str
) -> None:
    output = tmp_path / "x.mp4"
    status, _, err = run_main(["render", "--text", "hi", *extra, "-o", output], capsys)
    assert status == 2
    last = err.strip().splitlines()[-1]
    assert last.startswith("afterimage-video: error: ") and named in last
    assert "Traceback" not in err
    assert not output.exists() and not output.with_suffix(".json").exists()


def test_a_preset_sets_colour_and_names_a_bad_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    preset = tmp_path / "p.toml"
    preset.write_text(
        'title = "t"\nchannels = "rgb"\nrules = ["f6", "f3", "f6"]\n'
        'text_colour = "red"\ntargets = [{ text = "hi" }]\n'
    )
    status, _, err = run_main(["render", preset, "-o", tmp_path / "p.json"], capsys)
    assert status == 0, err
    document = json.loads((tmp_path / "p.json").read_text())
    assert document["rules"]["name"] == "f6,f3,f6"
    assert document["colour"]["text_colour"] == "red"
    assert len(document["targets"][0]) == 3  # a grid per channel
    preset.write_text('title = "t"\nchannels = "cmyk"\ntargets = [{ text = "hi" }]\n')
    status, _, err = run_main(["render", preset, "-o", tmp_path / "q.json"], capsys)
    assert status == 2
    assert "key 'channels' 'cmyk' is not one of rgb, lms" in err


def test_the_colour_presets_are_exclusive_to_the_afterimage(
    capsys: pytest.CaptureFixture[str],
) -> None:
    for preset in ("colour-red-word-seen-in-cyan", "colour-sunset-two-colour-svg"):
        status, out, _ = run_main(["audit", preset, "--no-ocr", "--json"], capsys)
        document = json.loads(out)
        assert status == 0 and document["exclusive"], preset
        assert set(document["views"]) == {
            "red",
            "green",
            "blue",
            "luminance",
            "red-green",
            "blue-yellow",
        }


def test_a_grey_render_stays_grey_unless_colour_is_asked_for(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status, _, _ = run_main(["render", "--text", "hi", "-o", tmp_path / "g.json"], capsys)
    document = json.loads((tmp_path / "g.json").read_text())
    assert status == 0 and "colour" not in document and "pairs" in document["rules"]


def test_a_playlist_page_of_colour_items_is_on_their_mean_colour(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """As a colour sequence's own page: each channel's mean of the items' last triggers."""
    from afterimage_video.sequences.catalogue import find_preset

    preset = find_preset("colour-red-word-seen-in-cyan")
    show = tmp_path / "show.toml"
    show.write_text(f"items = [{{ preset = {json.dumps(str(preset))} }}]\n")
    page = tmp_path / "show.html"
    status, _, err = run_main(["player", "--playlist", show, "-o", page], capsys)
    assert status == 0, err
    data = page_data(page)
    trigger = decoded(data["images"]["item-1/trigger-1"]).astype(np.float64)
    mean = [int(np.floor(trigger[..., c].mean() + 0.5)) for c in range(3)]
    assert len(set(mean)) > 1 and data["surround"] == "#" + "".join(f"{v:02x}" for v in mean)


def test_the_player_shows_the_colour_images_on_their_mean_colour(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    page = tmp_path / "show.html"
    status, _, err = run_main(
        ["player", "colour-red-word-seen-in-cyan", "--stills", tmp_path / "s", "-o", page], capsys
    )
    assert status == 2 and "--stills is for video files" in err  # the page takes no stills
    status, _, err = run_main(["player", "colour-red-word-seen-in-cyan", "-o", page], capsys)
    assert status == 0, err
    data = page_data(page)
    bias = decoded(data["images"]["bias"])
    status, _, _ = run_main(
        ["render", "colour-red-word-seen-in-cyan", "--stills", tmp_path / "s"], capsys
    )
    assert np.array_equal(bias, np.asarray(Image.open(tmp_path / "s" / "bias.png").convert("RGB")))
    trigger = decoded(data["images"]["trigger-1"]).astype(np.float64)
    mean = [int(np.floor(trigger[..., c].mean() + 0.5)) for c in range(3)]
    assert data["surround"] == "#" + "".join(f"{v:02x}" for v in mean)
    assert len(set(mean)) > 1  # a colour, not a grey


def test_calibrate_channels_writes_a_page_that_tunes_each_primary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    page = tmp_path / "c.html"
    status, _, err = run_main(["calibrate", "--channels", "rgb", "-o", page], capsys)
    assert status == 0, err
    data = page_data(page)
    assert data["title"].endswith("f6 in red, green and blue")
    assert [p["name"].rsplit(" ", 1)[1] for p in data["parameters"]] == [
        "(red)", "(red)", "(green)", "(green)", "(blue)", "(blue)"
    ]  # fmt: skip
    status, _, err = run_main(["calibrate", "--channels", "lms", "-o", tmp_path / "l.html"], capsys)
    assert status == 2 and "calibrate --channels lms: the page tunes the display's primaries" in err
    assert not (tmp_path / "l.html").exists()


def test_the_webxr_page_shows_the_colour_images_on_their_mean_colour(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    page = tmp_path / "xr.html"
    status, _, err = run_main(["xr", "colour-red-word-seen-in-cyan", "-o", page], capsys)
    assert status == 0, err
    data = page_data(page)
    trigger = decoded(data["images"]["trigger-1"]).astype(np.float64)
    assert len({tuple(p) for p in trigger[::50, ::50].reshape(-1, 3)}) > 2  # the colour trigger
    mean = [int(np.floor(trigger[..., c].mean() + 0.5)) for c in range(3)]
    assert data["surround"] == "#" + "".join(f"{v:02x}" for v in mean)
    assert len(set(mean)) > 1


def test_an_experiment_with_a_colour_stimulus_has_its_mean_colour_around(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "red.toml").write_text(
        'title = "red"\ntargets = [{ text = "hi" }]\nsize = [200, 100]\nsquare = 10\nblur = 5\n'
        'text_colour = "cyan"\nbackground_colour = "white"\n'
    )
    (tmp_path / "grey.toml").write_text(
        'title = "grey"\ntargets = [{ text = "hi" }]\nsize = [200, 100]\nsquare = 10\nblur = 5\n'
    )
    (tmp_path / "design.toml").write_text(
        'title = "t"\nquestion = "q"\n[timing.afterimage]\nbias_seconds = 1\ntrigger_seconds = 1\n'
        "[timing.normal]\nbias_seconds = 1\ntrigger_seconds = 1\n"
        '[stimuli]\nred = { preset = "red.toml" }\n'
        'grey = { preset = "grey.toml" }\n'
        '[[blocks]]\nname = "b"\nkind = "trials"\nstimuli = ["red", "grey"]\n'
    )
    page = tmp_path / "s.html"
    status, _, err = run_main(["experiment", tmp_path / "design.toml", "-o", page], capsys)
    assert status == 0, err
    data = page_data(page)
    triggers = [
        decoded(data["images"][f"{n}/trigger-1"]).astype(np.float64) for n in ("red", "grey")
    ]
    mean = [int(np.floor(np.mean([t[..., c].mean() for t in triggers]) + 0.5)) for c in range(3)]
    assert data["surround"] == "#" + "".join(f"{v:02x}" for v in mean)
    assert len(set(mean)) > 1  # a colour, not a grey
    assert data["stimuli"]["red"]["rules"] == "f6" and data["stimuli"]["grey"]["rules"] == "f6"


def test_a_displays_tuned_rule_set_is_each_channels_that_names_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    tuned = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]
    (tmp_path / "mine.toml").write_text(
        'name = "mine"\ndpi = 98\ndistance_cm = 60\ngamma = 2.2\n'
        f'[rules.f6]\nname = "f6-mine"\npairs = {json.dumps(tuned)}\n'
    )
    out = tmp_path / "m.json"
    argv = ["render", "--text", "hi", "--rules", "f6,f2,f6", "--display", tmp_path / "mine.toml"]
    status, _, err = run_main([*argv, "-o", out], capsys)
    assert status == 0, err
    channels = json.loads(out.read_text())["rules"]["channels"]
    assert [c["name"] for c in channels] == ["f6-mine", "f2", "f6-mine"]
    assert channels[0]["pairs"] == tuned == channels[2]["pairs"]
    assert (
        "display mine: rule sets per channel f6-mine (f6 as tuned on it), f2 (not tuned on this"
        " display: the paper's intensities), f6-mine (f6 as tuned on it)"
    ) in err


def test_a_primarys_own_tuning_is_its_channels_in_rgb_and_the_one_tuning_elsewhere(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """calibrate --channels rgb tunes each primary; a profile keeps them under [primaries],
    and a colour render in the rgb basis takes a primary's own for its channel, the
    profile's one tuning for a primary without, and a grey or lms render the one tuning."""
    one = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]
    red = [[1, 0.55, 1], [0, 0.28, 1], [0, 0.45, 2], [1, 0.72, 2]]
    blue = [[1, 0.5, 1], [0, 0.33, 1], [0, 0.5, 2], [1, 0.68, 2]]
    profile = tmp_path / "mine.toml"
    profile.write_text(
        'name = "mine"\ndpi = 98\n'
        f'[rules.f6]\nname = "f6-mine"\npairs = {json.dumps(one)}\n'
        f'[primaries.red.rules.f6]\nname = "f6-red-mine"\npairs = {json.dumps(red)}\n'
        f'[primaries.blue.rules.f6]\nname = "f6-blue-mine"\npairs = {json.dumps(blue)}\n'
    )

    def rendered(*options: str) -> tuple[dict[str, Any], str]:
        out = tmp_path / "out.json"
        argv = ["render", "--text", "hi", *options, "--display", profile, "-o", out]
        status, _, err = run_main(argv, capsys)
        assert status == 0, err
        return json.loads(out.read_text())["rules"], err

    rules, err = rendered("--channels", "rgb")
    assert [c["name"] for c in rules["channels"]] == ["f6-red-mine", "f6-mine", "f6-blue-mine"]
    assert [c["pairs"] for c in rules["channels"]] == [red, one, blue]
    assert (
        "rule sets per channel f6-red-mine (f6 as tuned on its red primary), f6-mine (f6 as"
        " tuned on it), f6-blue-mine (f6 as tuned on its blue primary)"
    ) in err
    rules, _ = rendered("--channels", "rgb", "--rules", "f6,f2,f6")
    assert [c["name"] for c in rules["channels"]] == ["f6-red-mine", "f2", "f6-blue-mine"]
    for grey_or_cones in ((), ("--channels", "lms")):
        rules, err = rendered(*grey_or_cones)
        named = [c["name"] for c in rules["channels"]] if "channels" in rules else [rules["name"]]
        assert set(named) == {"f6-mine"} and "primary" not in err


F6 = {(1, 0.52, 1), (0, 0.25, 1), (0, 0.48, 2), (1, 0.74, 2)}


def whole_cell_centres(still: Path, geometry: Geometry) -> np.ndarray[Any, Any]:
    """Each whole cell's centre pixel away from the crosshair, (cells, 3), and which cells."""
    pixels = np.asarray(Image.open(still).convert("RGB"))
    m, (x0, y0) = geometry.square, geometry.origin
    rows, columns = np.meshgrid(
        np.arange(geometry.rows), np.arange(geometry.columns), indexing="ij"
    )
    ys, xs = rows * m + y0 + m // 2, columns * m + x0 + m // 2
    cx, cy = geometry.centre
    keep = (rows * m + y0 >= 0) & (columns * m + x0 >= 0) & (ys + m // 2 <= geometry.height)
    keep &= xs + m // 2 <= geometry.width
    keep &= ~((np.abs(ys - cy) <= 23) & (np.abs(xs - cx) <= 23))
    return pixels[ys[keep], xs[keep]].astype(np.int64), keep


def colour_grid_preset(folder: Path) -> Path:
    (folder / "g.txt").write_text(
        "legend: r = 1, c = 1\n"  # the preset's legend replaces this one
        "rrrr....\nrrrr....\n....cccc\n....cccc\n....2222\n"
    )
    preset = folder / "p.toml"
    preset.write_text(
        'title = "t"\nchannels = "rgb"\nrules = "f6"\nsize = [400, 300]\nsquare = 25\n'
        "blur = 13\nseed = 11\n"
        'targets = [\n  { grid = "g.txt", legend = { r = "#ff0000", c = "cyan", 2 = 2,'
        ' "." = "background" } },\n'
        '  { pattern = "stripes", period = 2, colours = ["lime", "#ff00ff", "blue"] },\n]\n'
    )
    return preset


def test_a_colour_grid_and_pattern_show_their_colours_levels_in_every_still(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    preset = colour_grid_preset(tmp_path)
    status, _, err = run_main(
        ["render", preset, "--stills", tmp_path / "s", "-o", tmp_path / "m.json"], capsys
    )
    assert status == 0, err
    targets = [np.array(t) for t in json.loads((tmp_path / "m.json").read_text())["targets"]]
    geometry = Geometry(400, 300, 25)
    grid = targets[0][:, 4:9, 4:12]  # the 8 x 5 block, centred on the crosshair's corner
    assert grid[:, 0, 0].tolist() == [2, 1, 1] and grid[:, 2, 4].tolist() == [1, 2, 2]
    assert grid[:, 4, 4].tolist() == [2, 2, 2] and grid[:, 4, 0].tolist() == [1, 1, 1]
    stripes = targets[1][:, 0, geometry.columns_left : geometry.columns_left + 6]
    assert stripes.T.tolist() == [[1, 2, 1]] * 2 + [[2, 1, 2]] * 2 + [[1, 1, 2]] * 2
    bias, keep = whole_cell_centres(tmp_path / "s" / "bias.png", geometry)
    for k, ranks in enumerate(targets, 1):
        shown, _ = whole_cell_centres(tmp_path / "s" / f"target-{k}.png", geometry)
        trigger, _ = whole_cell_centres(tmp_path / "s" / f"trigger-{k}.png", geometry)
        for channel in range(3):
            rank = ranks[channel][keep]
            assert np.array_equal(shown[:, channel], (rank - 1) * 255)  # a1 dark, a2 full
            greys = bias[:, channel] / 255, np.round(trigger[:, channel] / 255, 2)
            used = set(zip(*greys, rank.tolist(), strict=True))
            assert used <= F6 and {r for *_, r in used} == {1, 2}
    first = {p.name: p.read_bytes() for p in (tmp_path / "s").iterdir()}
    status, _, _ = run_main(["render", preset, "--stills", tmp_path / "t"], capsys)
    assert status == 0 and first == {p.name: p.read_bytes() for p in (tmp_path / "t").iterdir()}


def test_a_pattern_takes_colours_on_the_command_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["render", "--pattern", "checkerboard:1:red/#00ffff", "--size", "200x100"]
    status, _, err = run_main([*argv, "--channels", "rgb", "-o", tmp_path / "c.json"], capsys)
    assert status == 0, err
    ranks = np.array(json.loads((tmp_path / "c.json").read_text())["targets"][0])
    geometry = Geometry(200, 100, 25)
    red = (
        np.add.outer(np.arange(geometry.rows), np.arange(geometry.columns))
        - geometry.rows_above
        - geometry.columns_left
    ) % 2 == 0
    assert np.array_equal(ranks[0], np.where(red, 2, 1))
    assert np.array_equal(ranks[1], np.where(red, 1, 2)) and np.array_equal(ranks[2], ranks[1])
    # In grey the colours pick levels by lightness, as an SVG's fills: red a1, cyan a2.
    status, _, err = run_main([*argv, "-o", tmp_path / "g.json"], capsys)
    document = json.loads((tmp_path / "g.json").read_text())
    assert status == 0 and "colour" not in document
    assert np.array_equal(np.array(document["targets"][0]), np.where(red, 1, 2))


@pytest.mark.parametrize(
    ("grid", "entry", "extra", "named"),
    [
        (
            "legend: r = #ff000080\nr\n",
            "{ grid = 'g.txt' }",
            [],
            "g.txt line 1: legend 'r' = '#ff000080' is partly transparent",
        ),
        (
            "legend: r = reddish\nr\n",
            "{ grid = 'g.txt' }",
            [],
            "g.txt line 1: legend 'r' = 'reddish': give a level >= 1, 'background' or a CSS colour",
        ),
        (
            "r.\n",
            "{ grid = 'g.txt', legend = { r = 'rgb(300 0 0 / 0.5)' } }",
            [],
            "targets[1]: legend 'r' = 'rgb(300 0 0 / 0.5)' is partly transparent",
        ),
        (
            "r.\n",
            "{ pattern = 'stripes', colours = ['red', 'blurple'] }",
            [],
            "targets[1]: 'colours' 'blurple' is not a CSS colour",
        ),
        (
            "legend: r = red, . = background\nr.\n",
            "{ grid = 'g.txt', background = 2 }",
            ["--background-colour", "white"],
            "both the background level 2 (--background-level or 'background') and"
            " --background-colour set its background",
        ),
    ],
)
def test_bad_grid_and_pattern_colours_fail_in_one_line_and_write_nothing(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    grid: str,
    entry: str,
    extra: list[str],
    named: str,
) -> None:
    (tmp_path / "g.txt").write_text(grid)
    preset = tmp_path / "p.toml"
    preset.write_text(f'title = "t"\nchannels = "rgb"\ntargets = [{entry}]\n')
    output = tmp_path / "x.mp4"
    status, _, err = run_main(["render", preset, *extra, "-o", output], capsys)
    assert status == 2
    assert named in the_error_line(err)
    assert "Traceback" not in err
    assert not output.exists() and not output.with_suffix(".json").exists()


def test_a_bad_pattern_colour_on_the_command_line_is_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for spec, named in (
        ("checkerboard:1:red/blurple", "the colour 'blurple' is not a CSS colour"),
        ("checkerboard:1:1/red", "'1/red' mixes levels and colours"),
        ("solid:2:red", "give levels or colours, not both"),
    ):
        status, _, err = run_main(["render", "--pattern", spec, "-o", tmp_path / "x.mp4"], capsys)
        assert status == 2 and f"--pattern {spec!r}: " in the_error_line(err) and named in err
        assert not (tmp_path / "x.mp4").exists()
