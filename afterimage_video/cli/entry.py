"""The command line's first step: catch the signals that stop a run, load the program, and
end quietly on a Ctrl-C (or SIGTERM, SIGHUP) even while it is still loading (numpy, Pillow
and fontTools take a few tenths of a second)."""

from __future__ import annotations

import gc
import sys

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
