"""Debian's chromium as the browser tests launch it (tests/conftest.py, tests/web/conftest.py)."""

from __future__ import annotations

import shutil

import pytest

# No traffic but the tests' own: no background requests to anyone's servers.
CHROMIUM_FLAGS = ["--no-sandbox", "--disable-background-networking"]


def chromium_executable() -> str:
    executable = shutil.which("chromium")
    if executable is None:
        pytest.fail("the browser tests need Debian's chromium: apt-get install chromium")
    return executable
