"""Bad input: exit 2, one `afterimage-video: error:` line, nothing written, nothing clobbered."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["--text", "hi", "--rules", "f9"], "'f9'"),
        (["--text", "hi", "--blur", "30"], "blur 30"),
        (["--text", "hi", "--size", "800by600"], "'800by600'"),
        (["--text", "hi", "--font", "no-such-font.ttf"], "no-such-font.ttf"),
        (["--text", "hi", "--rules", "missing-rules.toml"], "missing-rules.toml"),
        (["--rules", "f6"], "--text"),
        (["--text", "hi", "--square", "0"], "square size 0"),
    ],
)
def test_bad_input_exits_2_with_one_error_line_and_writes_nothing(
    run_cli, tmp_path: Path, argv: list[str], named: str
) -> None:
    out = tmp_path / "out" / "clip.mp4"
    status, _, err = run_cli("render", *argv, "--stills", tmp_path / "stills", "-o", out)
    assert status == 2
    last = err.strip().splitlines()[-1]
    assert last.startswith("afterimage-video: error: ")
    assert named in last
    assert "Traceback" not in err
    assert not (tmp_path / "stills").exists() or not any((tmp_path / "stills").iterdir())
    assert not out.with_suffix(".json").exists()


def test_a_failed_run_leaves_an_earlier_output_as_it_was(run_cli, tmp_path: Path) -> None:
    earlier = tmp_path / "clip.json"
    earlier.write_text("earlier good output")
    status, _, _ = run_cli("render", "--text", "hi", "--rules", "f9", "-o", tmp_path / "clip.mp4")
    assert status == 2
    assert earlier.read_text() == "earlier good output"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.json"]


def test_argparse_errors_use_the_same_form() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "afterimage_video", "render", "--seed", "many"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 2
    assert result.stderr.strip().splitlines()[-1].startswith("afterimage-video: error: ")
    assert "'many'" in result.stderr


def test_nothing_to_write_is_an_error(run_cli) -> None:
    status, _, err = run_cli("render", "--text", "hi")
    assert status == 2
    assert "give -o OUT and/or --stills DIR" in err


@pytest.mark.parametrize("option", ["-o", "--stills", "--sheet"])
def test_an_output_under_a_file_is_one_error_line(run_cli, tmp_path: Path, option: str) -> None:
    blocker = tmp_path / "taken"
    blocker.write_text("a file")
    name = {"-o": "clip.mp4", "--stills": "", "--sheet": "sheet.png"}[option]
    status, _, err = run_cli("render", "--text", "hi", option, blocker / name if name else blocker)
    assert status == 2
    assert err.strip().splitlines() == [
        f"afterimage-video: error: {blocker}: is a file, not a folder; give an output folder"
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]
