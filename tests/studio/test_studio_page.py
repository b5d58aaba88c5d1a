"""The studio driven as a user drives it: in Debian's chromium, through Playwright."""

from __future__ import annotations

import base64
import io
import json
import subprocess
import sys
from pathlib import Path
from typing import Any
from urllib.parse import urljoin

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image, ImageFilter, ImageOps
from playwright.sync_api import Page
from studio_helpers import READY, Studio

IMAGES = ("bias", "trigger-1", "target-1", "preview-1")
SHORT = {"bias_seconds": 1, "trigger_seconds": 1}  # 60 frames at 30 fps: quick to export


def sources(page: Page) -> dict[str, str]:
    # data-url: the image's address (its src may be the same PNG inline, as a data URI)
    url = "document.getElementById(id).dataset.url"
    found: dict[str, str] = page.evaluate(
        f"Object.fromEntries({list(IMAGES)}.map((id) => [id, {url}]))"
    )
    return found


def fetched_image(page: Page, url: str) -> np.ndarray[Any, Any]:
    """An image the page shows, fetched with the page's own cookie."""
    response = page.request.get(urljoin(page.url, url))
    assert response.ok
    return np.asarray(Image.open(io.BytesIO(response.body())).convert("RGB"))


def tesseract_reads(image: np.ndarray[Any, Any]) -> str:
    """What Debian's tesseract reads in an image: blurred and shrunk by 4, which leaves the
    word and takes away the cells' pattern, as a viewer's eye does."""
    grey = Image.fromarray(image).convert("L").filter(ImageFilter.GaussianBlur(6))
    small = ImageOps.autocontrast(grey.resize((grey.width // 4, grey.height // 4)), cutoff=1)
    buffer = io.BytesIO()
    small.save(buffer, format="PNG")
    done = subprocess.run(
        ["tesseract", "stdin", "stdout", "--psm", "7"],
        input=buffer.getvalue(),
        capture_output=True,
        check=True,
    )
    return done.stdout.decode().strip()


def settle(page: Page) -> None:
    page.wait_for_function(READY)


def test_typing_a_word_updates_every_image_and_the_preview_reads_as_the_word(page: Page) -> None:
    before = sources(page)
    page.fill("#text", "")
    page.locator("#text").press_sequentially("light", delay=20)  # a key at a time, as typed
    page.wait_for_function("afterimageStudio.settings.targets[0].text === 'light'")
    settle(page)
    page.wait_for_function(
        f"{json.dumps(before['preview-1'])} !== document.getElementById('preview-1').dataset.url"
    )
    after = sources(page)
    assert page.evaluate("afterimageStudio.state") == "ready"
    assert all(after[name] != before[name] for name in IMAGES), (before, after)
    assert page.evaluate("afterimageStudio.error") is None
    assert page.evaluate("afterimageStudio.last_update_ms") > 0
    preview = fetched_image(page, after["preview-1"])
    assert preview.shape == (600, 800, 3)
    assert tesseract_reads(preview) == "light"
    target = fetched_image(page, after["target-1"])
    assert set(np.unique(target)) == {0, 255}  # f6's two levels, as render --stills draws them
    audit = page.evaluate("afterimageStudio.audit")
    assert audit["targets"][0]["target"] == "text 'light'"


def test_an_exported_mp4_decodes_with_ffprobe_to_the_planned_frame_count(
    page: Page, studio: Studio
) -> None:
    settings = {"title": "t", "targets": [{"text": "hi"}], "rules": "f3", "seed": 4, **SHORT}
    page.evaluate(f"afterimageStudio.set({json.dumps(settings)})")
    assert page.evaluate("afterimageStudio.state") == "ready"
    name = page.evaluate("afterimageStudio.export('mp4')")
    assert name == "hi-f3-seed4.mp4"
    probed = subprocess.run(
        [
            *("/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0"),
            *("-show_entries", "stream=nb_read_frames,width,height", "-of", "json"),
            str(studio.out / name),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    stream = json.loads(probed.stdout)["streams"][0]
    assert (stream["width"], stream["height"]) == (800, 600)
    assert int(stream["nb_read_frames"]) == 60  # (1 s + 1 s) x 30 fps, as planned
    assert "60 frames" in page.inner_text("#notes")
    link = page.locator("#exports a").first
    assert link.inner_text() == name
    with page.expect_download() as download:
        link.click()
    assert Path(download.value.path()).read_bytes() == (studio.out / name).read_bytes()


def test_a_too_wide_word_shows_the_command_lines_message_and_the_server_goes_on(
    page: Page, tmp_path: Path
) -> None:
    good = sources(page)
    word = "helloworldlongword"
    page.fill("#text", word)
    page.wait_for_function("afterimageStudio.state === 'error'")
    said = subprocess.run(
        [
            sys.executable,
            "-m",
            "afterimage_video",
            "render",
            "--text",
            word,
            "-o",
            str(tmp_path / "x.mp4"),
        ],
        capture_output=True,
        text=True,
    )
    assert said.returncode == 2
    message = the_error_line(said.stderr).removeprefix("afterimage-video: error: ")
    assert page.evaluate("afterimageStudio.error") == message
    beside = page.locator('[data-problem-for="target-1"]')
    assert beside.inner_text() == message  # beside the word's input
    assert sources(page) == good  # the last good images stay
    page.fill("#text", "ok")
    page.wait_for_function("afterimageStudio.state === 'ready'")
    assert sources(page)["target-1"] != good["target-1"]


def test_settings_live_in_the_fragment_with_undo_and_redo(page: Page, studio: Studio) -> None:
    page.fill("#seed", "11")
    page.wait_for_function("afterimageStudio.settings.seed === 11")
    settle(page)
    page.fill("#seed", "12")
    page.wait_for_function("afterimageStudio.settings.seed === 12")
    settle(page)
    page.locator("body").press("Control+z")
    page.wait_for_function("afterimageStudio.settings.seed === 11")
    page.locator("body").press("Control+Shift+z")
    page.wait_for_function("afterimageStudio.settings.seed === 12")
    settle(page)
    address = page.url
    assert "#" in address
    page.goto("about:blank")
    page.goto(address)  # a reload, or the link shared
    page.wait_for_function(READY)
    assert page.evaluate("afterimageStudio.settings.seed") == 12
    assert page.input_value("#seed") == "12"


def test_play_runs_the_players_engine_full_window_with_its_log(page: Page) -> None:
    settings = {"title": "t", "targets": [{"text": "hi"}], "rules": "f6"}
    settings |= {"bias_seconds": 0.5, "trigger_seconds": 0.5}
    page.evaluate(f"afterimageStudio.set({json.dumps(settings)})")
    run = page.evaluate("afterimageStudio.play()")
    shown = [entry["image"] for entry in run["log"]]
    assert shown == ["bias", "trigger-1"]
    assert not run["stopped"]
    frame = page.frame_locator("#player-frame")
    assert frame.locator("body").get_attribute("data-state") == "done"
    scripts = page.evaluate(
        "[...document.getElementById('player-frame').contentDocument.scripts]"
        ".map((script) => script.textContent.trim())"
    )
    engine = Path(__file__).parents[2] / "afterimage_video" / "web" / "engine.js"
    assert engine.read_text().strip() in scripts  # the one engine, inlined
    assert page.locator("#player-overlay").is_hidden()
    log_link = page.locator("#exports a", has_text="the play's log")
    with page.expect_download() as download:
        log_link.click()
    log = json.loads(Path(download.value.path()).read_text())
    assert log["page"] == "player" and [e["image"] for e in log["runs"][0]["log"]] == shown


def test_a_font_and_a_custom_rule_set_go_through_the_page(page: Page) -> None:
    page.set_input_files("#font", "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
    page.wait_for_function("(afterimageStudio.settings.targets[0].font || '').startsWith('files/')")
    settle(page)
    font = page.evaluate("afterimageStudio.settings.targets[0].font")
    assert font.startswith("files/DejaVuSans-") and font.endswith(".ttf")
    page.click("#custom-rules summary")
    page.fill("#pairs tbody tr:first-child td:first-child input", "2")
    page.click("#use-rules")
    problem = page.locator('[data-problem-for="custom-rules"]')
    problem.wait_for()
    assert "outside [0, 1]" in problem.inner_text()
    page.fill("#pairs tbody tr:first-child td:first-child input", "1")
    page.fill("#rules-name", "mine")
    page.click("#use-rules")
    page.wait_for_function("(afterimageStudio.settings.rules || '').startsWith('files/mine-')")
    settle(page)
    assert page.evaluate("afterimageStudio.state") == "ready"
    assert "naive model" in page.inner_text("#rules-report")


def test_an_exported_preset_opens_again_with_every_setting(page: Page, studio: Studio) -> None:
    settings = {
        "title": "every key",
        "targets": [{"text": "ab", "level": 2, "offset": [2, 1]}, {"pattern": "stripes"}],
        "rules": "f2",
        "seed": 5,
        "size": "640x480",
        "square": 20,
        "blur": 11,
        "fps": 25,
        "bias_seconds": 3,
        "trigger_seconds": [1, 2],
        "order": "normal",
    }
    page.evaluate(f"afterimageStudio.set({json.dumps(settings)})")
    assert page.evaluate("afterimageStudio.error") is None
    name = page.evaluate("afterimageStudio.export('preset')")
    page.evaluate("afterimageStudio.set({title: 't', targets: [{text: 'x'}]})")
    page.set_input_files("#open-preset", str(studio.out / name))
    page.wait_for_function("afterimageStudio.settings.title === 'every key'")
    settle(page)
    assert page.evaluate("afterimageStudio.settings") == settings
    assert page.input_value("#size") == "640x480" and page.input_value("#order") == "normal"


@pytest.mark.slow
def test_the_colour_fields_turn_colour_on_and_show_a_presets_colour(page: Page) -> None:
    small = {"title": "t", "targets": [{"text": "hi"}], "seed": 1, "size": "400x300"}
    page.evaluate(f"afterimageStudio.set({json.dumps(small | {'rules': 'f6'})})")
    page.select_option("#channels", "rgb")
    page.fill("#text-colour", "cyan")
    page.fill("#background-colour", "white")
    page.fill("#channel-rules", "f6,f2,f6")
    page.wait_for_function("afterimageStudio.settings.rules === 'f6,f2,f6'")
    settle(page)
    assert page.evaluate("afterimageStudio.error") is None
    settings = page.evaluate("afterimageStudio.settings")
    assert (settings["channels"], settings["text_colour"]) == ("rgb", "cyan")
    assert settings["background_colour"] == "white"
    target = fetched_image(page, sources(page)["target-1"])
    # In the target colours: the word cyan (red at a1; green and blue at their top level,
    # as white's), on white.
    colours = {tuple(c) for c in np.unique(target.reshape(-1, 3), axis=0).tolist()}
    assert colours == {(0, 255, 255), (255, 255, 255)}
    assert "in red" in page.inner_text("#audit")
    preset = small | {"rules": ["f6", "f3", "f6"], "channels": "lms"}
    page.evaluate(f"afterimageStudio.set({json.dumps(preset)})")
    assert page.evaluate("afterimageStudio.error") is None
    assert page.input_value("#channel-rules") == "f6,f3,f6"
    assert page.input_value("#channels") == "lms" and page.input_value("#rules") == "f6"


def test_chromium_shows_every_image_with_the_greys_of_the_render(page: Page) -> None:
    """The page's PNGs (grey, indexed or RGB) as Chromium decodes them, read back from a
    canvas: the very pixels of the images, no grey shifted by a decoder or a colour step."""
    settings = {"title": "t", "targets": [{"text": "hello"}], "rules": "f6", "seed": 11}
    page.evaluate(f"afterimageStudio.set({json.dumps(settings)})")
    read_back = """(id) => {
        const img = document.getElementById(id);
        const canvas = document.createElement("canvas");
        canvas.width = img.naturalWidth;
        canvas.height = img.naturalHeight;
        const context = canvas.getContext("2d");
        context.drawImage(img, 0, 0);
        const bytes = context.getImageData(0, 0, canvas.width, canvas.height).data;
        let text = "";  // as base64: a list of millions of numbers is slow to pass back
        for (let start = 0; start < bytes.length; start += 0x8000)
            text += String.fromCharCode(...bytes.subarray(start, start + 0x8000));
        return btoa(text);
    }"""
    from afterimage_video.api.sequence import Sequence

    seq = Sequence(settings, Path("."))
    expected = {"bias": seq.bias, "trigger-1": seq.triggers[0], "target-1": seq.targets[0]}
    expected["preview-1"] = seq.previews[0]
    for name, image in expected.items():
        rgba = np.frombuffer(base64.b64decode(page.evaluate(read_back, name)), dtype=np.uint8)
        shown = rgba.reshape(image.shape[0], image.shape[1], 4)
        assert np.array_equal(shown[..., :3], image), name
        assert (shown[..., 3] == 255).all(), name


def command(*argv: str) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "afterimage_video", *argv], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr


def downloaded(page: Page, name: str) -> bytes:
    """The file the export's link offers, downloaded as a user downloads it."""
    link = page.locator("#exports a", has_text=name)
    assert link.get_attribute("download") == name
    with page.expect_download() as download:
        link.click()
    return Path(download.value.path()).read_bytes()


@pytest.mark.slow  # two subprocesses and a second page: about 6 s
def test_the_gltf_scene_and_the_xr_page_export_as_render_and_xr_write_them(
    page: Page, studio: Studio, tmp_path: Path
) -> None:
    # A long bias: the xr page's bias stays up while its pixels are read.
    settings = {"title": "t", "targets": [{"text": "hi"}], "rules": "f6", "seed": 21}
    settings |= {"size": "400x300", "bias_seconds": 60, "trigger_seconds": 1}
    page.evaluate(f"afterimageStudio.set({json.dumps(settings)})")
    assert page.evaluate("afterimageStudio.state") == "ready"
    page.click("#export-glb")  # as a user asks for it
    link = page.locator("#exports a", has_text="hi-f6-seed21.glb")
    link.wait_for(timeout=60000)
    assert page.evaluate("afterimageStudio.export('xr')") == "hi-f6-seed21-xr.html"
    assert page.evaluate("afterimageStudio.export('player')") == "hi-f6-seed21.html"
    preset = studio.out / page.evaluate("afterimageStudio.export('preset')")
    glb, xr = studio.out / "hi-f6-seed21.glb", studio.out / "hi-f6-seed21-xr.html"
    assert downloaded(page, glb.name) == glb.read_bytes()
    assert downloaded(page, xr.name) == xr.read_bytes()
    command("render", str(preset), "-o", str(tmp_path / "render.glb"))
    assert glb.read_bytes() == (tmp_path / "render.glb").read_bytes()  # to the byte
    command("xr", str(preset), "-o", str(tmp_path / "xr.html"))
    assert xr.read_text() == (tmp_path / "xr.html").read_text()
    player = (studio.out / "hi-f6-seed21.html").read_text()
    assert "xr-canvas" in xr.read_text() and "xr-canvas" not in player  # two pages, both kept

    # Opened in Chromium under its own Content-Security-Policy, without a headset: it says
    # so, and plays as the player does, the bias's pixels on screen.
    from pages_helpers import canvas_pixels, wait_onset

    context = page.context.browser.new_context(viewport={"width": 600, "height": 400})
    try:
        opened = context.new_page()
        errors: list[str] = []
        opened.on("pageerror", lambda error: errors.append(str(error)))
        opened.goto(xr.as_uri())
        opened.wait_for_selector("body[data-xr-state=unsupported]", state="attached")
        opened.wait_for_selector("body[data-state=ready]", state="attached")
        assert "No VR here" in opened.inner_text("#xr-status")
        opened.keyboard.press("Space")
        wait_onset(opened, "bias")
        from afterimage_video.api.sequence import Sequence

        assert np.array_equal(canvas_pixels(opened), Sequence(settings, Path(".")).bias)
        assert errors == []
    finally:
        context.close()


def diagram_figures(page: Page) -> list[tuple[str, str]]:
    """(id, caption) of each diagram shown, in order."""
    found = page.evaluate(
        "[...document.querySelectorAll('#diagrams img')].map((img) =>"
        " [img.id, img.closest('figure')?.querySelector('figcaption')?.textContent ?? ''])"
    )
    return [(id_, caption) for id_, caption in found]


@pytest.mark.slow
def test_in_colour_each_channels_rule_set_shows_its_diagram(page: Page) -> None:
    from afterimage_video.rules.diagrams import diagram, scene_png
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS

    def shown(id_: str) -> np.ndarray[Any, Any]:
        return fetched_image(page, page.get_attribute(f"#{id_}", "src") or "")

    def drawn(name: str) -> np.ndarray[Any, Any]:
        return scene_png(diagram(BUILTIN_RULE_SETS[name]), 1.0)

    small = {"title": "t", "targets": [{"text": "hi"}], "seed": 1, "size": "400x300"}
    page.evaluate(f"afterimageStudio.set({json.dumps(small | {'rules': 'f3'})})")
    assert diagram_figures(page) == [("diagram", "")]  # grey: the one, as before
    assert np.array_equal(shown("diagram"), drawn("f3"))
    page.evaluate(
        f"afterimageStudio.set({json.dumps(small | {'rules': 'f6,f2,f3', 'channels': 'rgb'})})"
    )
    assert page.evaluate("afterimageStudio.error") is None
    assert diagram_figures(page) == [
        ("diagram-1", "red"),
        ("diagram-2", "green"),
        ("diagram-3", "blue"),
    ]
    for id_, name in (("diagram-1", "f6"), ("diagram-2", "f2"), ("diagram-3", "f3")):
        assert np.array_equal(shown(id_), drawn(name)), id_
    page.fill("#channel-rules", "f6,f2,f6")  # one rule set in two channels: one diagram
    page.wait_for_function("afterimageStudio.settings.rules === 'f6,f2,f6'")
    settle(page)
    assert diagram_figures(page) == [("diagram-1", "red and blue"), ("diagram-2", "green")]
    assert np.array_equal(shown("diagram-2"), drawn("f2"))
    page.evaluate(f"afterimageStudio.set({json.dumps(small | {'rules': 'f6', 'channels': 'lms'})})")
    assert diagram_figures(page) == [("diagram-1", "L, M and S")]
    page.evaluate(f"afterimageStudio.set({json.dumps(small | {'rules': 'f6'})})")
    assert diagram_figures(page) == [("diagram", "")]
    assert np.array_equal(shown("diagram"), drawn("f6"))


@pytest.mark.slow
def test_a_patterns_colours_field_draws_the_pattern_in_those_colours(page: Page) -> None:
    small = {"title": "t", "targets": [{"pattern": "checkerboard"}], "seed": 1, "size": "400x300"}
    page.evaluate(f"afterimageStudio.set({json.dumps(small | {'channels': 'rgb'})})")
    settle(page)
    page.fill("#colours", "red/#00ffff")
    page.wait_for_function("(afterimageStudio.settings.targets[0].colours || []).length === 2")
    settle(page)
    assert page.evaluate("afterimageStudio.error") is None
    assert page.evaluate("afterimageStudio.settings.targets[0]") == {
        "pattern": "checkerboard",
        "colours": ["red", "#00ffff"],
    }
    target = fetched_image(page, sources(page)["target-1"])
    # The crosshair's cell (below and right of the centre) is the first colour, red.
    assert target[150 + 12, 200 + 12].tolist() == [255, 0, 0]
    assert target[150 + 12, 200 - 12].tolist() == [0, 255, 255]
    colours = {tuple(c) for c in np.unique(target.reshape(-1, 3), axis=0).tolist()}
    assert colours == {(255, 0, 0), (0, 255, 255)}
    assert page.input_value("#colours") == "red/#00ffff"
