"""Playlists: several presets in one file, each item where the manifest says, bad ones refused."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from probe import counted_frames, decoded_frames

PRESET = """title = "{name}"
targets = [{{ text = "{word}" }}]
size = "{size}"
square = 10
blur = 5
fps = 10
seed = {seed}
bias_seconds = 1
trigger_seconds = 0.5
"""


def write_presets(folder: Path, size: str = "200x150") -> None:
    (folder / "one.toml").write_text(PRESET.format(name="one", word="hi", size="200x150", seed=1))
    (folder / "two.toml").write_text(PRESET.format(name="two", word="ok", size=size, seed=2))


SHOW = """title = "room 2"
rest_seconds = 0.5
[[items]]
preset = "one.toml"
plays = 2
[[items]]
preset = "two.toml"
card = "Look at the centre of the cross"
card_seconds = 0.3
rest_seconds = 0.2
"""


@pytest.mark.slow
def test_a_playlist_lays_its_items_end_to_end_in_one_file(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    write_presets(tmp_path)
    show = tmp_path / "show.toml"
    show.write_text(SHOW)
    out = tmp_path / "show.mkv"
    status, _, err = run_cli("playlist", show, "-o", out)
    assert status == 0, err
    manifest = json.loads((tmp_path / "show.json").read_text())
    assert manifest["title"] == "room 2"
    one, two = manifest["items"]
    assert (one["first_frame"], one["frame_count"]) == (0, 40)  # 2 x (10 + 5 + 5)
    assert (two["first_frame"], two["frame_count"]) == (40, 20)  # 3 + 10 + 5 + 2
    kinds = [s["kind"] for s in manifest["segments"]]
    assert kinds == ["bias", "trigger", "rest"] * 2 + ["card", "bias", "trigger", "rest"]
    assert manifest["frame_count"] == counted_frames(out) == 60
    # Each item's frames are its preset's own images, exactly (FFV1 is lossless).
    frames = np.frombuffer(decoded_frames(out, "rgb24"), np.uint8).reshape(-1, 150, 200, 3)
    for name, first in (("one", 0), ("two", 43)):
        stills = tmp_path / f"stills-{name}"
        assert run_cli("render", tmp_path / f"{name}.toml", "--stills", stills)[0] == 0
        bias = np.asarray(Image.open(stills / "bias.png").convert("RGB"))
        assert np.array_equal(frames[first], bias), name
    assert not np.array_equal(frames[0], frames[43])


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ('items = [{ preset = "one.toml", plays = 0 }]', "items[1]: key 'plays'"),
        ('items = [{ preset = "nowhere.toml" }]', "items[1]: key 'preset'"),
        ('items = [{ preset = "one.toml", colour = 1 }]', "items[1]: key 'colour'"),
        ('rest_level = 3\nitems = [{ preset = "one.toml" }]', "key 'rest_level'"),
        ("title = 1\nitems = []", "key 'title'"),
        ('items = [{ preset = "one.toml" }, { preset = "two.toml" }]', "one file has one size"),
        ('fps = 0\nitems = [{ preset = "one.toml" }]', "key 'fps'"),
    ],
)
def test_bad_playlists_name_the_file_and_key_and_write_nothing(
    tmp_path: Path, run_cli, text: str, words: str
) -> None:  # type: ignore[no-untyped-def]
    write_presets(tmp_path, size="160x120")
    show = tmp_path / "show.toml"
    show.write_text(text + "\n")
    before = set(os.listdir(tmp_path))
    status, _, err = run_cli("playlist", show, "-o", tmp_path / "out.mp4")
    assert status == 2
    last = err.strip().splitlines()[-1]
    assert str(show) in last and words in last
    assert set(os.listdir(tmp_path)) == before


def test_a_playlist_is_refused_as_a_gif_before_any_work(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    write_presets(tmp_path)
    show = tmp_path / "show.toml"
    show.write_text(SHOW)
    status, _, err = run_cli("playlist", show, "-o", tmp_path / "show.gif")
    assert status == 2 and "a playlist is written as" in err


MINE = """name = "mine"
dpi = 196
distance_cm = 60
gamma = 2.4
[rules.f6]
name = "f6-mine"
pairs = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]
"""
ON_A_DISPLAY = """title = "{name}"
{display}size = [400, 300]
targets = [{{ pattern = "checkerboard" }}]
seed = 4
fps = 10
bias_seconds = 1
trigger_seconds = 0.5
"""


def test_an_item_is_shown_on_its_presets_display_as_render_shows_it(
    tmp_path: Path,
    run_cli,  # type: ignore[no-untyped-def]
) -> None:
    (tmp_path / "mine.toml").write_text(MINE)
    (tmp_path / "on.toml").write_text(
        ON_A_DISPLAY.format(name="on", display='display = "mine.toml"\n')
    )
    (tmp_path / "plain.toml").write_text(ON_A_DISPLAY.format(name="plain", display=""))
    show = tmp_path / "show.toml"
    show.write_text('items = [{ preset = "on.toml" }, { preset = "plain.toml" }]\n')
    status, _, err = run_cli("playlist", show, "-o", tmp_path / "frames" / "frame-%06d.png")
    assert status == 0, err
    frames = sorted((tmp_path / "frames").glob("frame-*.png"))
    assert len(frames) == 2 * (10 + 5)
    for name, first in (("on", 0), ("plain", 15)):
        stills = tmp_path / f"stills-{name}"
        assert run_cli("render", tmp_path / f"{name}.toml", "--stills", stills)[0] == 0
        # The bias's first frame and the trigger's, each the preset's still to the byte.
        assert frames[first].read_bytes() == (stills / "bias.png").read_bytes(), name
        assert frames[first + 10].read_bytes() == (stills / "trigger-1.png").read_bytes(), name
    # The display made the difference: its tuned f6 and its squares of 50 px, not 25.
    assert frames[0].read_bytes() != frames[15].read_bytes()
    # Said as render says it, the item named; and kept in the manifest as render keeps it.
    _, _, rendered = run_cli("render", tmp_path / "on.toml", "-o", tmp_path / "on.gif")
    notes = [line for line in rendered.splitlines() if "display" in line or "viewed" in line]
    assert notes, rendered
    for line in notes:
        note = line.removeprefix("afterimage-video: note: ")
        assert f"afterimage-video: note: items[1] (on.toml): {note}" in err.splitlines(), err
    assert "items[2]" not in err
    by_render = json.loads((tmp_path / "on.json").read_text())
    on, plain = json.loads((tmp_path / "frames.json").read_text())["items"]
    assert on["display"] == by_render["display"] == "mine"
    assert on["viewing"] == by_render["viewing"]
    assert "display" not in plain and "viewing" not in plain
    # The pages of a playlist say it too (the xr page's items share one viewing).
    twice = tmp_path / "twice.toml"
    twice.write_text('items = [{ preset = "on.toml" }, { preset = "on.toml" }]\n')
    for command, playlist in (("player", show), ("xr", twice)):
        status, _, said = run_cli(command, "--playlist", playlist, "-o", tmp_path / "p.html")
        assert status == 0, said
        items = "items[1] (on.toml)" + (", items[2] (on.toml)" if command == "xr" else "")
        for line in notes:
            note = line.removeprefix("afterimage-video: note: ")
            assert f"afterimage-video: note: {items}: {note}" in said.splitlines(), said
        (tmp_path / "p.html").unlink()
