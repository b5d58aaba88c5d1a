"""Measure the studio's latency in Chromium: from a changed input to the new images on screen.

    .venv/bin/python bench/studio.py [--changes 40] [--large-changes 8]

Starts `afterimage-video studio` on a free port of 127.0.0.1 (as a user does), opens it
in Debian's chromium through Playwright and changes one input at a time: the seed, a new
value each time, so that every change renders the bias, trigger and predicted afterimage
anew, and the audit's scores. The value is put in the #seed field and the field's "input"
event sent, as the last key typed into it sends it; the next change follows as soon as
the page reports "ready" (a MutationObserver, so that no polling loads the page). The time
of each is the page's own `last_update_ms`: from the input event to the frame after the new
images were decoded and shown. Measured: 800 x 600, f6, "hello" (the paper's size), and
3840 x 2160, f6, "hello"; at 800 x 600 also through `afterimageStudio.set()`, as scripts
change settings, which also redraws the whole form. The first change of each is left out
(it loads what the rest reuse), and the server's own share (`server_ms`: render, percepts,
audit, PNGs) is printed beside it, with the processor time it took (all its threads),
which a busy machine does not stretch as it stretches the wall clock. OCR (tesseract)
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


# One change of the seed field, as typing its last key makes it; resolves with the page's
# figures once the page is "ready" again (observed, not polled).
TYPED = """async (seed) => {
    const field = document.getElementById("seed");
    const ready = new Promise((resolve) => {
        const watch = new MutationObserver(() => {
            if (document.body.dataset.state !== "ready") return;
            watch.disconnect();
            resolve(null);
        });
        watch.observe(document.body, { attributes: true, attributeFilter: ["data-state"] });
    });
    field.value = String(seed);
    field.dispatchEvent(new Event("input", { bubbles: true }));
    await ready;
    const studio = window.afterimageStudio;
    return [studio.last_update_ms, studio.last_server_ms, studio.last_server_cpu_ms];
}"""
SET = """async (settings) => {
    await afterimageStudio.set(settings);
    const studio = window.afterimageStudio;
    return [studio.last_update_ms, studio.last_server_ms, studio.last_server_cpu_ms];
}"""


def measure(
    page: Page, size: str, changes: int, through_set: bool = False
) -> tuple[list[float], list[float], list[float]]:
    """Latency and server time of `changes` seed changes at `size` (the first left out),
    typed into the seed field or, `through_set`, given to afterimageStudio.set()."""
    settings = {"title": "bench", "targets": [{"text": "hello"}], "rules": "f6", "size": size}
    page.evaluate(SET, settings | {"seed": 999})
    latencies, server, cpu = [], [], []
    for change in range(changes + 1):
        seed = 1000 + change + (50_000 if through_set else 0)
        if through_set:
            figures = page.evaluate(SET, settings | {"seed": seed})
        else:
            figures = page.evaluate(TYPED, seed)
        if page.evaluate("afterimageStudio.state") != "ready":
            raise SystemExit(f"{size}: {page.evaluate('afterimageStudio.error')}")
        if change:
            latencies.append(figures[0])
            server.append(figures[1])
            cpu.append(figures[2])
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
                report("800x600 set()", *measure(page, "800x600", args.changes, True))
                report("3840x2160", *measure(page, "3840x2160", args.large_changes))
                browser.close()
        finally:
            process.send_signal(signal.SIGINT)
            process.wait(timeout=60)
    after = os.getloadavg()[0]
    print(f"load average (1 min) {load:.1f} before, {after:.1f} after; {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
