"""Display profiles through the command line: displays list/show, render --display, the key."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from clirun import run_main
from errorlines import the_error_line

F6_MINE = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    return run_main(argv, capsys)


def profile(folder: Path, name: str = "mine", extra: str = "") -> Path:
    path = folder / f"{name}.toml"
    pairs = ", ".join(json.dumps(pair) for pair in F6_MINE)
    path.write_text(
        f'name = "{name}"\ndpi = 196\ndistance_cm = 60\ngamma = 2.4\n{extra}'
        f'[rules.f6]\nname = "f6-{name}"\npairs = [{pairs}]\n',
        encoding="utf-8",
    )
    return path


def manifest(argv: list[str], out: Path, capsys: pytest.CaptureFixture[str]) -> dict[str, Any]:
    status, _, err = run([*argv, "-o", str(out)], capsys)
    assert status == 0, err
    document: dict[str, Any] = json.loads(out.read_text())
    return document


def test_displays_list_names_the_papers_two_displays(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run(["displays", "list"], capsys)
    lines = out.splitlines()
    assert status == 0 and len(lines) == 2
    assert lines[0].split()[:2] == ["paper-laptop", "98@60"]
    assert lines[1].split()[:2] == ["paper-macbook", "227@50"]


def test_displays_show_prints_a_profile_as_text_and_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status, out, _ = run(["displays", "show", "paper-laptop", "--json"], capsys)
    document = json.loads(out)
    assert status == 0 and (document["dpi"], document["distance_cm"]) == (98, 60)
    status, out, _ = run(["displays", "show", str(profile(tmp_path))], capsys)
    assert status == 0
    assert "viewing 196@60" in out and "gamma 2.4" in out
    assert "f6 tuned as f6-mine: (1, 0.52) -> a1, (0, 0.3) -> a1" in out


def test_render_display_takes_its_viewing_and_tuned_rule_set(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = profile(tmp_path)
    found = manifest(
        ["render", "--text", "hi", "--display", str(path)], tmp_path / "a.json", capsys
    )
    assert found["rules"] == {"name": "f6-mine", "pairs": F6_MINE}
    assert found["viewing"]["scale"] == 2 and found["square"] == 50
    assert found["size"] == [1600, 1200] and found["display"] == "mine"
    err = capsys.readouterr().err
    # --viewing wins over the display's; a paper rule set it has not tuned stays the paper's.
    found = manifest(
        ["render", "--text", "hi", "--display", str(path), "--viewing", "98", "--rules", "f2"],
        tmp_path / "b.json",
        capsys,
    )
    assert found["square"] == 25 and found["rules"]["name"] == "f2"
    assert err == ""


def test_a_shipped_display_by_name_is_the_papers_geometry(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    found = manifest(
        ["render", "--text", "hi", "--display", "paper-macbook"], tmp_path / "m.json", capsys
    )
    # 227 dpi from 50 cm: scale (227 / 98) x (50 / 60) = 1.93, squares of round(25 x 1.93) px.
    assert found["square"] == 48 and found["rules"]["name"] == "f6"


def test_a_presets_display_key_and_the_command_line_over_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    profile(tmp_path)
    preset = tmp_path / "show.toml"
    preset.write_text(
        'title = "on my display"\nrules = "f6"\ndisplay = "mine.toml"\n'
        'targets = [{ text = "hi" }]\n'
    )
    found = manifest(["render", str(preset)], tmp_path / "p.json", capsys)
    assert found["rules"]["name"] == "f6-mine" and found["square"] == 50
    found = manifest(
        ["render", str(preset), "--display", "paper-laptop"], tmp_path / "q.json", capsys
    )
    assert found["rules"]["name"] == "f6" and found["square"] == 25


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ('display = "absent.toml"\n', "key 'display': 'absent.toml' is neither a profile file"),
        ('display = "paper-laptop"\nviewing = "98@60"\n', "give viewing or display, not both"),
    ],
)
def test_a_bad_display_key_is_refused_by_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, words: str
) -> None:
    preset = tmp_path / "bad.toml"
    preset.write_text(f'title = "bad"\n{text}targets = [{{ text = "hi" }}]\n')
    out = tmp_path / "x.json"
    status, _, err = run(["render", str(preset), "-o", str(out)], capsys)
    assert status == 2 and words in the_error_line(err) and not out.exists()


def test_a_bad_display_option_is_refused_naming_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("dpi = -3\n")
    out = tmp_path / "x.json"
    status, _, err = run(["render", "--text", "hi", "--display", str(bad), "-o", str(out)], capsys)
    line = the_error_line(err)
    assert status == 2 and not out.exists()
    assert line.startswith(f"afterimage-video: error: --display: {bad}: key 'dpi'")
    status, _, err = run(["displays", "show", "projector"], capsys)
    assert status == 2 and "shipped: paper-laptop, paper-macbook" in the_error_line(err)


def test_a_presets_output_is_out_of_date_when_its_display_profile_changes(
    tmp_path: Path,
) -> None:
    from afterimage_video.sequences.batch import preset_fingerprint
    from afterimage_video.sequences.presets import load_preset

    path = profile(tmp_path)
    preset = tmp_path / "show.toml"
    preset.write_text('title = "t"\ndisplay = "mine.toml"\ntargets = [{ text = "hi" }]\n')
    before = preset_fingerprint(load_preset(preset))
    path.write_text(path.read_text().replace("gamma = 2.4", "gamma = 2.5"))
    assert preset_fingerprint(load_preset(preset)) != before


def test_presets_export_renders_a_presets_display_as_render_does(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    profile(tmp_path)
    preset = tmp_path / "show.toml"
    preset.write_text(
        'title = "t"\ndisplay = "mine.toml"\ntargets = [{ pattern = "checkerboard" }]\n'
        'size = [400, 300]\nfps = 10\nbias_seconds = 1\ntrigger_seconds = 0.5\nformat = "gif"\n'
    )
    status, _, err = run(["presets", "export", str(preset), "--out", str(tmp_path / "v")], capsys)
    assert status == 0, err
    exported = json.loads((tmp_path / "v" / "show.json").read_text())
    rendered = manifest(["render", str(preset)], tmp_path / "r.json", capsys)
    assert exported["rules"] == rendered["rules"] == {"name": "f6-mine", "pairs": F6_MINE}
    for key in ("viewing", "display", "square", "blur", "size", "frame_count"):
        assert exported[key] == rendered[key], key
