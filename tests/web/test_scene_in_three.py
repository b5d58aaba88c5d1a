"""three.js (npm, locked) loads the GLB in Debian's Chromium, WebGL on SwiftShader: from the
viewer's place it shows the bias facing the camera, every pixel the still's, and, switched by
the segments of the root's extras as an engine without KHR_node_visibility would, the trigger
where the timeline shows it."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from playwright.sync_api import Browser

from afterimage_video.cli.main import main

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "tests" / "web" / "three_scene.browser.mjs"
THREE = ROOT / "node_modules" / "three"


def three_page(folder: Path) -> Path:
    """three.js as npm ships it, resolved by an import map: the loader as its users import it,
    read from disk (the browser is allowed files: --allow-file-access-from-files)."""
    imports = {
        "three": (THREE / "build" / "three.module.js").as_uri(),
        "three/addons/": (THREE / "examples" / "jsm").as_uri() + "/",
    }
    page = folder / "three.html"
    page.write_text(
        '<!doctype html><html><body style="margin:0">'
        f'<script type="importmap">{json.dumps({"imports": imports})}</script>'
        f'<script type="module" src="{SCRIPT.as_uri()}"></script></body></html>'
    )
    return page


@pytest.fixture(scope="module")
def scene(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("three")
    args = ["--text", "hello", "--rules", "f6", "--seed", "4", "--stills", str(folder)]
    args += ["--bias-seconds", "2", "--trigger-seconds", "1", "-o", str(folder / "scene.glb")]
    assert main(["render", *args]) == 0
    return folder


def drawn(browser: Browser, scene: Path) -> dict:
    """What the page draws at 0 s and at 2.5 s (in the trigger)."""
    if not THREE.is_dir():
        pytest.fail("three.js comes from npm: npm ci (make test runs it)")
    glb = base64.b64encode((scene / "scene.glb").read_bytes()).decode("ascii")
    context = browser.new_context()
    try:
        page = context.new_page()
        page.add_init_script(f"window.sceneGlb = {json.dumps(glb)};")
        page.goto(three_page(scene).as_uri() + "?seconds=0,2.5")
        page.wait_for_function("window.result", timeout=30000)
        result: dict = page.evaluate("window.result")
    finally:
        context.close()
    assert "error" not in result, result.get("error")
    return result


def pixels(result: dict, drawing: dict) -> np.ndarray:
    rgba = np.frombuffer(base64.b64decode(drawing["pixels"]), dtype=np.uint8)
    # WebGL reads rows bottom first.
    return rgba.reshape(result["height"], result["width"], 4)[::-1, :, :3]


def still(folder: Path, name: str) -> np.ndarray:
    return np.asarray(Image.open(folder / f"{name}.png").convert("RGB"))


def test_three_js_draws_the_bias_facing_the_camera_and_the_extras_switch_to_the_trigger(
    gl_browser: Browser, scene: Path
) -> None:
    """One page load for both drawings (three.js takes seconds to start on SwiftShader)."""
    result = drawn(gl_browser, scene)
    at_start, in_trigger = result["drawn"]
    assert at_start["shown"] == ["bias"]  # KHR_node_visibility's initial flags, applied
    assert result["material"] == "MeshBasicMaterial"  # KHR_materials_unlit: no lighting
    bias = still(scene, "bias")
    assert (result["width"], result["height"]) == (bias.shape[1], bias.shape[0])
    # Seen from the front, not mirrored, unlit, unfiltered: the still, every pixel.
    assert np.array_equal(pixels(result, at_start), bias)

    manifest = json.loads((scene / "scene.json").read_text())
    segments = result["extras"]["segments"]
    assert [s["image"] for s in segments] == ["bias", "trigger-1"]
    assert segments[1]["first_frame"] == manifest["segments"][1]["first_frame"]
    assert in_trigger["shown"] == ["trigger-1"]
    assert np.array_equal(pixels(result, in_trigger), still(scene, "trigger-1"))
