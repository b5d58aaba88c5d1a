"""The studio's exports: each a job in a thread of its own, written into --out by the writers
of `render`, `player` and `xr`, its stage told to the page as it goes.

The file's name is the server's: the sequence's word or drawing, its rule set and seed
(``hello-f6-seed1.mp4``), made safe; the xr page's ends in ``-xr.html``, beside the
player page's ``.html``. A preset is written with its files named as stored
in the folder (``files/...``), so that ``render OUT/NAME.toml`` renders what the studio
showed: the same stills to the byte, the same video frame for frame.
"""

from __future__ import annotations

import itertools
import sys
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from afterimage_video.api.sequence import Sequence
from afterimage_video.errors import AfterimageError, InternalError
from afterimage_video.studio.workspace import Workspace, safe_stem

# Each export the page offers and the end of the name of the file it writes.
FORMATS = {
    "mp4": ".mp4",
    "gif": ".gif",
    "mov": ".mov",
    "glb": ".glb",  # the glTF scene of `render -o NAME.glb`, with its manifest
    "player": ".html",
    "xr": "-xr.html",  # the WebXR page of `xr -o NAME-xr.html`
    "preset": ".toml",
}


def export_stem(settings: Mapping[str, Any]) -> str:
    """hello-f6-seed1: the first target's word or file, the rule set, the seed."""
    targets = settings.get("targets") or [{}]
    first = targets[0] if isinstance(targets[0], Mapping) else {}
    kinds = ("text", "svg", "image", "grid", "pattern")
    shape = next((str(first[k]) for k in kinds if isinstance(first.get(k), str)), "sequence")
    rules = str(settings.get("rules") or "f6")
    parts = [safe_stem(shape, "sequence"), safe_stem(rules, "rules")]
    seed = settings.get("seed")
    parts.append(f"seed{seed if isinstance(seed, int) else 0}")
    return "-".join(parts)


@dataclass
class Job:
    """One export: its state ("running", "done", "error"), stage, file name or message."""

    id: int
    format: str
    name: str
    state: str = "running"
    stage: str = "starting"
    error: str | None = None
    notes: tuple[str, ...] = ()
    started: float = field(default_factory=time.monotonic)
    finished: float | None = None

    def document(self) -> dict[str, Any]:
        end = self.finished or time.monotonic()
        return {
            "id": self.id,
            "format": self.format,
            "state": self.state,
            "stage": self.stage,
            "file": self.name if self.state == "done" else None,
            "download": f"/download/{self.name}" if self.state == "done" else None,
            "error": self.error,
            "notes": list(self.notes),
            "seconds": round(end - self.started, 2),
        }


def write_export(
    seq: Sequence, fmt: str, path: Path, tell: Callable[[str], None]
) -> tuple[str, ...]:
    """One export of the sequence, as render (or player, or xr) writes it."""
    if fmt == "preset":
        tell("writing the preset")
        return seq.save(path)
    if fmt == "xr":
        tell("writing the xr page")
        return seq.xr(path)
    return seq.save(path, progress=tell)


class Exports:
    """The jobs of one studio, in the order they were asked for."""

    def __init__(self, space: Workspace) -> None:
        self.space = space
        self.jobs: dict[int, Job] = {}
        self._ids = itertools.count(1)
        self._threads: list[threading.Thread] = []
        self._lock = threading.Lock()  # one export at a time: two would share two cores

    def start(self, seq: Sequence, fmt: str, error: Callable[[AfterimageError], str]) -> Job:
        """A job writing the sequence in `fmt` (a key of FORMATS) into the folder."""
        name = export_stem(seq.settings) + FORMATS[fmt]
        job = Job(next(self._ids), fmt, name)
        self.jobs[job.id] = job
        path = self.space.export_path(name)

        def run() -> None:
            def tell(stage: str) -> None:
                job.stage = stage

            try:
                with self._lock:
                    job.notes = write_export(seq, fmt, path, tell)
                job.state, job.stage = "done", "written"
            except AfterimageError as problem:
                job.state, job.error = "error", error(problem)
            except InternalError as fault:  # ffmpeg's or ours: the report, as render gives it
                job.state, job.error = "error", fault.told()
                sys.stderr.write(fault.report() + "\n")
            except Exception as bug:  # the server goes on; the page shows what failed
                job.state, job.error = "error", f"export failed: {type(bug).__name__}: {bug}"
                raise
            finally:
                job.finished = time.monotonic()

        thread = threading.Thread(target=run, name=f"export-{job.id}")
        self._threads.append(thread)
        thread.start()
        return job

    def running(self) -> list[Job]:
        return [job for job in self.jobs.values() if job.state == "running"]

    def wait(self) -> None:
        """Every export finished (the studio stops only after: nothing half-written)."""
        for thread in self._threads:
            thread.join()
