"""The command line's first step: a Ctrl-C while the program is still loading."""

from __future__ import annotations

import builtins
import subprocess
import sys
from typing import Any

import pytest

from afterimage_video import entry


def test_ctrl_c_while_the_program_loads_is_one_line_and_status_130(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real_import = builtins.__import__

    def interrupted_import(name: str, *args: Any, **kwargs: Any) -> Any:
        # What a Ctrl-C during `from .cli import main` looks like: numpy, Pillow and
        # fontTools are loading when the signal arrives.
        if name == "cli" and args and args[0].get("__name__") == "afterimage_video.entry":
            raise KeyboardInterrupt
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", interrupted_import)
    assert entry.main(["--version"]) == 130
    captured = capsys.readouterr()
    assert (captured.out, captured.err) == ("", "afterimage-video: interrupted\n")


def test_the_package_loads_without_numpy_until_a_name_is_used() -> None:
    code = (
        "import sys, afterimage_video.entry\n"
        "print('numpy' in sys.modules)\n"
        "from afterimage_video import render, BUILTIN_RULE_SETS\n"
        "print('numpy' in sys.modules, callable(render), sorted(BUILTIN_RULE_SETS))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.stdout.splitlines() == [
        "False",
        "True True ['f1', 'f2', 'f3', 'f4', 'f5', 'f6']",
    ]


def test_an_unknown_name_is_an_attribute_error() -> None:
    import afterimage_video

    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = afterimage_video.nope  # type: ignore[attr-defined]
