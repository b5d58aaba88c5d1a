"""The command line's first step: a Ctrl-C while the program is still loading."""

from __future__ import annotations

import builtins
import os
import pydoc
import signal
import subprocess
import sys
from collections.abc import Iterator
from typing import Any

import pytest
from clirun import run_main

from afterimage_video.cli import entry, stopping


@pytest.fixture
def handlers() -> Iterator[None]:
    """The test process's signal handlers as they were: a run in-process ends by ignoring
    SIGTERM, SIGHUP and SIGINT, and every process this one starts later would inherit that
    (a stand-in ffmpeg's `kill -TERM $$` in tests/output would then do nothing)."""
    saved = {signum: signal.getsignal(signum) for signum in stopping.STOPPING}
    yield
    for signum, handler in saved.items():
        signal.signal(signum, handler)


def test_ctrl_c_while_the_program_loads_is_one_line_and_status_130(
    handlers: None, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real_import = builtins.__import__

    def interrupted_import(name: str, *args: Any, **kwargs: Any) -> Any:
        # What a Ctrl-C during `from afterimage_video.cli.main import main` looks like:
        # numpy, Pillow and fontTools are loading when the signal arrives.
        if name == "afterimage_video.cli.main":
            raise KeyboardInterrupt
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", interrupted_import)
    assert entry.main(["--version"]) == 130
    captured = capsys.readouterr()
    assert (captured.out, captured.err) == ("", "afterimage-video: interrupted\n")


def run_python(code: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """`code` run by a fresh interpreter, its output as text."""
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)


def test_the_package_loads_without_numpy_until_a_name_is_used() -> None:
    code = (
        "import sys, afterimage_video.cli.entry\n"
        "print('numpy' in sys.modules)\n"
        "from afterimage_video import render, BUILTIN_RULE_SETS\n"
        "print('numpy' in sys.modules, callable(render), sorted(BUILTIN_RULE_SETS))\n"
    )
    result = run_python(code)
    assert result.stdout.splitlines() == [
        "False",
        "True True ['f1', 'f2', 'f3', 'f4', 'f5', 'f6']",
    ]


def test_an_unknown_name_is_an_attribute_error() -> None:
    import afterimage_video

    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = afterimage_video.nope  # type: ignore[attr-defined]


def test_dir_and_help_list_the_public_names() -> None:
    import afterimage_video

    assert set(afterimage_video.__all__) <= set(dir(afterimage_video))
    text = pydoc.plain(pydoc.render_doc(afterimage_video))
    assert "render(settings" in text and "class Geometry" in text


def test_star_import_gives_every_public_name() -> None:
    code = "from afterimage_video import *\nprint(callable(render), Geometry().square)\n"
    result = run_python(code)
    assert result.stdout == "True 25\n"


def test_python_m_runs_the_command_line() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "afterimage_video", "--version"], capture_output=True, text=True
    )
    assert (result.returncode, result.stdout.split()[0]) == (0, "afterimage-video")
    result = subprocess.run(
        [sys.executable, "-m", "afterimage_video"], capture_output=True, text=True
    )
    assert result.returncode == 2
    assert result.stderr.splitlines()[-1].startswith("afterimage-video: error: ")


@pytest.mark.parametrize(
    "argv",
    [
        ["rules", "show", "f6", "--json"],  # printed, still in the buffer when the run ends
        ["--help"],  # argparse's SystemExit(0)
        ["rules", "show", "nope"],  # an error: status 2 and its line
        ["render", "--nope"],  # argparse's error: status 2
    ],
)
def test_the_command_ends_with_the_runs_status_and_all_it_printed(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    # The command ends its process without Python's tear-down: what the run printed must
    # still reach the pipes whole, with the status the run gave.
    expected = run_main(argv, capsys)
    command = [sys.executable, "-m", "afterimage_video", *argv]
    result = subprocess.run(command, capture_output=True, text=True)
    assert (result.returncode, result.stdout, result.stderr) == expected
    assert expected[1] or expected[2]


def test_the_command_leaves_numpys_blas_one_thread_unless_told() -> None:
    code = (
        "import os, sys\n"
        "from afterimage_video.cli import entry\n"
        "entry.main = lambda: print(os.environ['OPENBLAS_NUM_THREADS']) or 0\n"
        "entry.command()\n"
    )
    result = run_python(code)
    assert (result.returncode, result.stdout) == (0, "1\n")
    result = run_python(code, env={**os.environ, "OPENBLAS_NUM_THREADS": "2"})
    assert (result.returncode, result.stdout) == (0, "2\n")
