"""Measure the studio's latency in Chromium: from a changed input to the new images on screen.

    .venv/bin/python bench/studio.py [--changes 40] [--large-changes 8]

Starts `afterimage-video studio` on a free port of 127.0.0.1 (as a user does), opens it
in Debian's chromium through Playwright and changes one input at a time (the seed, a
new value each time, so that every change renders the bias, trigger and predicted
afterimage anew, and the audit's scores), waiting for `afterimageStudio.set()` to
resolve, that is for the new images to be decoded and on screen. The time of each is
the page's own `last_update_ms`: from the change to the frame after the images showed.
Measured: 800 x 600, f6, "hello" (the paper's size), and 3840 x 2160, f6, "hello". The
first change of each is left out (it loads what the rest reuse), and the server's own
share (`server_ms`: render, percepts, audit, PNGs) is printed beside it, with the processor
time it took (all its threads), which a busy machine does not stretch as it stretches the
wall clock. OCR (tesseract)
follows an update once the settings rest; it is not part of the latency.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from playwright.sync_api import Page, sync_playwright

LINE = re.compile(r"studio at (http://127\.0\.0\.1:\d+/\?token=[\w-]+)")
READY = "window.afterimageStudio && afterimageStudio.state === 'ready'"


def start(out: Path) -> tuple[subprocess.Popen[str], str]:
    command = [
        sys.executable,
        "-m",
        "afterimage_video",
        "studio",
        "--no-browser",
        "--out",
        str(out),
    ]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    assert process.stderr is not None
    found = LINE.search(process.stderr.readline())
    if found is None:
        process.kill()
        raise SystemExit("the studio did not print its address")
    return process, found.group(1)


def percentile(values: list[float], fraction: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(fraction * (len(ordered) - 1)))]


def measure(page: Page, size: str, changes: int) -> tuple[list[float], list[float], list[float]]:
    """Latency and server time of `changes` seed changes at `size` (the first left out)."""
    latencies, server, cpu = [], [], []
    for change in range(changes + 1):
        settings = {"title": "bench", "targets": [{"text": "hello"}], "rules": "f6"}
        settings |= {"seed": 1000 + change, "size": size}
        page.evaluate(f"afterimageStudio.set({settings!r})")
        state = page.evaluate("afterimageStudio.state")
        if state != "ready":
            raise SystemExit(f"{size}: {page.evaluate('afterimageStudio.error')}")
        if change:
            latencies.append(page.evaluate("afterimageStudio.last_update_ms"))
            server.append(page.evaluate("afterimageStudio.last_server_ms"))
            cpu.append(page.evaluate("afterimageStudio.last_server_cpu_ms"))
    return latencies, server, cpu


def report(size: str, latencies: list[float], server: list[float], cpu: list[float]) -> None:
    print(
        f"{size}: {len(latencies)} changes; latency median {statistics.median(latencies):.0f} ms,"
        f" 95th percentile {percentile(latencies, 0.95):.0f} ms, least {min(latencies):.0f} ms,"
        f" most {max(latencies):.0f} ms; server median {statistics.median(server):.0f} ms"
        f" (processor time {statistics.median(cpu):.0f} ms)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--changes", type=int, default=40)
    parser.add_argument("--large-changes", type=int, default=8)
    args = parser.parse_args()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as folder:
        process, url = start(Path(folder))
        try:
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(
                    executable_path=shutil.which("chromium"),
                    args=["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
                )
                page = browser.new_page(viewport={"width": 1400, "height": 1000}, bypass_csp=True)
                page.goto(url)
                page.wait_for_function(READY, timeout=120_000)
                report("800x600", *measure(page, "800x600", args.changes))
                report("3840x2160", *measure(page, "3840x2160", args.large_changes))
                browser.close()
        finally:
            process.send_signal(signal.SIGINT)
            process.wait(timeout=60)
    after = os.getloadavg()[0]
    print(f"load average (1 min) {load:.1f} before, {after:.1f} after; {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
