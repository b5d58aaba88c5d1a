"""The Python API: a sequence's images are the pipeline's, its outputs render's, its errors the
command line's."""

from __future__ import annotations

import io
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import afterimage_video as av
from afterimage_video.api.document import preset_toml, sequence_document
from afterimage_video.perception.previews import previews
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
from afterimage_video.shapes.target import TextTarget

FONT = Path("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")


def cli(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "afterimage_video", *argv], capture_output=True, text=True
    )


def test_the_images_are_the_pipelines() -> None:
    seq = av.sequence(text="hello", rules="f3", seed=7)
    rendered = render(RenderSettings((TextTarget("hello"),), BUILTIN_RULE_SETS["f3"], seed=7))
    assert np.array_equal(seq.bias, rendered.bias_image)
    assert seq.bias.dtype == np.uint8 and seq.bias.shape == (600, 800, 3)
    assert np.array_equal(seq.triggers[0], rendered.trigger_images[0])
    assert np.array_equal(seq.targets[0], rendered.target_images[0])
    assert set(np.unique(seq.targets[0])) <= {0, 127, 128, 255}  # f3's three levels
    assert np.array_equal(seq.previews[0], previews(rendered, seq.seconds)[0])
    assert seq.frame_count == 750 and seq.seconds.bias == 20 and seq.seconds.triggers == (5,)
    assert seq.replace(seed=8).bias.tobytes() != seq.bias.tobytes()
    assert np.array_equal(seq.replace(seed=8).targets[0], seq.targets[0])


def test_the_outputs_are_renders_to_the_byte_and_frame(tmp_path: Path) -> None:
    font = tmp_path / "fonts" / "sans.ttf"
    font.parent.mkdir()
    font.write_bytes(FONT.read_bytes())
    seq = av.Sequence(
        {"targets": [{"text": "Hi", "font": "fonts/sans.ttf"}], "rules": "f6", "seed": 3}
        | {"bias_seconds": 1, "trigger_seconds": 1},
        tmp_path,
    )
    seq.save(tmp_path / "hi.toml")
    seq.save_stills(tmp_path / "api")
    assert seq.save(tmp_path / "api.mp4") == ()
    preset = tomllib.loads((tmp_path / "hi.toml").read_text())
    assert preset["targets"] == [{"text": "Hi", "font": "fonts/sans.ttf"}]
    done = cli("render", str(tmp_path / "hi.toml"), "--stills", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    names = sorted(path.name for path in (tmp_path / "cli").iterdir())
    assert names == ["bias.png", "target-1.png", "trigger-1.png"]
    for name in names:
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    manifest = json.loads((tmp_path / "api.json").read_text())
    assert manifest["frame_count"] == seq.frame_count == 60


def test_the_player_page_and_the_notebook_views(tmp_path: Path) -> None:
    seq = av.sequence(text="hello", rules="f6", seed=1, title="my <hello>")
    seq.player(tmp_path / "show.html")
    page = (tmp_path / "show.html").read_text()
    engine = (Path(av.__file__).parent / "web" / "engine.js").read_text()
    assert engine.strip() in page and "my \\u003chello>" in page
    sheet = Image.open(io.BytesIO(seq._repr_png_()))
    assert sheet.size == Image.fromarray(seq.contact_sheet()).size and sheet.width > 800
    assert seq._repr_html_().startswith('<figure><img alt="my &lt;hello&gt;"')
    frame = seq.show()._repr_html_()
    assert frame.startswith("<iframe srcdoc=") and "AfterimageEngine" in frame
    assert "<script" not in frame  # the page is inside the attribute, escaped


def test_bad_input_gets_the_command_lines_message() -> None:
    with pytest.raises(av.AfterimageError) as seed:
        av.sequence(text="hello", seed=-1)
    assert str(seed.value).startswith("sequence(): key 'seed': seed -1 is outside 0..")
    with pytest.raises(av.AfterimageError, match="unknown argument 'colour'"):
        av.sequence(text="hello", colour="red")
    too_wide = av.sequence(text="helloworldlongword")
    with pytest.raises(av.FitError, match="needs 83 x 13 cells"):
        too_wide.bias  # noqa: B018 - rendering is what fails


def test_the_document_is_a_preset_toml_reads_back() -> None:
    document = sequence_document(
        {"text": ["a", "b"], "font": FONT, "size": (640, 480), "trigger_seconds": (1.5, 5)}
        | {"title": 'quote " and \x7f', "targets": [{"grid": "g.txt", "legend": {"#": 2}}]}
    )
    assert document["targets"][0] == {"grid": "g.txt", "legend": {"#": 2}}
    assert document["targets"][1] == {"text": "a", "font": str(FONT)}
    text = preset_toml(document)
    assert tomllib.loads(text) == document
    assert "size = [640, 480]\n" in text and '{ grid = "g.txt", legend = { "#" = 2 } }' in text


def test_a_packaged_preset_loads_as_render_reads_it(tmp_path: Path) -> None:
    seq = av.load_sequence("video-example-2-f1-symbol-pattern")
    assert seq.settings["rules"] == "f1" and seq.title.startswith("Video Example II")
    seq.save_stills(tmp_path / "api")
    done = cli("render", "video-example-2-f1-symbol-pattern", "--stills", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    for still in (tmp_path / "cli").iterdir():
        assert (tmp_path / "api" / still.name).read_bytes() == still.read_bytes()


def test_a_colour_sequence_is_the_colour_presets_and_is_predicted_channel_by_channel() -> None:
    from afterimage_video.perception.colour import ColourAudit, colour_previews

    preset = av.load_sequence("colour-red-word-seen-in-cyan")
    seq = av.sequence(
        text="hello", rules="f6", seed=26, channels="rgb", text_colour="cyan"
    ).replace(background_colour="white")
    assert seq.colour and not av.sequence(text="hello").colour
    assert np.array_equal(seq.bias, preset.bias)
    assert not np.array_equal(seq.bias[..., 0], seq.bias[..., 1])  # the channels' own choices
    rendered = render(seq.render_settings)
    assert np.array_equal(seq.previews[0], colour_previews(rendered, seq.seconds)[0])
    # The word is in the red channel alone: the afterimage's red is darker inside it.
    inside = seq.targets[0][..., 0] < 128
    red, green = (seq.previews[0][..., c].astype(float) for c in (0, 1))
    assert red[inside].mean() < red[~inside].mean() - 20
    assert abs(green[inside].mean() - green[~inside].mean()) < 5
    audit = seq.audit(ocr=False)
    assert isinstance(audit, ColourAudit) and audit.exclusive
    assert tomllib.loads(seq.preset_text()) | {"title": ""} == {
        "title": "",
        "targets": [{"text": "hello"}],
        "rules": "f6",
        "channels": "rgb",
        "text_colour": "cyan",
        "background_colour": "white",
        "seed": 26,
    }
    with pytest.raises(av.InputError, match="percepts: the grey model's"):
        _ = seq.percepts
    with pytest.raises(av.InputError, match="'purple-ish' is not a CSS colour"):
        _ = av.sequence(text="hello", text_colour="purple-ish").bias
