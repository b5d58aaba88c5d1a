"""The command line's first step: catch the signals that stop a run, load the program, and
end quietly on a Ctrl-C (or SIGTERM, SIGHUP) even while it is still loading (numpy, Pillow
and fontTools take a few tenths of a second)."""

from __future__ import annotations

import gc
import os
import sys
from typing import NoReturn

try:  # Python's own Ctrl-C handler is in force until install() below replaces it
    import contextlib
    from collections.abc import Sequence

    from afterimage_video.cli.stopping import (
        ignore_stops,
        install,
        received,
        stop_line,
        stop_status,
    )
    from afterimage_video.program import PROG
except KeyboardInterrupt:
    sys.stderr.write("afterimage-video: interrupted\n")
    raise SystemExit(130) from None


def command() -> NoReturn:
    """What `afterimage-video` and `python -m afterimage_video` run: :func:`main`, and then
    the process ends at once.

    Python's own ending frees every object of every module loaded (numpy's and Pillow's
    among them) and takes some 50 ms, a fifth of a small render, doing nothing a finished
    run needs: its files are closed and renamed into place, its ffmpeg processes waited for
    and its worker pools shut down. So once the standard streams are flushed the process
    exits without it. A bug's traceback, and a stream that cannot be flushed, still take
    Python's own way out, which reports them.
    """
    # numpy's OpenBLAS starts a thread per core as it loads, each spinning for a while: on
    # two cores a tenth of a second of the other core, which ffmpeg (or an export's other
    # worker) would have. Nothing here multiplies matrices large enough to gain from them.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    try:
        status = main()
    except SystemExit as stop:
        if stop.code is not None and not isinstance(stop.code, int):
            raise  # a message to print: Python's exit prints it
        status = stop.code or 0
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except OSError:
        sys.exit(status)
    os._exit(status)


def main(argv: Sequence[str] | None = None) -> int:
    # A run is short and makes few reference cycles, while loading numpy and the package
    # makes hundreds of thousands of objects that the cycle collector would walk again and
    # again: some 5% of a small render. Arrays are freed by reference counting either way.
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _run(argv)
    finally:
        if collecting:
            gc.enable()


def _run(argv: Sequence[str] | None) -> int:
    try:
        install()
        try:
            from afterimage_video.cli.main import main as run

            return run(argv)
        except Exception:  # a stop that an import turned into another exception
            stop = received()
            if stop is None:
                raise
            return _stopped(stop)
        except KeyboardInterrupt as error:  # while loading, or parsing (which loads more)
            return _stopped(error)
    finally:
        ignore_stops()  # the run is over: a late signal must not raise while Python exits


def _stopped(error: KeyboardInterrupt) -> int:
    with contextlib.suppress(OSError):  # a closed terminal cannot be told
        print(f"{PROG}: {stop_line(error)}", file=sys.stderr)
    return stop_status(error)
