"""The xr page: in a plain browser the player; in a headset emulated by IWER (npm iwer,
locked, its own build) in Debian's Chromium, a WebXR session whose onsets fall on their
planned XR frames and whose quad holds the visual angle, centred, as the head turns. The
three.js it inlines is the locked npm package's, built again here to the same bytes."""

from __future__ import annotations

import io
import json
import math
import subprocess
from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from pagedata import page_data
from pages_helpers import OpenPage, canvas_pixels, wait_onset
from PIL import Image
from playlists import write_playlist
from playwright.sync_api import Browser, Page

from afterimage_video.cli.main import main
from afterimage_video.output.timing.timeline import frame_at

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
VENDORED = ROOT / "afterimage_video" / "web" / "vendor" / "three.min.js"
IWER = ROOT / "node_modules" / "iwer" / "build" / "iwer.min.js"
CLOCK = ROOT / "tests" / "web" / "xr_clock.browser.js"
WORD = ["--text", "hello", "--rules", "f6", "--seed", "1"]
SHORT = ["--bias-seconds", "0.3", "--trigger-seconds", "0.15", "--card-seconds", "0.1"]
SHORT += ["--rest-seconds", "0.1", "--loop", "2"]
SECONDS = [0.1, 0.3, 0.15, 0.1] * 2
HZ = 90  # IWER's Meta Quest 3 runs at 90 Hz; the test clock gives it exactly that
# The emulated headset sees through a narrow field of view here, so that the quad covers
# hundreds of pixels and one pixel is a quarter of the 0.5 % the angle must keep.
FOVY = 0.4


def paper_degrees(pixels: int) -> float:
    return math.degrees(2 * math.atan(pixels / 98 * 2.54 / 2 / 60))


@pytest.fixture(scope="module")
def xr_page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("xr") / "show.html"
    assert main(["xr", *WORD, *SHORT, "-o", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def long_page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("xr") / "long.html"
    assert main(["xr", *WORD, "--bias-seconds", "60", "-o", str(out)]) == 0
    return out


@pytest.fixture
def headset(gl_browser: Browser) -> Iterator[OpenPage]:
    """headset(path, size) -> a page with IWER's Meta Quest 3 installed over Chromium's own
    WebXR before the page's scripts run, its frames on the test clock."""
    if not IWER.is_file():
        pytest.fail("IWER comes from npm: npm ci (make test runs it)")
    contexts = []

    def open_(path: Path, size: tuple[int, int] = (1000, 760)) -> Page:
        context = gl_browser.new_context(
            bypass_csp=True, viewport={"width": size[0], "height": size[1]}, accept_downloads=True
        )
        contexts.append(context)
        page = context.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.errors = errors  # type: ignore[attr-defined]
        page.add_init_script(path=str(CLOCK))
        page.add_init_script(path=str(IWER))
        page.add_init_script(
            "window.headset = new IWER.XRDevice(IWER.metaQuest3);"
            " window.headset.installRuntime({ forceInstall: true });"
        )
        page.goto(f"{path.as_uri()}?period={1000 / HZ!r}")
        return page

    yield open_
    for context in contexts:
        context.close()


def wait_xr(page: Page, state: str) -> None:
    page.wait_for_function(f"afterimage.xr.state === {state!r}", timeout=30000)


def enter_vr(page: Page) -> None:
    wait_xr(page, "idle")
    assert page.is_visible("#enter-vr")
    page.click("#enter-vr")
    wait_xr(page, "ready")


def press(page: Page, button: str) -> None:
    """A press and release of the emulated right controller's trigger or squeeze (grip):
    the session's select or squeeze event."""
    for value in (1, 0):
        page.evaluate(
            f"headset.controllers.right.updateButtonValue({button!r}, {value});"
            " window.pressedAt = testClock.frames"
        )
        page.wait_for_function("testClock.frames > window.pressedAt + 2")


def test_the_vendored_three_js_is_the_locked_npm_package_built_again(tmp_path: Path) -> None:
    built = tmp_path / "three.min.js"
    subprocess.run([str(ROOT / "tools" / "vendor-three"), str(built)], check=True, timeout=60)
    assert built.read_bytes() == VENDORED.read_bytes()
    locked = json.loads((ROOT / "package-lock.json").read_text())["packages"]
    version = locked["node_modules/three"]["version"]
    assert json.loads((ROOT / "package.json").read_text())["devDependencies"]["three"] == version
    assert "SPDX-License-Identifier: MIT" in VENDORED.read_text()


def test_without_a_headset_the_page_is_the_player(
    open_page: OpenPage, long_page: Path, tmp_path: Path
) -> None:
    """Chromium's own WebXR finds no headset: the page says so, offers no Enter VR, and plays
    in the window as the player does, the stills' pixels on screen, under its own
    Content-Security-Policy, fetching nothing."""
    assert main(["render", *WORD, "--stills", str(tmp_path)]) == 0
    page = open_page(long_page, csp=True)
    page.wait_for_selector("body[data-xr-state=unsupported]", state="attached")
    page.wait_for_selector("body[data-state=ready]", state="attached")
    assert page.is_hidden("#enter-vr")
    assert "No VR here" in page.inner_text("#xr-status")
    page.keyboard.press("Space")
    wait_onset(page, "bias")  # up for 60 s
    bias = np.asarray(Image.open(tmp_path / "bias.png").convert("RGB"))
    assert np.array_equal(canvas_pixels(page), bias)
    page.keyboard.press("Escape")
    page.wait_for_selector("body[data-state=stopped]", state="attached")
    fetched = [url for url in page.requests_made if not url.startswith("data:")]
    assert fetched == [long_page.as_uri()]
    assert page.errors == []


def planned_first_frames(seconds: list[float], hz: int) -> list[int]:
    """The videos' rule at the headset's rate: segment k on frame round(S_k x Hz)."""
    starts, elapsed = [], Fraction(0)
    for duration in seconds:
        starts.append(frame_at(elapsed, Fraction(hz)))
        elapsed += Fraction(repr(duration))
    return starts


def test_in_a_headset_the_onsets_fall_on_their_planned_xr_frames(
    headset: OpenPage, xr_page: Path
) -> None:
    page = headset(xr_page, size=(480, 360))
    enter_vr(page)
    refresh = page.evaluate("afterimage.xr.refresh")
    assert refresh["period_ms"] == pytest.approx(1000 / HZ)  # measured on the session's frames
    assert refresh["device_rate_hz"] == HZ  # and what the session says of itself
    assert "90.00 Hz" in page.inner_text("#xr-status")
    press(page, "trigger")
    wait_xr(page, "done")
    log = page.evaluate("afterimage.xr.log")
    assert [entry["image"] for entry in log] == ["card", "bias", "trigger-1", "rest"] * 2
    planned = planned_first_frames(SECONDS, HZ)
    assert [entry["planned_frame"] for entry in log] == planned
    assert [entry["frame"] for entry in log] == planned
    assert [entry["missed"] for entry in log] == [0] * 8
    start = log[0]["onset_ms"]
    for entry in log:  # each drawn in the XR frame of its number, 1/90 s apart
        assert entry["onset_ms"] - start == pytest.approx(entry["frame"] * 1000 / HZ)
    # The controller and the keys went to the session: the 2D player never played.
    assert page.evaluate("afterimage.runs.length") == 0

    # The device misses a frame some 40 frames into the next run: the log says so on the
    # image up then, and the run keeps its plan: every later image goes up on its planned
    # frame, but one due in the missed frame itself, which goes up in the next.
    xr_frames = page.evaluate("testClock.frames")
    page.evaluate(f"testClock.skipAt.add({xr_frames + 40})")
    page.keyboard.press("r")
    wait_xr(page, "done")
    again = page.evaluate("afterimage.xr.log")
    missed = [entry["missed"] for entry in again]
    assert sum(missed) == 1
    late = missed.index(1) + 1  # the entry after the miss may be one frame late
    assert 20 <= again[late]["planned_frame"] <= 70
    for k, entry in enumerate(again):
        assert entry["frame"] - entry["planned_frame"] in ((0, 1) if k == late else (0,))
        assert entry["missed_frames"] == ([] if missed[k] == 0 else entry["missed_frames"])
    document = page.evaluate("afterimage.logDocument()")
    assert document["page"] == "xr" and len(document["xr"]["runs"]) == 2
    assert document["xr"]["refresh"]["device_rate_hz"] == HZ
    assert page.errors == []


def test_in_a_headset_a_playlists_items_play_in_turn_on_their_planned_xr_frames(
    headset: OpenPage, tmp_path: Path
) -> None:
    out = tmp_path / "show.html"
    show = write_playlist(tmp_path, seconds=("0.3", "0.15", "0.1", "0.1"))
    assert main(["xr", "--playlist", str(show), "-o", str(out)]) == 0
    segments = page_data(out)["segments"]
    page = headset(out, size=(480, 360))
    enter_vr(page)
    press(page, "trigger")
    wait_xr(page, "done")
    log = page.evaluate("afterimage.xr.log")
    assert [entry["image"] for entry in log] == [s["image"] for s in segments]
    assert [entry["image"] for entry in log][5:7] == ["item-1/rest", "item-2/card"]
    planned = planned_first_frames([s["seconds"] for s in segments], HZ)
    assert [entry["planned_frame"] for entry in log] == planned
    assert [entry["frame"] for entry in log] == planned
    assert page.errors == []


def rotation(quaternion: list[float]) -> np.ndarray:
    """The rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = quaternion
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def in_head_space(views: dict) -> np.ndarray:
    """The quad's corners as the head sees them: the reference space's points moved into the
    viewer's frame (the inverse of its pose)."""
    turn = rotation(views["orientation"])
    corners = np.array(views["corners"]) - np.array(views["position"])
    return corners @ turn  # each row times R: R^T applied to each point


def angles(corners: np.ndarray) -> tuple[float, float, float]:
    """The width's and height's visual angles, and how far the centre is off the line of
    sight (-Z), in degrees."""
    left, right = corners[:, 0].min(), corners[:, 0].max()
    bottom, top = corners[:, 1].min(), corners[:, 1].max()
    depth = -corners[:, 2].mean()
    width = math.degrees(math.atan2(right, depth) - math.atan2(left, depth))
    height = math.degrees(math.atan2(top, depth) - math.atan2(bottom, depth))
    centre = corners.mean(axis=0)
    off = math.degrees(math.acos(-centre[2] / np.linalg.norm(centre)))
    return width, height, off


def on_screen(page: Page, surround: tuple[int, int, int]) -> tuple[float, float, float, float]:
    """The quad's visual angles as the emulated headset shows it, from the span of the
    pixels that are not the surround, through IWER's projection (one view, vertical field
    FOVY), and the span's centre off the canvas's, in pixels (x right, y up)."""
    shot = np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB")).astype(int)
    box = page.evaluate(
        "(() => { const r = document.getElementById('xr-canvas').getBoundingClientRect();"
        " return [r.left, r.top, r.width, r.height]; })()"
    )
    left, top, width, height = (round(v) for v in box)
    canvas = shot[top : top + height, left : left + width]
    differs = np.abs(canvas - np.array(surround)).max(axis=2) > 12
    columns = np.flatnonzero(differs.any(axis=0))
    rows = np.flatnonzero(differs.any(axis=1))
    focal = (height / 2) / math.tan(FOVY / 2)

    def degrees(span: int) -> float:
        return math.degrees(2 * math.atan(span / 2 / focal))

    x_off = (columns[0] + columns[-1]) / 2 - (width - 1) / 2
    y_off = (height - 1) / 2 - (rows[0] + rows[-1]) / 2
    return degrees(columns[-1] - columns[0] + 1), degrees(rows[-1] - rows[0] + 1), x_off, y_off


def expected_offset(views: dict, height: int) -> tuple[float, float]:
    """Where the quad's centre lands on the screen: stereo off, IWER draws its first view, the
    left eye's, on the whole canvas, and the eye is set off from the head's centre, which the
    quad is centred on (at 1 m)."""
    turn = rotation(views["orientation"])
    eye = (np.array(views["eyes"][0]) - np.array(views["position"])) @ turn
    focal = (height / 2) / math.tan(FOVY / 2)
    return -focal * eye[0] / 1.0, -focal * eye[1] / 1.0


# Head poses and moves from where it started: straight ahead, turned, looking down and
# tilted while moved.
POSES = [
    ([0, 0, 0, 1], [0, 0, 0]),
    ([0, math.sin(math.radians(35) / 2), 0, math.cos(math.radians(35) / 2)], [0, 0, 0]),
    ([-0.17, 0.2, 0.12, 0.956], [0.3, 1.6, -0.4]),
]


def test_in_a_headset_the_quad_holds_the_visual_angle_as_the_head_turns(
    headset: OpenPage, long_page: Path
) -> None:
    page = headset(long_page, size=(640, 480))
    page.evaluate(f"headset.stereoEnabled = false; headset.fovy = {FOVY}")
    enter_vr(page)
    page.keyboard.press("Space")
    page.wait_for_function("afterimage.xr.log.length === 1")
    grey = page_data(long_page)["surround"]  # "#rrggbb"
    surround = (int(grey[1:3], 16), int(grey[3:5], 16), int(grey[5:7], 16))
    home = page.evaluate("[headset.position.x, headset.position.y, headset.position.z]")
    first = None
    for quaternion, offset in POSES:
        norm = math.sqrt(sum(q * q for q in quaternion))
        unit = [q / norm for q in quaternion]
        moved = [h + o for h, o in zip(home, offset, strict=True)]
        page.evaluate(
            "([q, p]) => { headset.quaternion.set(...q); headset.position.set(...p);"
            " window.posedAt = testClock.frames; }",
            [unit, moved],
        )
        page.wait_for_function("testClock.frames > window.posedAt + 2")
        views = page.evaluate("afterimage.xr.views")
        assert views["orientation"] == pytest.approx(unit, abs=1e-6)  # the device's pose
        first = first or views["position"]
        # The reference space is the device's start: its moves are the viewer's.
        moved_by = np.array(views["position"]) - np.array(first)
        assert moved_by == pytest.approx(np.array(offset), abs=1e-6)
        width, height, off = angles(in_head_space(views))
        assert width == pytest.approx(paper_degrees(800), rel=0.005)
        assert height == pytest.approx(paper_degrees(600), rel=0.005)
        assert off < 0.01  # centred on the line of sight
        wide, high, x_off, y_off = on_screen(page, surround)
        assert wide == pytest.approx(paper_degrees(800), rel=0.005)
        assert high == pytest.approx(paper_degrees(600), rel=0.005)
        expected_x, expected_y = expected_offset(views, 480)
        assert abs(x_off - expected_x) <= 1 and abs(y_off - expected_y) <= 1
    press(page, "squeeze")  # the grip stops, as Esc does
    wait_xr(page, "stopped")
    page.keyboard.press("Escape")  # not playing: Esc leaves VR
    wait_xr(page, "idle")
    assert page.is_visible("#enter-vr") and page.errors == []
