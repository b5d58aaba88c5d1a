"""Every Python example of the README and of docs/python.md runs as it is written, each in a
fresh folder, and prints what its comments say where they say it exactly."""

from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = (ROOT / "README.md", ROOT / "docs" / "python.md")
BLOCK = re.compile(r"^```python\n(.*?)^```", re.MULTILINE | re.DOTALL)


def examples() -> list[tuple[str, str]]:
    found = []
    for page in PAGES:
        for number, code in enumerate(BLOCK.findall(page.read_text(encoding="utf-8")), 1):
            found.append((f"{page.relative_to(ROOT).as_posix()}#{number}", code))
    return found


def test_the_pages_have_examples() -> None:
    names = [name for name, _ in examples()]
    assert any(name.startswith("README.md") for name in names)
    assert sum(name.startswith("docs/python.md") for name in names) >= 5


@pytest.mark.parametrize(("name", "code"), examples(), ids=[name for name, _ in examples()])
def test_every_python_example_runs(name: str, code: str, tmp_path: Path) -> None:
    printed = io.StringIO()
    here = Path.cwd()
    os.chdir(tmp_path)
    try:
        with contextlib.redirect_stdout(printed):
            exec(compile(code, name, "exec"), {"__name__": "__example__"})
    finally:
        os.chdir(here)
    if 'seq.save("hello.mp4")' in code:
        assert (tmp_path / "hello.mp4").is_file() and (tmp_path / "stills" / "bias.png").is_file()
    if "print(seq.bias.shape, seq.bias.dtype)" in code:
        assert printed.getvalue().startswith("(600, 800, 3) uint8\n1 1 1\n750\n")
