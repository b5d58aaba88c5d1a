"""Grey renders are what they were before colour existed: every shipped preset's stills
and manifest, byte for byte.

tests/golden/grey-presets.json was written by tools/grey_hashes.py with the package
of main first on the path (at ac46997, before colour renders; the same again at
408da8f, and at 8a93c86 and e6ed8de, main after the split into folders, when colour was merged
onto it); this test renders the presets with the package as it is now and compares.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from afterimage_video.sequences.catalogue import packaged_presets_dir, preset_files

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "grey-presets.json"
TOOL = Path(__file__).resolve().parents[2] / "tools" / "grey_hashes.py"


def test_every_shipped_grey_preset_is_in_the_table() -> None:
    table = json.loads(GOLDEN.read_text("utf-8"))
    grey = {path.stem for path in preset_files(packaged_presets_dir()) if "colour" not in path.stem}
    assert grey == set(table)


@pytest.mark.slow
def test_grey_presets_render_byte_for_byte_as_before_colour() -> None:
    spec = importlib.util.spec_from_file_location("grey_hashes", TOOL)
    assert spec is not None and spec.loader is not None
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    table = json.loads(GOLDEN.read_text("utf-8"))
    now = {name: entry for name, entry in tool.preset_hashes().items() if name in table}
    assert now == table
