"""No output of a run replaces one of its inputs: every command that writes compares its
outputs with its inputs (by resolved path and by file) before any work, and refuses a clash
in one line, every file left as it was."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from errorlines import the_error_line

from afterimage_video.output.export.clash import Written, refuse_clashes
from afterimage_video.rendering.display import find_display

SMALL = ["--size", "160x120", "--square", "10", "--blur", "5", "--fps", "10"]
SMALL += ["--bias-seconds", "1", "--trigger-seconds", "1"]
DRAWING = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">'
    '<rect width="10" height="10" fill="white"/><rect x="3" y="3" width="4" height="4"/></svg>'
)
RULES = 'name = "mine"\npairs = [[1, 0.25, 1], [0, 0.25, 2]]\n'
GRID = "1111\n1221\n1221\n1111\n"


def picture(path: Path) -> Path:
    """A small greyscale PNG drawing: a dark square on white."""
    from PIL import Image

    image = Image.new("L", (8, 8), 255)
    image.paste(0, (2, 2, 6, 6))
    path.parent.mkdir(parents=True, exist_ok=True)
    image.save(path, format="PNG")  # whatever the name says
    return path


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under `folder` (links followed) by its path, with its bytes."""
    return {
        str(path.relative_to(folder)): path.read_bytes()
        for path in sorted(folder.rglob("*"))
        if path.is_file()
    }


Setup = Callable[[Path], list[str]]


def _image_as_sheet(tmp: Path) -> list[str]:
    picture(tmp / "in.png")
    return ["render", "--image", "in.png", "--sheet", "in.png", "-o", "y.json"]


def _image_through_dots(tmp: Path) -> list[str]:
    picture(tmp / "in.png")
    (tmp / "sub").mkdir()
    return ["render", "--image", "in.png", "--sheet", "sub/../in.png", "-o", "y.json"]


def _hard_link_as_sheet(tmp: Path) -> list[str]:
    os.link(picture(tmp / "in.png"), tmp / "other.png")
    return ["render", "--image", "in.png", "--sheet", "other.png", "-o", "y.json"]


def _symbolic_link_as_preview_video(tmp: Path) -> list[str]:
    (tmp / "link.mp4").symlink_to(picture(tmp / "in.png"))
    return ["render", "--image", "in.png", "--preview-video", "link.mp4", "-o", "y.json"]


def _still_named_as_input(tmp: Path) -> list[str]:
    picture(tmp / "stills" / "trigger-1.png")
    return ["render", "--image", "stills/trigger-1.png", "--stills", "stills", "-o", "y.json"]


def _stale_still_as_input(tmp: Path) -> list[str]:
    # Not written by this render of one target, but removed as an earlier render's still.
    picture(tmp / "stills" / "target-3.png")
    return ["render", "--image", "stills/target-3.png", "--stills", "stills"]


def _hard_link_in_the_stills(tmp: Path) -> list[str]:
    (tmp / "stills").mkdir()
    os.link(picture(tmp / "in.png"), tmp / "stills" / "bias.png")
    return ["render", "--image", "in.png", "--stills", "stills"]


def _preview_named_as_input(tmp: Path) -> list[str]:
    picture(tmp / "previews" / "preview-1.png")
    return ["render", "--image", "previews/preview-1.png", "--preview", "previews"]


def _frame_of_a_sequence(tmp: Path) -> list[str]:
    picture(tmp / "frames" / "frame-000000.png")
    return ["render", "--image", "frames/frame-000000.png", "-o", "frames/frame-%06d.png"]


def _manifest_over_a_drawing(tmp: Path) -> list[str]:
    (tmp / "logo.json").write_text(DRAWING)  # an SVG, whatever its name says
    return ["render", "--svg", "logo.json", "-o", "logo.mp4"]


def _manifest_over_a_font(tmp: Path) -> list[str]:
    from afterimage_video.shapes.text.lettering import text_font_path

    shutil.copy(text_font_path(), tmp / "font.json")
    return ["render", "--text", "hi", "--font", "font.json", "-o", "font.mp4"]


def _manifest_over_a_grid(tmp: Path) -> list[str]:
    (tmp / "shape.json").write_text(GRID)
    return ["render", "--grid", "shape.json", "-o", "shape.gif"]


def _over_the_rule_set(tmp: Path) -> list[str]:
    (tmp / "rules.json").write_text(RULES)
    return ["render", "--text", "hi", "--rules", "rules.json", "-o", "rules.json"]


def _over_the_display(tmp: Path) -> list[str]:
    shutil.copy(find_display("paper-laptop"), tmp / "display.png")
    return ["render", "--text", "hi", "--display", "display.png", "--sheet", "display.png"]


def _over_the_card(tmp: Path) -> list[str]:
    picture(tmp / "card.png")
    return ["render", "--text", "hi", "--card", "card.png", "--sheet", "card.png", "-o", "y.mp4"]


def _preset(tmp: Path, name: str = "p.json", extra: str = "", drawing: str = "logo.svg") -> Path:
    path = tmp / name
    path.write_text(f'title = "mine"\ntargets = [{{ svg = "{drawing}" }}]\n{extra}')
    (tmp / drawing).write_text(DRAWING)
    return path


def _over_the_preset(tmp: Path) -> list[str]:
    _preset(tmp)
    return ["render", "p.json", "-o", "p.json"]


def _over_the_presets_drawing(tmp: Path) -> list[str]:
    _preset(tmp, "p.toml", drawing="logo.png")  # an SVG drawing, whatever its name says
    return ["render", "p.toml", "--sheet", "logo.png", "-o", "y.json"]


def _over_the_presets_rule_set(tmp: Path) -> list[str]:
    (tmp / "rules.png").write_text(RULES)
    _preset(tmp, "p.toml", 'rules = "rules.png"\n')
    return ["render", "p.toml", "--sheet", "rules.png"]


def _player_over_its_image(tmp: Path) -> list[str]:
    picture(tmp / "in.html")
    return ["player", "--image", "in.html", "-o", "in.html"]


def _player_over_its_playlist(tmp: Path) -> list[str]:
    (tmp / "show.html").write_text('[[items]]\npreset = "experiment-hello-f6"\n')
    return ["player", "--playlist", "show.html", "-o", "show.html"]


def _playlist_over_its_preset(tmp: Path) -> list[str]:
    _preset(tmp, "p.json")
    (tmp / "show.toml").write_text('[[items]]\npreset = "p.json"\n')
    return ["playlist", "show.toml", "-o", "p.mp4"]


def _experiment_over_its_design(tmp: Path) -> list[str]:
    from afterimage_video.web.design import paper_design_path

    shutil.copy(paper_design_path(), tmp / "design.html")
    return ["experiment", "design.html", "-o", "design.html"]


def _calibrate_over_its_display(tmp: Path) -> list[str]:
    shutil.copy(find_display("paper-laptop"), tmp / "d.html")
    return ["calibrate", "--display", "d.html", "-o", "d.html"]


def _sweep_over_its_display(tmp: Path) -> list[str]:
    (tmp / "sweep").mkdir()
    shutil.copy(find_display("paper-laptop"), tmp / "sweep" / "sweep.json")
    return ["calibrate", "--sweep", "--display", "sweep/sweep.json", "-o", "sweep"]


def _model_fit_over_its_results(tmp: Path) -> list[str]:
    (tmp / "answers.json").write_text("{}")
    return ["model", "fit", "answers.json", "-o", "answers.json"]


def _construct_over_its_display(tmp: Path) -> list[str]:
    shutil.copy(find_display("paper-laptop"), tmp / "d.toml")
    return ["rules", "construct", "f6", "--display", "d.toml", "-o", "d.toml"]


def _diagram_over_its_rule_set(tmp: Path) -> list[str]:
    (tmp / "rules.svg").write_text(RULES)
    return ["rules", "diagram", "rules.svg", "-o", "rules.svg"]


def _export_over_its_preset(tmp: Path) -> list[str]:
    _preset(tmp, "p.json")
    return ["presets", "export", "p.json", "--out", "."]


def _export_over_another_presets_file(tmp: Path) -> list[str]:
    _preset(tmp, "a.toml")
    (tmp / "b.toml").write_text('title = "b"\ntargets = [{ grid = "a.json" }]\n')
    (tmp / "a.json").write_text(GRID)
    return ["presets", "export", "a.toml", "b.toml", "--out", ".", "--jobs", "1"]


CLASHES: dict[str, tuple[Setup, str]] = {
    "the same name": (_image_as_sheet, "--sheet in.png: is the image in.png"),
    "a name through ..": (_image_through_dots, "--sheet sub/../in.png: is the image in.png"),
    "a hard link": (_hard_link_as_sheet, "(the same file under another name: a hard link)"),
    "a symbolic link": (_symbolic_link_as_preview_video, "(the same file, through a symbolic"),
    "a still": (_still_named_as_input, "--stills stills: its trigger-1.png would replace"),
    "a stale still": (_stale_still_as_input, "--stills stills: its target-3.png would replace"),
    "a still linked": (_hard_link_in_the_stills, "its bias.png would replace the image in.png"),
    "a preview": (_preview_named_as_input, "--preview previews: its preview-1.png"),
    "a sequence's frame": (_frame_of_a_sequence, "-o frames: its frame-000000.png"),
    "a drawing": (_manifest_over_a_drawing, "-o logo.mp4's manifest logo.json: is the SVG"),
    "a font": (_manifest_over_a_font, "font.json: is the font font.json"),
    "a grid": (_manifest_over_a_grid, "shape.json: is the ASCII grid shape.json"),
    "a rule set": (_over_the_rule_set, "-o rules.json: is the --rules file rules.json"),
    "a display": (_over_the_display, "--sheet display.png: is the --display profile"),
    "a card": (_over_the_card, "--sheet card.png: is the --card picture card.png"),
    "a preset": (_over_the_preset, "-o p.json: is the preset p.json"),
    "a preset's drawing": (
        _over_the_presets_drawing,
        "--sheet logo.png: is the SVG drawing logo.png",
    ),
    "a preset's rules": (_over_the_presets_rule_set, "is the preset's rule set rules.png"),
    "player": (_player_over_its_image, "-o in.html: is the image in.html"),
    "player --playlist": (_player_over_its_playlist, "-o show.html: is the playlist show.html"),
    "playlist": (_playlist_over_its_preset, "-o p.mp4's manifest p.json: is the preset"),
    "experiment": (_experiment_over_its_design, "-o design.html: is the design design.html"),
    "calibrate": (_calibrate_over_its_display, "-o d.html: is the --display profile d.html"),
    "calibrate --sweep": (_sweep_over_its_display, "-o sweep: its sweep.json would replace"),
    "model fit": (_model_fit_over_its_results, "-o answers.json: is the results answers.json"),
    "rules construct": (_construct_over_its_display, "-o d.toml: is the --display profile"),
    "rules diagram": (_diagram_over_its_rule_set, "-o rules.svg: is the rule-set file rules.svg"),
    "presets export": (_export_over_its_preset, "--out p.json: is the preset p.json"),
    "presets export, two": (_export_over_another_presets_file, "--out a.json: is the ASCII grid"),
}


@pytest.mark.parametrize("case", CLASHES)
def test_an_output_that_is_an_input_is_refused_and_every_file_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, run_cli, case: str
) -> None:  # type: ignore[no-untyped-def]
    setup, said = CLASHES[case]
    monkeypatch.chdir(tmp_path)
    argv = setup(tmp_path)
    before = snapshot(tmp_path)
    status, _, err = run_cli(*argv, *(SMALL if argv[0] == "render" else []))
    assert status == 2, err
    line = the_error_line(err)
    assert said in line, line
    assert "which this run reads" in line
    assert snapshot(tmp_path) == before  # nothing written, nothing removed, nothing changed


def test_inputs_beside_the_outputs_that_no_output_replaces_are_fine(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, run_cli
) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.chdir(tmp_path)
    drawing = picture(tmp_path / "stills" / "drawing.png").read_bytes()
    argv = ["render", "--image", "stills/drawing.png", "--stills", "stills", "--sheet"]
    status, _, err = run_cli(*argv, "stills/sheet.png", "-o", "stills/drawing.mp4", *SMALL)
    assert status == 0, err
    assert (tmp_path / "stills" / "drawing.png").read_bytes() == drawing
    written = {"bias.png", "trigger-1.png", "target-1.png", "sheet.png", "drawing.mp4"}
    assert written | {"drawing.png", "drawing.json"} == set(os.listdir(tmp_path / "stills"))


def test_the_check_compares_files_not_only_names(tmp_path: Path) -> None:
    source = picture(tmp_path / "a.png")
    os.link(source, tmp_path / "b.png")
    with pytest.raises(Exception, match="a hard link"):
        refuse_clashes([Written("-o", tmp_path / "b.png")], [("the image", source)])
    # A new file, or another existing one, is no clash.
    picture(tmp_path / "c.png")
    outputs = [Written("-o", tmp_path / "new.png"), Written("-o", tmp_path / "c.png")]
    refuse_clashes(outputs, [("the image", source)])
