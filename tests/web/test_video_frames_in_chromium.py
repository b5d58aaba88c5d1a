"""MP4s at odd and high frame rates, played by Debian's chromium: every frame the manifest
lists is decoded (the whole 1..172 range is counted with ffprobe in tests/output; H.264
above 172 fps is refused)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from playwright.sync_api import Browser

from afterimage_video.cli.main import main

COUNT_FRAMES = """async (source) => {
  const video = document.createElement('video');
  video.muted = true;
  document.body.append(video);
  video.src = source;
  await new Promise((resolve) => { video.onloadeddata = resolve; });
  const ended = new Promise((resolve) => { video.onended = resolve; });
  await video.play();
  await ended;
  const quality = video.getVideoPlaybackQuality();
  video.remove();
  return quality.totalVideoFrames;
}"""


@pytest.mark.slow
def test_chromium_decodes_every_frame_at_odd_and_high_rates(
    tmp_path: Path, browser: Browser
) -> None:
    page = browser.new_page()
    (tmp_path / "page.html").write_text("<!doctype html><body></body>")
    page.goto((tmp_path / "page.html").as_uri())
    for rate in ("1", "23.976", "29.97", "61", "106", "144", "172"):  # H.264's highest
        out = tmp_path / f"r{rate}.mp4"
        args = ["render", "--text", "hi", "--size", "160x120", "--square", "10", "--blur", "5"]
        seconds = "2" if rate == "1" else "0.25"
        args += ["--fps", rate, "--bias-seconds", seconds, "--trigger-seconds", seconds]
        assert main([*args, "-o", str(out)]) == 0
        expected = json.loads(out.with_suffix(".json").read_text())["frame_count"]
        assert page.evaluate(COUNT_FRAMES, out.as_uri()) == expected, rate
    page.close()


@pytest.mark.slow
def test_chromium_plays_every_frame_of_a_browser_444_colour_mp4(
    tmp_path: Path, browser: Browser
) -> None:
    page = browser.new_page()
    (tmp_path / "page.html").write_text("<!doctype html><body></body>")
    page.goto((tmp_path / "page.html").as_uri())
    out = tmp_path / "c.mp4"
    args = ["render", "--text", "hi", "--text-colour", "red", "--size", "160x120"]
    args += ["--square", "13", "--blur", "13", "--profile", "browser-444", "--fps", "10"]
    assert main([*args, "--bias-seconds", "0.5", "--trigger-seconds", "0.5", "-o", str(out)]) == 0
    assert page.evaluate(COUNT_FRAMES, out.as_uri()) == 10
    page.close()
