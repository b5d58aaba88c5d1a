"""One ffmpeg process fed through its stdin, closed in every case, its failure in words.

Every run's end is read by :func:`ffmpeg_failure`. ffmpeg is only ever given
what this program made (raw pictures, coded frames, its own options), so a run
that fails is a fault to report, an :class:`~afterimage_video.errors.InternalError`
that carries the command: ffmpeg refused what it was given, crashed (a signal),
or was killed. The exceptions are what the user can change: a file or folder
that cannot be written (a full disk, a permission), memory that runs out, or an
ffmpeg (named by IMAGEIO_FFMPEG_EXE) that lacks an option or encoder; those are
an :class:`~afterimage_video.errors.OutputError`. Either is told in the line of
ffmpeg's error output that says why, not the "Nothing was written into output
file" that follows it.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import signal
import subprocess
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO

from afterimage_video.errors import InternalError, OutputError

# The lines ffmpeg adds after the one that says what went wrong (ffmpeg 5 to 8).
_FOLLOW_ON = re.compile(
    r"Nothing was written into output file.*|Conversion failed!|Could not open encoder before EOF"
    r"|Task finished with error code.*|Terminating thread with return code.*"
    r"|Error opening output files?(?: \S.*\.|:.*)|Error while (?:opening encoder|filtering).*"
    r"|Exiting normally.*"
)
_SOURCE = re.compile(r"^(?:\[[^\]]*\] *)+")  # "[vost#0:0/ffv1 @ 0x55...] [enc:ffv1 @ ...] "
_CRASHES = {signal.SIGSEGV, signal.SIGBUS, signal.SIGILL, signal.SIGFPE, signal.SIGABRT}
# The system's reasons (ffmpeg prints strerror's words) that a user can do something about.
_SYSTEM_REASONS = tuple(
    os.strerror(code)
    for code in (
        errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EACCES, errno.EPERM, errno.EROFS,
        errno.ENOENT, errno.ENOTDIR, errno.EISDIR, errno.EIO, errno.ENOMEM, errno.EMFILE,
        errno.ENFILE,
    )
)  # fmt: skip
# An ffmpeg build without an option or encoder that this program uses (another ffmpeg does).
_LACKS = re.compile(r"Unrecognized option|Option \S+ not found|Unknown encoder|Encoder not found")


def ffmpeg_failure(
    command: Sequence[str], status: int, errors: bytes, doing: str, path: Path | None = None
) -> Exception:
    """The error of an ffmpeg run that ended with `status` (a negative one: killed by that
    signal) while `doing` something, for `path` where one is named."""
    where = "" if path is None else f"{path}: "
    if status >= 0:
        reason = ffmpeg_reason(errors, status)
        told = f"{where}ffmpeg failed while {doing}: {reason}"
        if _user_can_fix(errors):
            return OutputError(told)
        return InternalError(told, command)
    number = -status
    try:
        name = signal.Signals(number).name
    except ValueError:
        name = f"signal {number}"
    if number in _CRASHES:
        what = f"ffmpeg crashed ({name}, {signal.strsignal(number)}) while {doing}"
    elif number == signal.SIGKILL:
        what = f"ffmpeg was killed ({name}) while {doing}, as when memory runs out"
    else:
        what = f"ffmpeg was stopped by {name} while {doing}"
    return InternalError(f"{where}{what}", command)


def _user_can_fix(errors: bytes) -> bool:
    """Whether ffmpeg's error output says it failed for a reason outside what it was given:
    a file it could not write, memory, or an option or encoder that its build lacks."""
    said = errors.decode(errors="replace")
    return any(reason in said for reason in _SYSTEM_REASONS) or bool(_LACKS.search(said))


def ffmpeg_reason(errors: bytes, status: int) -> str:
    """The line of ffmpeg's error output that says why it failed: the first that is not one
    of the lines it adds after it (else its first), its "[encoder @ 0x...]" source left out;
    the exit status where it said nothing."""
    lines = [_SOURCE.sub("", line).strip() for line in errors.decode(errors="replace").splitlines()]
    lines = [line for line in lines if line]
    if not lines:
        return f"exit status {status}, no message"
    return next((line for line in lines if not _FOLLOW_ON.fullmatch(line)), lines[0])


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
                raise InternalError("ffmpeg has no input pipe", command)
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
            raise ffmpeg_failure(command, status, _written(errors), doing, path)


def run_ffmpeg(command: Sequence[str], data: bytes | None, what: str) -> bytes:
    """Run ffmpeg on `data` in memory (None: no input); its output, or an error saying
    `what` failed."""
    try:
        result = subprocess.run(list(command), input=data, capture_output=True, check=False)
    except OSError as error:
        message = f"cannot run ffmpeg ({command[0]}): {error.strerror}"
        raise OutputError(message) from None
    if result.returncode != 0:
        raise ffmpeg_failure(command, result.returncode, result.stderr, what)
    output: bytes = result.stdout
    return output


def run_on_piped_inputs(
    command_for: Callable[[Sequence[str]], Sequence[str]],
    inputs: Sequence[Callable[[], bytes]],
    what: str,
) -> list[str]:
    """Run ffmpeg on inputs it reads from pipes (`command_for` gets their names), each input
    made and written only once ffmpeg runs, so that it starts while they are being made;
    the command that ran, for an error about its output.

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
        writers = [_stdin(process, command), *(open(write, "wb") for _, write in pipes)]  # noqa: SIM115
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
            raise ffmpeg_failure(command, status, _written(errors), what)
    return command


def _end(process: subprocess.Popen[bytes]) -> None:
    """Kill the process if it still runs (feeding stopped early: an error, Ctrl-C)."""
    if process.poll() is None:
        process.kill()
        process.wait()


def _written(errors: IO[bytes]) -> bytes:
    """What ffmpeg wrote to its standard error (a file)."""
    errors.seek(0)
    return errors.read()


def _stdin(process: subprocess.Popen[bytes], command: Sequence[str]) -> IO[bytes]:
    if process.stdin is None:  # cannot happen with stdin=PIPE; narrows the type
        raise InternalError("ffmpeg has no input pipe", command)
    return process.stdin
