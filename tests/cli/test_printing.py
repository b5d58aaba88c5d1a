"""What the tool prints: a stream that cannot be written is one error line, and text from
files reaches the terminal with its control characters escaped."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest
from errorlines import the_error_line

import afterimage_video
from afterimage_video.printable import excerpt, printable, shortened_quotes

FULL = Path("/dev/full")


def _run_into(stdout: Path, *argv: str) -> subprocess.CompletedProcess[str]:
    with stdout.open("w") as sink:
        command = [sys.executable, "-m", "afterimage_video", *argv]
        return subprocess.run(command, stdout=sink, stderr=subprocess.PIPE, text=True, check=False)


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv", [("rules", "show", "f1"), ("rules", "show", "f6", "--json"), ("presets", "list")]
)
def test_a_full_disk_at_stdout_is_exit_2_and_one_line(argv: tuple[str, ...]) -> None:
    result = _run_into(FULL, *argv)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert the_error_line(result.stderr) == (
        "afterimage-video: error: standard output: cannot write: No space left on device"
    )
    assert len(result.stderr.splitlines()) == 1


def test_control_characters_are_escaped_and_newlines_kept_only_when_asked() -> None:
    text = "a\x1b[31mb\x07c\rd\u202ee\x9bf\ng"
    assert printable(text) == "a\\x1b[31mb\\x07c\\x0dd\\u202ee\\u009bf\\x0ag"
    assert printable(text, keep_newlines=True) == "a\\x1b[31mb\\x07c\\x0dd\\u202ee\\u009bf\ng"
    # Letters of any script, joiners and tabs' neighbours are left alone.
    assert printable("שלום سلام Zoë\u200d") == "שלום سلام Zoë\u200d"


def test_an_excerpt_is_short_and_printable() -> None:
    assert excerpt("x" * 100) == repr("x" * 40 + "...")
    assert excerpt("\x1b]0;title\x07") == "'\\x1b]0;title\\x07'"


def test_a_preset_title_with_escapes_reaches_presets_list_escaped(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    (tmp_path / "evil.toml").write_text(
        'title = "ok \\u001b]0;owned\\u0007 \\u001b[2J\\u202eright"\ntargets = [{text = "hi"}]\n',
        encoding="utf-8",
    )
    status, out, _ = run_cli("presets", "list", "--dir", tmp_path)
    assert status == 0
    assert out == "evil  ok \\x1b]0;owned\\x07 \\x1b[2J\\u202eright\n"
    assert "\x1b" not in out and "\x07" not in out


def test_an_error_about_a_file_with_controls_in_its_name_is_escaped(
    tmp_path: Path, run_cli
) -> None:  # type: ignore[no-untyped-def]
    name = tmp_path / "a\x1b[31mb.svg"
    status, _, err = run_cli("render", "--svg", name, "-o", tmp_path / "x.json")
    assert status == 2
    line = the_error_line(err)
    assert "\x1b" not in line and "a\\x1b[31mb.svg" in line


def test_apostrophes_are_no_quotes_to_shorten() -> None:
    note = (
        "viewing 113@50 (scale 0.961 of the paper's 98 dpi at 60 cm): squares 24 px, blur 12"
        " px, the hairlines' 38 px long and the crosshair's edge 3 px, as the paper's figures"
    )
    assert shortened_quotes(note) == note
    assert shortened_quotes(f"key 'k': '{'x' * 81}' is not") == (
        f"key 'k': '{'x' * 40}...' (81 characters) is not"
    )
    assert shortened_quotes(f"'{'x' * 80}'") == f"'{'x' * 80}'"  # 80 and fewer stay whole


def test_arguments_quoted_by_the_parser_are_escaped(run_cli) -> None:  # type: ignore[no-untyped-def]
    status, _, err = run_cli("render", "\x1b]0;owned\x07", "\x1b[2J", "--text", "hi")
    assert status == 2
    line = the_error_line(err)
    assert "\x1b" not in err and "\x07" not in err
    assert line.endswith("unrecognized arguments: \\x1b[2J")


def _print_calls(path: Path) -> list[int]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [
        node.lineno
        for node in ast.walk(tree)
        if isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id == "print"
    ]


# The modules that may call print: the one that escapes all the command line prints, the
# entry's line for a stop while loading (the tool's own words only), and the font builder, a
# developer's tool outside the command line, which escapes what it prints itself.
PRINTERS = {"cli/terminal.py", "cli/entry.py", "shapes/text/fontbuild.py"}


def test_all_terminal_output_goes_through_the_one_escaping_function() -> None:
    package = Path(afterimage_video.__file__).parent
    printing = {
        path.relative_to(package).as_posix() for path in package.rglob("*.py") if _print_calls(path)
    }
    assert printing == PRINTERS
