"""All-or-nothing writes: errors name the user's file, failed runs leave no folders, no clashes."""

from __future__ import annotations

import errno
import os
import re
import signal
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from afterimage_video.errors import InputError, OutputError
from afterimage_video.output.export.atomic import check_distinct, temporary_path, write_all


def write_text(path: Path) -> None:
    path.write_text("done")


def disk_full(path: Path) -> None:
    """What a full disk does to a writer: an OSError that names no file."""
    path.write_text("half")
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def onto_dev_full(path: Path) -> None:
    """A real write that fails for want of space: /dev/full refuses every byte."""
    with open("/dev/full", "wb") as full:
        full.write(b"x" * 100_000)
        full.flush()


def test_a_full_disk_is_reported_against_the_target(tmp_path: Path) -> None:
    target = tmp_path / "clip.mp4"
    for writer in (disk_full, onto_dev_full):
        with pytest.raises(OutputError) as caught:
            write_all({tmp_path / "first.json": write_text, target: writer})
        assert str(caught.value) == f"{target}: cannot write: No space left on device"
        assert sorted(tmp_path.iterdir()) == []


def test_an_error_about_the_temporary_file_names_the_target(tmp_path: Path) -> None:
    target = tmp_path / "clip.mp4"

    def failing_writer(path: Path) -> None:
        raise OutputError(f"{path}: ffmpeg failed while muxing: {path}: Invalid argument")

    with pytest.raises(OutputError) as caught:
        write_all({target: failing_writer})
    assert str(caught.value) == (
        f"{target}: ffmpeg failed while muxing: {target}: Invalid argument"
    )


def test_an_error_that_names_no_file_gets_the_target_in_front(tmp_path: Path) -> None:
    target = tmp_path / "clip.mp4"

    def failing_writer(path: Path) -> None:
        raise OutputError("the encoder gave up")

    with pytest.raises(OutputError, match=f"^{target}: the encoder gave up$"):
        write_all({target: failing_writer})


def test_an_unwritable_place_is_named_as_the_user_gave_it() -> None:
    # /proc takes no new files; as root the folder looks writable, so the write itself fails.
    target = Path("/proc/afterimage-test.png")
    with pytest.raises(OutputError) as caught:
        write_all({target: write_text})
    message = str(caught.value)
    assert "partial" not in message
    if os.access("/proc", os.W_OK):
        assert message.startswith(f"{target}: cannot write: ")
    else:
        assert message == "/proc: output folder is not writable"


def test_a_failed_run_removes_the_folders_it_made_and_only_those(tmp_path: Path) -> None:
    kept = tmp_path / "kept"
    kept.mkdir()
    shared = tmp_path / "shared"
    outputs = {
        tmp_path / "new" / "deep" / "a.png": write_text,
        kept / "b.png": write_text,
        shared / "c.png": write_text,
        tmp_path / "other" / "d.png": disk_full,
    }

    def someone_else_writes_into_shared(path: Path) -> None:
        (shared / "theirs.txt").write_text("not ours to remove")
        write_text(path)

    outputs[shared / "c.png"] = someone_else_writes_into_shared
    with pytest.raises(OutputError):
        write_all(outputs)
    assert sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*")) == [
        "kept",
        "shared",
        "shared/theirs.txt",
    ]


def test_a_successful_run_keeps_its_new_folders(tmp_path: Path) -> None:
    target = tmp_path / "new" / "deep" / "a.png"
    write_all({target: write_text})
    assert target.read_text() == "done"
    assert not temporary_path(target).exists()


def test_two_spellings_of_one_file_are_refused_before_anything_is_written(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    first, second = tmp_path / "x.png", tmp_path / "sub" / ".." / "x.png"
    with pytest.raises(InputError) as caught:
        write_all({first: write_text, second: write_text})
    assert str(caught.value) == (
        f"{first} (output) and {second} (output) are the same file; give them different names"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sub"]


def test_roles_are_named_in_a_clash(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    named = [("still bias.png", Path("st/bias.png")), ("sheet", tmp_path / "st" / "bias.png")]
    with pytest.raises(InputError) as caught:
        check_distinct(named)
    assert str(caught.value) == (
        f"st/bias.png (still bias.png) and {tmp_path}/st/bias.png (sheet) are the same file;"
        " give them different names"
    )
    link = tmp_path / "link.png"
    link.symlink_to(tmp_path / "real.png")
    with pytest.raises(InputError, match=r"real.png \(sheet\) and .*link.png \(manifest\)"):
        check_distinct([("sheet", tmp_path / "real.png"), ("manifest", link)])
    check_distinct([("sheet", tmp_path / "a.png"), ("manifest", tmp_path / "a.json")])


def test_a_file_where_the_output_folder_should_be_is_named(tmp_path: Path) -> None:
    # Writing beside the target fails (the temporary file's folder is a file); the error
    # must name that file, and removing the never-made temporary file must not hide it.
    blocker = tmp_path / "rules.toml"
    blocker.write_text("kept")
    with pytest.raises(OutputError) as caught:
        write_all({tmp_path / "a.json": write_text, blocker / "clip.mp4": write_text})
    assert str(caught.value) == f"{blocker}: is a file, not a folder; it cannot hold an output"
    assert blocker.read_text() == "kept"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rules.toml"]


def test_a_temporary_file_that_cannot_be_removed_does_not_hide_the_error(
    tmp_path: Path,
) -> None:
    target = tmp_path / "sub" / "clip.mp4"

    def writer_removing_its_folder(path: Path) -> None:
        # The folder vanishes and a file takes its place: unlinking the temporary file
        # then fails with NotADirectoryError.
        path.parent.rmdir()
        path.parent.write_text("not a folder")
        raise OutputError("the encoder gave up")

    with pytest.raises(OutputError, match="the encoder gave up"):
        write_all({target: writer_removing_its_folder})


def test_an_output_inside_a_file_is_an_output_error(tmp_path: Path) -> None:
    blocker = tmp_path / "notes.txt"
    blocker.write_text("a file, not a folder")
    for target in (blocker / "clip.mp4", blocker / "sub" / "clip.mp4"):
        with pytest.raises(OutputError) as caught:
            write_all({target: write_text})
        assert str(caught.value).startswith(f"{blocker}")
        assert "Not a directory" in str(caught.value) or "not a folder" in str(caught.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]
    assert blocker.read_text() == "a file, not a folder"


KILLED_MID_WRITE = """
import os, signal, sys
from pathlib import Path
from afterimage_video.output.export.atomic import write_all

def half_then_killed(path: Path) -> None:
    path.write_text("half")
    os.kill(os.getpid(), signal.SIGKILL)

write_all({Path(sys.argv[1]): half_then_killed})
"""


def test_a_temporary_file_left_by_a_killed_run_is_removed_by_the_next(tmp_path: Path) -> None:
    target = tmp_path / "clip.mp4"
    target.write_text("earlier good output")
    killed = subprocess.run([sys.executable, "-c", KILLED_MID_WRITE, str(target)], check=False)
    assert killed.returncode == -signal.SIGKILL
    stale, kept = sorted(p.name for p in tmp_path.iterdir())
    assert re.fullmatch(r"\.clip\.partial-[0-9]+\.mp4", stale) and kept == "clip.mp4"
    assert target.read_text() == "earlier good output"
    running = tmp_path / f".clip.partial-{os.getppid()}.mp4"  # a live run's: not ours to touch
    running.write_text("still being written")
    write_all({target: write_text})
    assert target.read_text() == "done"
    assert sorted(p.name for p in tmp_path.iterdir()) == [running.name, "clip.mp4"]


def test_an_output_where_a_fifo_stands_is_refused_and_the_fifo_kept(tmp_path: Path) -> None:
    fifo = tmp_path / "clip.json"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match=r"clip\.json: is a FIFO, a device or a socket, not a"):
        write_all({fifo: lambda path: path.write_text("{}")})
    assert stat.S_ISFIFO(fifo.lstat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.json"]
