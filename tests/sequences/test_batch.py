"""Batch export: every preset rendered once, in parallel, up-to-date work skipped by content."""

from __future__ import annotations

import json
import os
from pathlib import Path

import batch_helpers
import pytest
from errorlines import the_error_line
from videotools import decode

from afterimage_video.cli.main import main
from afterimage_video.errors import InternalError
from afterimage_video.sequences import batch
from afterimage_video.sequences.batch import export_presets


def preset_text(font: str, word: str, seed: int, extra: str = "") -> str:
    return (
        f'title = "{word}"\n'
        f'targets = [{{ text = "{word}", font = "{font}", letter_height = 5 }}]\n'
        f'rules = "rules/two.toml"\nseed = {seed}\nsize = "160x120"\nsquare = 10\nblur = 3\n'
        "fps = 10\nbias_seconds = 1\ntrigger_seconds = 0.5\n" + extra
    )


@pytest.fixture
def folder(tmp_path: Path, block_font: Path) -> Path:
    presets = tmp_path / "presets"
    (presets / "rules").mkdir(parents=True)
    (presets / block_font.name).write_bytes(block_font.read_bytes())
    (presets / "rules" / "two.toml").write_text("pairs = [[1, 0.25, 1], [0, 0.25, 2]]\n")
    (presets / "one.toml").write_text(preset_text(block_font.name, "hi", 1))
    (presets / "two.toml").write_text(preset_text(block_font.name, "ok", 2, 'format = "gif"\n'))
    return presets


def run(folder: Path, out: Path, jobs: int = 1) -> dict[str, str]:
    lines: list[str] = []
    outcomes = export_presets(sorted(folder.glob("*.toml")), out, jobs, False, lines.append)
    assert len(lines) == 1 + len(outcomes)
    assert lines[-1].startswith("[2/2]")
    return {outcome.name: outcome.status for outcome in outcomes}


def test_every_preset_is_exported_with_its_manifest(folder: Path, tmp_path: Path) -> None:
    out = tmp_path / "videos"
    assert run(folder, out, jobs=2) == {"one": "written", "two": "written"}
    assert sorted(p.name for p in out.iterdir()) == ["one.json", "one.mp4", "two.gif", "two.json"]
    _, frames = decode(out / "one.mp4")
    assert len(frames) == 15
    manifest = json.loads((out / "one.json").read_text())
    assert manifest["preset"]["name"] == "one" and len(manifest["preset"]["hash"]) == 64


def test_a_second_run_skips_what_is_up_to_date_even_if_files_were_touched(
    folder: Path, tmp_path: Path
) -> None:
    out = tmp_path / "videos"
    run(folder, out)
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    for path in folder.rglob("*"):
        if path.is_file():
            os.utime(path, None)  # newer mtimes, same content
    assert run(folder, out) == {"one": "up to date", "two": "up to date"}
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == before


def test_a_changed_preset_is_rendered_again_and_only_it(folder: Path, tmp_path: Path) -> None:
    out = tmp_path / "videos"
    run(folder, out)
    one = folder / "one.toml"
    one.write_text(one.read_text().replace("seed = 1", "seed = 7"))
    assert run(folder, out) == {"one": "written", "two": "up to date"}
    assert json.loads((out / "one.json").read_text())["seed"] == 7


def test_a_changed_rule_set_file_renders_its_presets_again(folder: Path, tmp_path: Path) -> None:
    out = tmp_path / "videos"
    run(folder, out)
    (folder / "rules" / "two.toml").write_text("pairs = [[1, 0.3, 1], [0, 0.3, 2]]\n")
    assert run(folder, out) == {"one": "written", "two": "written"}


def test_a_missing_video_is_rendered_again(folder: Path, tmp_path: Path) -> None:
    out = tmp_path / "videos"
    run(folder, out)
    (out / "two.gif").unlink()
    assert run(folder, out) == {"one": "up to date", "two": "written"}


def test_a_failing_preset_is_reported_and_the_others_still_exported(
    folder: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (folder / "bad.toml").write_text('title = "bad"\ntargets = [{ text = "hi" }]\nfps = 0\n')
    out = tmp_path / "videos"
    names = [str(p) for p in sorted(folder.glob("*.toml"))]
    assert main(["presets", "export", *names, "--out", str(out), "--jobs", "1"]) == 2
    err = capsys.readouterr().err
    assert "afterimage-video: error: bad:" in err and "frame rate" in err
    assert (out / "one.mp4").is_file() and (out / "two.gif").is_file()
    assert not (out / "bad.mp4").exists()


def test_a_preset_with_a_bad_seed_fails_alone_naming_its_key(
    folder: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = folder / "bad.toml"
    bad.write_text(preset_text("blocks.ttf", "no", 3).replace("seed = 3", "seed = -3"))
    out = tmp_path / "videos"
    names = [str(p) for p in sorted(folder.glob("*.toml"))]
    assert main(["presets", "export", *names, "--out", str(out), "--jobs", "2"]) == 2
    err = capsys.readouterr().err
    assert f"afterimage-video: error: bad: {bad}: key 'seed': seed -3 is outside" in err
    assert "Traceback" not in err
    assert (out / "one.mp4").is_file() and (out / "two.gif").is_file()


def test_an_unexpected_exception_is_that_presets_failure_with_its_traceback(
    folder: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch
) -> None:
    real_export = batch.export

    def export_with_a_bug(settings, request):  # type: ignore[no-untyped-def]
        if request.output.stem == "one":
            return {}["no such key"]  # a KeyError no check foresaw
        return real_export(settings, request)

    monkeypatch.setattr(batch, "export", export_with_a_bug)
    out = tmp_path / "videos"
    names = [str(p) for p in sorted(folder.glob("*.toml"))]
    # An unexpected exception is a bug: exit status 1, not the 2 of bad input.
    assert main(["presets", "export", *names, "--out", str(out), "--jobs", "1"]) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and "export_with_a_bug" in err
    assert "one: failed (unexpected KeyError: 'no such key'" in err
    assert the_error_line(err).startswith("afterimage-video: error: one: unexpected")
    assert (out / "two.gif").is_file() and not (out / "one.mp4").exists()


def test_a_crash_of_ffmpeg_is_that_presets_internal_error_with_its_report(
    folder: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch
) -> None:
    real_export = batch.export

    def export_crashing(settings, request):  # type: ignore[no-untyped-def]
        if request.output.stem == "one":
            message = "ffmpeg crashed (SIGSEGV, Segmentation fault) while coding"
            raise InternalError(message, ["ffmpeg", "-i", "pipe:0", "out.mov"])
        return real_export(settings, request)

    monkeypatch.setattr(batch, "export", export_crashing)
    out = tmp_path / "videos"
    names = [str(p) for p in sorted(folder.glob("*.toml"))]
    # Not the preset's fault, so not the 2 of bad input: a fault to report, with its traceback
    # and command; the other presets are written all the same.
    assert main(["presets", "export", *names, "--out", str(out), "--jobs", "1"]) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and "export_crashing" in err
    assert "afterimage-video: the command was: ffmpeg -i pipe:0 out.mov" in err
    assert "please report it with the lines above" in err
    assert the_error_line(err) == (
        "afterimage-video: error: one: internal error: ffmpeg crashed (SIGSEGV, Segmentation"
        " fault) while coding"
    )
    assert (out / "two.gif").is_file() and not (out / "one.mp4").exists()


def jobs_for(folder: Path, names: list[str]) -> list[batch.Job]:
    return [batch.Job(folder / f"{name}.toml", folder / f"{name}.mp4", "") for name in names]


def test_an_exception_escaping_a_worker_fails_only_its_preset(folder: Path) -> None:
    jobs = jobs_for(folder, ["one", "bad", "two", "three"])
    outcomes = {o.name: o for o in batch._completed(jobs, 2, batch_helpers.raise_for_bad)}
    assert set(outcomes) == {"one", "bad", "two", "three"}
    assert [name for name, o in outcomes.items() if o.status == "failed"] == ["bad"]
    assert outcomes["bad"].is_bug and "RuntimeError: a bug in this preset" in outcomes["bad"].trace


def test_a_worker_that_dies_ends_no_batch(folder: Path) -> None:
    jobs = jobs_for(folder, ["bad", "one", "two"])
    outcomes = list(batch._completed(jobs, 2, batch_helpers.die_for_bad))
    # A dead worker breaks the pool: the jobs still in it fail, each reported, none lost.
    assert sorted(o.name for o in outcomes) == ["bad", "one", "two"]
    bad = next(o for o in outcomes if o.name == "bad")
    assert bad.status == "failed" and "BrokenProcessPool" in bad.detail


def test_an_output_folder_under_a_file_is_one_error_before_any_work(
    run_cli, tmp_path: Path
) -> None:
    blocker = tmp_path / "notes.txt"
    blocker.write_text("kept")
    status, _, err = run_cli("presets", "export", "--out", blocker / "videos")
    assert status == 2
    assert err.splitlines() == [
        f"afterimage-video: error: {blocker}: is a file, not a folder; it cannot hold an output"
    ]
    assert blocker.read_text() == "kept"


@pytest.mark.slow
@pytest.mark.parametrize(("jobs", "said"), [(1, "with 1 job,"), (2, "with 2 jobs,")])
def test_the_summary_line_counts_the_jobs(
    folder: Path, tmp_path: Path, jobs: int, said: str
) -> None:
    lines: list[str] = []
    export_presets(sorted(folder.glob("*.toml")), tmp_path / "v", jobs, False, lines.append)
    assert lines[0] == f"2 presets -> {tmp_path / 'v'}/: 2 to render {said} 0 up to date"


@pytest.mark.slow
def test_workers_start_before_planning_only_when_some_preset_surely_renders(
    folder: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # With no manifest in the folder (or --force) the workers start at once and load while
    # the presets are read; with every manifest there, nothing starts before planning shows
    # a job (here none: all up to date).
    started: list[int] = []
    real = batch.started_pool

    def counting(workers: int) -> object:
        started.append(workers)
        return real(workers)

    monkeypatch.setattr(batch, "started_pool", counting)
    out = tmp_path / "videos"
    presets = sorted(folder.glob("*.toml"))
    assert batch.surely_renders(presets, out, force=False)
    assert run(folder, out, jobs=2) == {"one": "written", "two": "written"}
    assert started == [2]
    assert not batch.surely_renders(presets, out, force=False)
    assert batch.surely_renders(presets, out, force=True)
    assert run(folder, out, jobs=2) == {"one": "up to date", "two": "up to date"}
    assert started == [2]
    (out / "two.json").unlink()
    assert run(folder, out, jobs=2) == {"one": "up to date", "two": "written"}
    assert started == [2, 2]
