"""The command line: parses arguments, builds settings, calls the pipeline and writers.

Any :class:`AfterimageError` ends the run with exit status 2 and one
``afterimage-video: error: ...`` line, nothing written at the outputs; an
:class:`InternalError` (ffmpeg failed or crashed, an encoder broke a rule the
writers check) with status 1, its traceback, ``afterimage-video: internal
error: ...``, the command that failed and a request to report it.
"""

from __future__ import annotations

import errno
import os
import signal
import sys
from collections.abc import Sequence

from afterimage_video.cli.parser import Parser, VersionAction
from afterimage_video.cli.stopping import stop_line, stop_status
from afterimage_video.cli.table import BY_NAME, COMMANDS
from afterimage_video.cli.terminal import StdoutError, stdout_problem, tell
from afterimage_video.errors import AfterimageError, InternalError
from afterimage_video.printable import shortened_quotes
from afterimage_video.program import PROG

# Only what every command needs is imported here; each command's module is imported when
# the command runs (a render numpy and its shapes' readers, `rules list` none of them), so
# that --help, --version and the listings start in a blink (cli/table.py).


def build_parser(command: str | None = None) -> Parser:
    """The parser; given the `command` a run names, it holds that command alone (the run then
    need not build the others, nor import what their options bring in). A word that names no
    command (or none: the program's own --help) gets every command's name and help line for
    the help and the error that list them, and none of their options; with `command` None
    every command takes all its options."""
    parser = Parser(prog=PROG, description="Videos whose shapes are seen only in the afterimage.")
    parser.add_argument("--version", action=VersionAction)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    named = BY_NAME.get(command or "")
    for row in COMMANDS if named is None else (named,):
        added = commands.add_parser(row.name, help=row.help)
        if command is None or row is named:
            row.builder()(added)
    return parser


def _flush_stdout() -> None:
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        raise
    except OSError as error:
        raise StdoutError(stdout_problem(error)) from None


def main(argv: Sequence[str] | None = None) -> int:
    words = sys.argv[1:] if argv is None else argv
    # The first word that is no option names the command (the program's own options take
    # no value); only a render needs the render options, and the modules they bring in.
    command = next((word for word in words if not word.startswith("-")), "")
    parser = build_parser(command)
    args = parser.parse_args(argv)
    try:
        status = BY_NAME[args.command].runner()(args)
        _flush_stdout()  # here, so that a closed pipe or a full disk is met inside the try
    except BrokenPipeError:
        return _reader_gone()
    except AfterimageError as error:
        if isinstance(error, StdoutError):
            _stdout_to_null()
        tell(f"{PROG}: error: {error}")
        raise SystemExit(2) from None
    except InternalError as error:  # not the input's doing: a fault to report, status 1
        tell(error.report(PROG), keep_newlines=True)
        raise SystemExit(1) from None
    except OSError as error:
        if error.errno != errno.ENAMETOOLONG:
            raise
        # A name given (or written in a preset) longer than the system takes: looking it up
        # fails wherever it is first looked at, before the check that would name its key.
        name = shortened_quotes(repr(str(error.filename)))
        tell(f"{PROG}: error: {name}: file name too long for this system; give a shorter one")
        raise SystemExit(2) from None
    except KeyboardInterrupt as error:  # Ctrl-C, SIGTERM, SIGHUP: the writers have cleaned up
        tell(f"{PROG}: {stop_line(error)}")
        return stop_status(error)
    return status


def _reader_gone() -> int:
    """The reader of stdout left (as `| head` does): stop quietly, as other tools do.

    Stdout is pointed at the null device so that Python's own flush at exit does not
    fail a second time on the closed pipe.
    """
    _stdout_to_null()
    return 128 + signal.SIGPIPE


def _stdout_to_null() -> None:
    """Point stdout at the null device, so that Python's own flush at exit, of what is still
    buffered, does not fail a second time on a stream that cannot be written."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
