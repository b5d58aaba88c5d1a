"""The conformance case table: every profile over the rates and the shapes of timeline that
make streams hard (one-frame and odd-length segments, loops, rests, cards, playlists).

Pictures are small (136 x 96: 8.5 macroblocks across, so H.264 crops) and
every case lasts a few seconds of frames at most, so the whole table renders
in seconds; each case renders once per test process (see rendered()), into a
folder removed when the process ends.
"""

from __future__ import annotations

import atexit
import functools
import json
import shutil
import tempfile
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from afterimage_video.cli.main import main
from afterimage_video.output.timing.framerate import parse_fps

SIZE = "136x96"
PICTURE = ("--text", "hi", "--square", "8", "--blur", "3")


@dataclass(frozen=True)
class Case:
    name: str
    output: str  # the file's name: its extension is the format
    profile: str | None
    fps: str
    timing: tuple[str, ...]
    size: str = SIZE
    playlist: bool = False

    @property
    def rate(self) -> Fraction:
        rate = parse_fps(self.fps)
        assert isinstance(rate, Fraction)
        return rate

    @property
    def dimensions(self) -> tuple[int, int]:
        width, height = self.size.split("x")
        return int(width), int(height)

    def __str__(self) -> str:
        return self.name


ONE_FRAME = ("--bias-seconds", "2", "--trigger-seconds", "0.042,1")  # a frame at 23.976
ODD = ("--bias-seconds", "3", "--trigger-seconds", "3")  # 3 frames at 1 fps: chunks 2 and 1
LOOPED = ("--bias-seconds", "0.5", "--trigger-seconds", "0.25", "--loop", "2")
EXHIBITION = ("--bias-seconds", "0.5", "--trigger-seconds", "0.25")
EXHIBITION += ("--rest-seconds", "0.2", "--card-seconds", "0.2", "--loop", "2")
SHORT = ("--bias-seconds", "0.5", "--trigger-seconds", "0.1")
TWO_WORDS = ("--text", "ok")  # a second trigger

CASES = (
    # H.264 for browsers at every rate of the table, each with a hard timeline.
    Case("browser-1fps-odd", "v.mp4", "browser", "1", (*ODD, "--loop", "2")),
    Case(
        "browser-1fps-one-frame",
        "v.mp4",
        "browser",
        "1",
        ("--bias-seconds", "2", "--trigger-seconds", "1", "--rest-seconds", "1"),
    ),
    Case("browser-23.976-one-frame", "v.mp4", "browser", "23.976", (*ONE_FRAME, *TWO_WORDS)),
    Case(
        "browser-29.97-dropframe",
        "v.mp4",
        "browser",
        "29.97",
        (*LOOPED, "--timecode", "00:00:59;28"),
    ),
    Case("browser-60-exhibition", "v.mp4", "browser", "60", EXHIBITION),
    Case("browser-120-two-triggers", "v.mp4", "browser", "120", (*SHORT, *TWO_WORDS)),
    Case("browser-172", "v.mp4", "browser", "172", SHORT),
    Case("browser-playlist", "show.mp4", "browser", "10", (), playlist=True),
    # Lossless H.264 (High 4:4:4), HEVC, the editors' and the archive's files, the GIF.
    Case("exact-1fps-odd-loop", "v.mp4", "exact", "1", (*ODD, "--loop", "2")),
    Case(
        "exact-172-one-frame",
        "v.mp4",
        "exact",
        "172",
        ("--bias-seconds", "0.3", "--trigger-seconds", "0.006,0.1", *TWO_WORDS),
    ),
    # Neither side a whole number of x265's 8 x 8 blocks: the crop is the writer's, at the
    # rate where x265 once coded the padding's difference into the repeat.
    Case("hevc-1fps-odd", "v.mp4", "hevc", "1", (*ODD, "--loop", "2"), size="142x100"),
    Case("hevc-29.97-dropframe", "v.mp4", "hevc", "29.97", (*LOOPED, "--timecode", "00:00:59;28")),
    Case(
        "hevc-240-one-frame",
        "v.mp4",
        "hevc",
        "240",
        ("--bias-seconds", "0.3", "--trigger-seconds", "0.0042,0.1", *TWO_WORDS),
    ),
    Case("hevc-173", "v.mp4", "hevc", "173", SHORT),
    Case("prores-23.976-exhibition", "v.mov", "prores", "23.976", EXHIBITION),
    Case(
        "prores-4444-60-one-frame",
        "v.mov",
        "prores-4444",
        "60",
        ("--bias-seconds", "0.5", "--trigger-seconds", "0.017,0.2", *TWO_WORDS),
    ),
    Case(
        "dnxhr-29.97-dropframe",
        "v.mov",
        "dnxhr",
        "29.97",
        (*LOOPED, "--timecode", "00:00:59;28"),
        size="256x120",
    ),
    Case("archive-24-exhibition", "v.mkv", "archive", "24", EXHIBITION),
    Case(
        "gif-50-one-frame",
        "v.gif",
        None,
        "50",
        ("--bias-seconds", "0.5", "--trigger-seconds", "0.02,0.2", *TWO_WORDS),
    ),
)
BY_NAME = {case.name: case for case in CASES}
# H.264 above 172 fps: refused (level 6, which few decoders take), naming HEVC.
REFUSED = (
    Case("browser-173", "v.mp4", "browser", "173", SHORT),
    Case("browser-240", "v.mp4", "browser", "240", SHORT),
    Case("exact-240", "v.mp4", "exact", "240", SHORT),
)

PRESET = """title = "{name}"
targets = [{{ text = "{word}" }}]
size = "{size}"
square = 8
blur = 3
fps = {fps}
seed = {seed}
bias_seconds = 1
trigger_seconds = 0.1
"""
SHOW = """title = "conformance"
rest_seconds = 0.3
[[items]]
preset = "one.toml"
plays = 2
[[items]]
preset = "two.toml"
card = "Look"
card_seconds = 0.1
"""


@dataclass(frozen=True)
class Rendered:
    case: Case
    path: Path
    manifest: dict[str, Any]
    stills: Path | None  # render's --stills folder (a playlist writes none)


@functools.cache
def rendered(name: str) -> Rendered:
    """The case rendered into a folder of its own (once per test process)."""
    case = BY_NAME[name]
    folder = Path(tempfile.mkdtemp(prefix=f"conformance-{name}-"))
    atexit.register(shutil.rmtree, folder, True)  # when the test process ends
    path = folder / case.output
    if case.playlist:
        for seed, word in ((1, "one"), (2, "two")):
            preset = PRESET.format(name=word, word="hi", size=case.size, fps=case.fps, seed=seed)
            (folder / f"{word}.toml").write_text(preset)
        (folder / "show.toml").write_text(SHOW)
        argv: list[str] = ["playlist", str(folder / "show.toml")]
        stills = None
    else:
        stills = folder / "stills"
        argv = ["render", *PICTURE, "--size", case.size, "--fps", case.fps, *case.timing]
        argv += ["--stills", str(stills)]
    argv += ["-o", str(path)] + (["--profile", case.profile] if case.profile else [])
    assert main(argv) == 0, f"{name}: render failed"
    manifest = json.loads(path.with_suffix(".json").read_text())
    return Rendered(case, path, manifest, stills)
