"""One ffmpeg process fed through its stdin, closed in every case, its failure in words."""

from __future__ import annotations

import contextlib
import os
import subprocess
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO

from afterimage_video.errors import OutputError


def run_fed(
    command: Sequence[str],
    feed: Callable[[IO[bytes]], None],
    path: Path,
    doing: str = "muxing",
) -> None:
    """Run `command`, hand its stdin to `feed`, and wait; a failure names `path` and what
    ffmpeg was `doing`.

    The process is killed if feeding stops early (an error, Ctrl-C), so no
    ffmpeg outlives the run; its stderr goes to a file, not a pipe that could fill.
    """
    with tempfile.TemporaryFile() as errors:
        process = subprocess.Popen(list(command), stdin=subprocess.PIPE, stderr=errors)
        try:
            stdin = process.stdin
            if stdin is None:  # cannot happen with stdin=PIPE; narrows the type
                raise OutputError("ffmpeg has no input pipe")
            try:
                feed(stdin)
            finally:
                stdin.close()
            status = process.wait()
        except BrokenPipeError:
            status = process.wait()
        finally:
            _end(process)
        if status != 0:
            message = f"{path}: ffmpeg failed while {doing}: {_last_words(errors, status)}"
            raise OutputError(message)


def run_ffmpeg(command: Sequence[str], data: bytes | None, what: str) -> bytes:
    """Run ffmpeg on `data` in memory (None: no input); its output, or an error saying
    `what` failed."""
    try:
        result = subprocess.run(list(command), input=data, capture_output=True, check=False)
    except OSError as error:
        message = f"cannot run ffmpeg ({command[0]}): {error.strerror}"
        raise OutputError(message) from None
    if result.returncode != 0:
        detail = result.stderr.decode(errors="replace").strip().splitlines()
        message = f"ffmpeg failed while {what}: {detail[-1] if detail else 'no message'}"
        raise OutputError(message)
    output: bytes = result.stdout
    return output


def run_on_piped_inputs(
    command_for: Callable[[Sequence[str]], Sequence[str]],
    inputs: Sequence[Callable[[], bytes]],
    what: str,
) -> None:
    """Run ffmpeg on inputs it reads from pipes (`command_for` gets their names), each input
    made and written only once ffmpeg runs, so that it starts while they are being made.

    ffmpeg opens its inputs in order and reads the first picture of each as it
    opens it, so the pipes are written one after the other, each closed when
    written. A failure says `what` failed, in ffmpeg's last words.
    """
    pipes = [os.pipe() for _ in inputs[1:]]
    names = ["pipe:0", *(f"pipe:{read}" for read, _ in pipes)]
    command = list(command_for(names))
    writers: list[IO[bytes]] = []
    with tempfile.TemporaryFile() as errors:
        try:
            process = subprocess.Popen(
                command, stdin=subprocess.PIPE, stderr=errors, pass_fds=[r for r, _ in pipes]
            )
        except OSError as error:
            for descriptor in (d for pipe in pipes for d in pipe):
                os.close(descriptor)
            message = f"cannot run ffmpeg ({command[0]}): {error.strerror}"
            raise OutputError(message) from None
        for read, _ in pipes:
            os.close(read)  # the child holds them now
        writers = [_stdin(process), *(open(write, "wb") for _, write in pipes)]  # noqa: SIM115
        try:
            for writer, make in zip(writers, inputs, strict=True):
                # A pipe that breaks means ffmpeg stopped: its status says why.
                with contextlib.suppress(BrokenPipeError), writer:
                    writer.write(make())
            status = process.wait()
        finally:
            for writer in writers:
                with contextlib.suppress(OSError):
                    writer.close()
            _end(process)
        if status != 0:
            raise OutputError(f"ffmpeg failed while {what}: {_last_words(errors, status)}")


def _end(process: subprocess.Popen[bytes]) -> None:
    """Kill the process if it still runs (feeding stopped early: an error, Ctrl-C)."""
    if process.poll() is None:
        process.kill()
        process.wait()


def _last_words(errors: IO[bytes], status: int) -> str:
    """ffmpeg's last line on its standard error (a file), or its status if it said nothing."""
    errors.seek(0)
    detail = errors.read().decode(errors="replace").strip().splitlines()
    return detail[-1] if detail else str(status)


def _stdin(process: subprocess.Popen[bytes]) -> IO[bytes]:
    if process.stdin is None:  # cannot happen with stdin=PIPE; narrows the type
        raise OutputError("ffmpeg has no input pipe")
    return process.stdin
