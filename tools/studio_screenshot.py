"""The studio's picture for the docs, taken by the studio itself: `afterimage-video studio` on a
free port of 127.0.0.1, opened in Debian's chromium (Playwright), a word typed, the images
and the audit (with OCR) waited for, the window saved as a PNG.

    python tools/studio_screenshot.py -o docs/gallery/studio.png

tools/gallery.py runs it (`make gallery`).
"""

from __future__ import annotations

import argparse
import re
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

from playwright.sync_api import sync_playwright

LINE = re.compile(r"studio at (http://127\.0\.0\.1:\d+/\?token=[\w-]+)")
SETTINGS = {"title": "light, f3", "targets": [{"text": "light"}], "rules": "f3", "seed": 1}
WINDOW = {"width": 1400, "height": 900}


def screenshot(output: Path) -> None:
    with tempfile.TemporaryDirectory() as folder:
        command = [sys.executable, "-m", "afterimage_video", "studio", "--no-browser"]
        process = subprocess.Popen([*command, "--out", folder], stderr=subprocess.PIPE, text=True)
        assert process.stderr is not None
        found = LINE.search(process.stderr.readline())
        try:
            if found is None:
                raise SystemExit("the studio did not print its address")
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(
                    executable_path=shutil.which("chromium"),
                    args=["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
                )
                page = browser.new_page(viewport=WINDOW, bypass_csp=True)
                page.goto(found.group(1))
                page.wait_for_function("window.afterimageStudio?.state === 'ready'", timeout=60_000)
                page.evaluate(f"afterimageStudio.set({SETTINGS!r})")
                page.wait_for_function(
                    "afterimageStudio.audit && afterimageStudio.audit.ocr === 'used'",
                    timeout=60_000,
                )
                output.parent.mkdir(parents=True, exist_ok=True)
                page.screenshot(path=str(output))
                browser.close()
        finally:
            process.send_signal(signal.SIGINT)
            process.wait(timeout=60)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/gallery/studio.png"))
    screenshot(parser.parse_args().output)


if __name__ == "__main__":
    main()
