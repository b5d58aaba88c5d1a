"""Helpers of the jsPsych study tests: serving a folder, driving a study with Space, Enter
and the buttons as a participant would, reading the trial's element and jsPsych's data."""

from __future__ import annotations

import functools
import http.server
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from playwright.sync_api import Page

PLUGIN_ROOT = ".jspsych-afterimage"


@contextmanager
def served(folder: Path) -> Iterator[str]:
    """The folder on a static server at 127.0.0.1 (a port of its own), its URL."""
    handler = functools.partial(QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:
        return


def rows(page: Page) -> int:
    return int(page.evaluate("jsPsych.data.get().count()"))


def after_row(page: Page, act: Callable[[], None], timeout_ms: float = 30000) -> None:
    """Do `act`, then wait until jsPsych has saved one more row (the screen ended)."""
    before = rows(page)
    act()
    page.wait_for_function("n => jsPsych.data.get().count() > n", arg=before, timeout=timeout_ms)


def space(page: Page, selector: str) -> None:
    """Wait for `selector`, press Space, wait for the screen's row."""
    page.wait_for_selector(selector, state="attached", timeout=30000)
    after_row(page, lambda: page.keyboard.press("Space"))


def answer(page: Page, text: str, how: str = "enter") -> None:
    """The question of the trial on screen answered: Enter, or a click on `how`."""
    page.wait_for_selector("#jspsych-afterimage-answer", timeout=30000)

    def act() -> None:
        page.fill("#jspsych-afterimage-answer", text)
        if how == "enter":
            page.press("#jspsych-afterimage-answer", "Enter")
        else:
            page.click(how)

    after_row(page, act)


def wait_image(page: Page, image: str, match: str = "=") -> None:
    """Until `image` is up on the trial's canvas (match "^=": an image whose name starts
    so), and two more frames drawn."""
    selector = f"{PLUGIN_ROOT}[data-image{match}'{image}']"
    page.wait_for_selector(selector, state="attached", timeout=30000)
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


def data(page: Page) -> list[dict[str, Any]]:
    return list(page.evaluate("jsPsych.data.get().values()"))


def plugin_rows(page: Page) -> list[dict[str, Any]]:
    return [row for row in data(page) if row["trial_type"] == "afterimage"]


def on_planned_frames(onsets: list[dict[str, Any]]) -> bool:
    """Every onset on its planned frame, or late after a frame the data shows as missed."""
    for before, entry in zip([None, *onsets], onsets, strict=False):
        excused = before is not None and before["missed"] > 0
        if entry["frame"] != entry["planned_frame"] and not excused:
            return False
        if entry["skipped"] and not excused:
            return False
    return True
