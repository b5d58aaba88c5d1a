"""The colour options on the command line and in presets, end to end."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from clirun import run_main
from pagedata import decoded, page_data
from PIL import Image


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
