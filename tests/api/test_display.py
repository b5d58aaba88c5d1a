"""A display profile through the Python API: its viewing and its tuned rule sets, as render
applies them (sequences/options.py's displayed_options, which both use)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import afterimage_video as av
from afterimage_video.rendering.viewing import parse_viewing

F6_MINE = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]
PROFILE = """name = "mine"
dpi = 196
distance_cm = 60
gamma = 2.4
[rules.f6]
name = "f6-mine"
pairs = {pairs}
"""
# Small and seeded: a checkerboard needs no font, 400 x 300 px keeps the render quick.
PRESET = """title = "on mine"
{display}size = [400, 300]
targets = [{{ pattern = "checkerboard" }}]
seed = 4
bias_seconds = 1
trigger_seconds = 1
"""


def write_preset(folder: Path, display: bool = True) -> Path:
    (folder / "mine.toml").write_text(PROFILE.format(pairs=json.dumps(F6_MINE)))
    name = "on-mine.toml" if display else "plain.toml"
    line = 'display = "mine.toml"\n' if display else ""
    (folder / name).write_text(PRESET.format(display=line))
    return folder / name


def notes_of(err: str) -> list[str]:
    return [line.removeprefix("afterimage-video: note: ") for line in err.splitlines()]


def test_a_shipped_display_sets_the_viewing_as_render_does(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    seq = av.sequence(text="hi", display="paper-macbook", seed=2)
    assert seq.options.viewing == parse_viewing("227@50")
    seq.save(tmp_path / "api.json")
    status, _, err = run_cli(
        "render",
        "--text",
        "hi",
        "--display",
        "paper-macbook",
        "--seed",
        "2",
        "-o",
        tmp_path / "cli.json",
    )
    assert status == 0, err
    api, cli = (json.loads((tmp_path / f"{n}.json").read_text()) for n in ("api", "cli"))
    for key in ("viewing", "display", "rules", "size", "square", "blur", "frame_count"):
        assert api[key] == cli[key], key
    assert api["viewing"]["dpi"] == 227 and api["viewing"]["distance_cm"] == 50


def test_a_presets_display_renders_its_stills_as_render_does(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    preset = write_preset(tmp_path)
    seq = av.load_sequence(preset)
    assert seq.options.viewing == parse_viewing("196@60")
    assert seq.options.rules is not None and seq.options.rules.name == "f6-mine"
    api_notes = seq.save_stills(tmp_path / "api")
    status, _, err = run_cli("render", preset, "--stills", tmp_path / "cli")
    assert status == 0, err
    names = sorted(path.name for path in (tmp_path / "cli").iterdir())
    assert names == ["bias.png", "target-1.png", "trigger-1.png"]
    for name in names:
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert list(api_notes) == notes_of(err)
    assert api_notes[0] == "display mine: rule set f6-mine (f6 as tuned on it)"
    # The display is what made the difference: without it, f6's own greys at 98@60.
    av.load_sequence(write_preset(tmp_path, display=False)).save_stills(tmp_path / "plain")
    plain = (tmp_path / "plain" / "bias.png").read_bytes()
    assert plain != (tmp_path / "api" / "bias.png").read_bytes()


def test_a_display_given_to_a_sequence_of_a_viewing_is_refused_by_name() -> None:
    with pytest.raises(av.AfterimageError, match="key 'display': give viewing or display"):
        av.sequence(text="hi", display="paper-macbook", viewing="98@60")
