"""Export many presets at once, in parallel, skipping those whose output is up to date.

A preset's output is up to date when its manifest records the fingerprint of
everything the output depends on: the preset's bytes, the rule-set file and
any other file it names (drawings, fonts), the grid font, and the code that
renders and encodes (package sources, ffmpeg and Pillow versions). Content, not
modification times, decides, so a fresh clone or a touched file changes nothing.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import multiprocessing
import os
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

import imageio_ffmpeg
import PIL

from afterimage_video.errors import AfterimageError, InputError, InternalError
from afterimage_video.output.export.clash import Input, Written, refuse_clashes
from afterimage_video.output.export.export import export
from afterimage_video.output.writers.manifest import manifest_path
from afterimage_video.program import package_version
from afterimage_video.rendering.display import profile_document
from afterimage_video.sequences.options import displayed_options, render_settings, video_request
from afterimage_video.sequences.presets import Preset, load_preset, preset_inputs
from afterimage_video.shapes.text.cellface import table_path
from afterimage_video.shapes.text.fontfile import split_reference
from afterimage_video.shapes.text.text import grid_font_path

Report = Callable[[str], None]


@dataclass(frozen=True)
class Job:
    preset: Path
    output: Path
    fingerprint: str
    allow_outside: bool = False  # the files it names may lie outside its folder


# What became of one preset in an export.
Status = Literal["written", "up to date", "failed"]


@dataclass(frozen=True)
class Outcome:
    name: str
    status: Status
    detail: str  # seconds taken, notes or the error
    trace: str = ""  # the traceback of an unexpected exception (a bug), else empty
    internal: bool = False  # ended by an InternalError: not the preset's fault, a bug

    @property
    def is_bug(self) -> bool:
        return bool(self.trace) or self.internal


def unexpected(name: str, error: BaseException) -> Outcome:
    """One preset's failure by an exception no check foresaw: a bug, kept with its traceback."""
    trace = "".join(traceback.format_exception(error))
    detail = f"unexpected {type(error).__name__}: {error} (a bug; its traceback is above)"
    return Outcome(name, "failed", detail, trace)


@lru_cache(maxsize=1)
def code_sources() -> list[Path]:
    """Every module of the package, its subpackages' too, in a fixed order."""
    package = Path(__file__).resolve().parents[1]
    return sorted(package.rglob("*.py"), key=lambda source: source.relative_to(package).parts)


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """The package's sources and the encoders' versions (read once a run: asking ffmpeg its
    version is a process, and every preset's fingerprint holds this one)."""
    digest = hashlib.sha256()
    package = Path(__file__).resolve().parents[1]
    for source in code_sources():
        name = source.relative_to(package).as_posix()
        digest.update(name.encode() + b"\0" + source.read_bytes())
    versions = (package_version(), imageio_ffmpeg.get_ffmpeg_version(), PIL.__version__)
    digest.update("\0".join(versions).encode())
    return digest.hexdigest()


def _strings(value: Any) -> Iterator[str]:
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for item in value.values():
            yield from _strings(item)
    elif isinstance(value, list):
        for item in value:
            yield from _strings(item)


def named_files(preset: Preset) -> list[Path]:
    """Files the preset's targets name (SVGs, bitmaps, fonts), found by their names existing."""
    base = preset.path.parent
    # A collection's font is named FILE.ttc#N: the file is FILE.ttc.
    strings = _strings(preset.document.get("targets"))
    found = {split_reference(base / text)[0] for text in strings if text}
    return sorted(path for path in found if path.is_file())


def preset_fingerprint(preset: Preset) -> str:
    digest = hashlib.sha256()
    inputs = [preset.path, *named_files(preset)]
    if preset.rules_file is not None:
        inputs.append(preset.rules_file)
    font = grid_font_path()
    # The grid font, and the table of its cells that words in it are laid out from.
    inputs.extend(path for path in (font, table_path(font)) if path.is_file())
    for path in inputs:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    display = preset.options.display
    if display is not None:  # what the profile says, whether a file or a shipped one
        digest.update(json.dumps(profile_document(display), sort_keys=True).encode() + b"\0")
    digest.update(code_fingerprint().encode())
    return digest.hexdigest()


def distinct_presets(paths: Sequence[Path]) -> list[Path]:
    """The presets given, each once (the same file named twice, or by two paths, is one
    export), in the order first given."""
    seen: set[str] = set()
    distinct = []
    for path in paths:
        key = os.path.realpath(path)
        if key not in seen:
            seen.add(key)
            distinct.append(path)
    return distinct


def check_output_names(paths: Sequence[Path], directory: Path) -> None:
    """Refuse, before any work, two presets whose outputs would be the same files: each is
    exported as its file name (x.toml as x.mp4 and x.json), so x.toml in two folders would
    overwrite each other. Names differing only in case collide too (as they do on macOS and
    Windows)."""
    first: dict[str, Path] = {}
    for path in paths:
        other = first.setdefault(path.stem.casefold(), path)
        if other is not path:
            message = (
                f"{other} and {path} would both be exported as {directory / path.stem}.*"
                " (outputs are named after the preset file); rename one, or export them"
                " into different folders"
            )
            raise InputError(message)


def output_path(preset: Preset, directory: Path) -> Path:
    return directory / f"{preset.name}.{preset.format}"


def is_up_to_date(output: Path, fingerprint: str) -> bool:
    try:
        document = json.loads(manifest_path(output).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    recorded = document.get("preset", {}) if isinstance(document, dict) else {}
    return output.is_file() and isinstance(recorded, dict) and recorded.get("hash") == fingerprint


def run_job(job: Job) -> Outcome:
    """Render one preset (in a worker process)."""
    start = time.perf_counter()
    name = job.preset.stem
    try:
        preset = load_preset(job.preset, job.allow_outside)
        options = displayed_options(preset.options)
        request = video_request(options, job.output, None)
        preset_keys = {"name": preset.name, "title": preset.title, "hash": job.fingerprint}
        request = replace(request, extra={**request.extra, "preset": preset_keys})
        notes = export(render_settings(options), request)
    except AfterimageError as error:
        return Outcome(name, "failed", str(error))
    except InternalError as error:  # a fault of ffmpeg's or ours: its report is above
        return Outcome(name, "failed", f"internal error: {error}", error.report(), internal=True)
    except Exception as error:  # a bug in one preset's render must not cancel the others
        return unexpected(name, error)
    seconds = time.perf_counter() - start
    detail = f"{seconds:.1f} s" + "".join(f"; {note}" for note in notes)
    return Outcome(name, "written", detail)


def plan_jobs(
    presets: Sequence[Path], directory: Path, force: bool, allow_outside: bool = False
) -> tuple[list[Job], list[Outcome]]:
    """Jobs for the presets that need rendering, outcomes for those up to date or unreadable."""
    jobs: list[Job] = []
    settled: list[Outcome] = []
    inputs: list[Input] = []
    for path in presets:
        try:
            preset = load_preset(path, allow_outside)
            inputs += preset_inputs(preset)
            fingerprint = preset_fingerprint(preset)
        except AfterimageError as error:
            settled.append(Outcome(path.stem, "failed", str(error)))
            continue
        except Exception as error:  # a bug reading one preset must not cancel the others
            settled.append(unexpected(path.stem, error))
            continue
        output = output_path(preset, directory)
        if not force and is_up_to_date(output, fingerprint):
            settled.append(Outcome(preset.name, "up to date", str(output)))
        else:
            jobs.append(Job(path, output, fingerprint, allow_outside))
    # One preset's output must not replace another's input (nor its own: x.json exported
    # from a preset named x.json), and is refused before any is rendered.
    written = [
        Written("--out", path) for job in jobs for path in (job.output, manifest_path(job.output))
    ]
    refuse_clashes(written, inputs)
    return jobs, settled


def worker_pool(workers: int) -> ProcessPoolExecutor:
    # Spawned workers start clean (no threads or open pipes inherited from the parent).
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))


def _warm_up() -> None:
    """Load what rendering a preset takes (numpy, the fonts, the writers)."""
    import afterimage_video.output.export.export
    import afterimage_video.shapes.text.text  # noqa: F401


def started_pool(workers: int) -> ProcessPoolExecutor:
    """A pool whose workers start now, each loading what a render takes: they are ready by
    the time the parent has read and fingerprinted the presets (a worker is started for a
    task that finds none idle, so one task a worker starts them all)."""
    pool = worker_pool(workers)
    for _ in range(workers):
        pool.submit(_warm_up)
    return pool


def _completed(
    jobs: Sequence[Job],
    workers: int,
    work: Callable[[Job], Outcome] = run_job,
    pool: ProcessPoolExecutor | None = None,
) -> Iterable[Outcome]:
    """Each job's outcome as it completes; `work` renders one job (in a worker process of
    `pool`, or of a pool of `workers` started here)."""
    if pool is None and (workers <= 1 or len(jobs) <= 1):
        yield from (work(job) for job in jobs)
        return
    with pool or worker_pool(min(workers, len(jobs))) as running:
        futures: dict[Future[Outcome], Job] = {running.submit(work, job): job for job in jobs}
        try:
            for future in as_completed(futures):
                try:
                    yield future.result()
                except Exception as error:  # a worker that died: that job's failure only
                    yield unexpected(futures[future].preset.stem, error)
        except BaseException:
            for future in futures:
                future.cancel()
            raise


def surely_renders(presets: Sequence[Path], directory: Path, force: bool) -> bool:
    """Whether some preset is sure to render, before any is read: all are with --force, and
    one without a manifest in the folder is. Then the workers can start loading while the
    presets are read and fingerprinted, which takes as long again."""
    return force or any(not (directory / f"{path.stem}.json").is_file() for path in presets)


def export_presets(
    presets: Sequence[Path],
    directory: Path,
    jobs: int,
    force: bool,
    report: Report,
    allow_outside: bool = False,
) -> list[Outcome]:
    """Export every preset into `directory`, reporting progress one line per preset."""
    early = jobs > 1 and len(presets) > 1 and surely_renders(presets, directory, force)
    pool = started_pool(min(jobs, len(presets))) if early else None
    try:
        return _export(presets, directory, jobs, force, report, allow_outside, pool)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)


def _export(
    presets: Sequence[Path],
    directory: Path,
    jobs: int,
    force: bool,
    report: Report,
    allow_outside: bool,
    pool: ProcessPoolExecutor | None,
) -> list[Outcome]:
    todo, settled = plan_jobs(presets, directory, force, allow_outside)
    total = len(presets)
    up_to_date = sum(outcome.status == "up to date" for outcome in settled)
    unreadable = len(settled) - up_to_date
    workers = f"{jobs} job" if jobs == 1 else f"{jobs} jobs"
    summary = f"{total} presets -> {directory}/: {len(todo)} to render with {workers},"
    summary += f" {up_to_date} up to date"
    report(summary + (f", {unreadable} that cannot be read" if unreadable else ""))
    outcomes: list[Outcome] = []
    for outcome in itertools.chain(settled, _completed(todo, jobs, pool=pool)):
        outcomes.append(outcome)
        count = f"[{len(outcomes):>{len(str(total))}}/{total}]"
        if outcome.trace:
            report(outcome.trace.rstrip("\n"))
        report(f"{count} {outcome.name}: {outcome.status} ({outcome.detail})")
    return outcomes
