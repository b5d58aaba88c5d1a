"""The command line run in-process, as the tests read it: its status and what it printed."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pytest

from afterimage_video.cli.main import main


def run_main(
    argv: Sequence[str | Path], capsys: pytest.CaptureFixture[str]
) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of one run; a SystemExit (argparse, --help) counts."""
    try:
        status = main([str(arg) for arg in argv])
    except SystemExit as exit_:
        status = int(exit_.code or 0)
    captured = capsys.readouterr()
    return status, captured.out, captured.err
