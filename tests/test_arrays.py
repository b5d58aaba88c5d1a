"""The array types are named once, in afterimage_video/arrays.py, and cost nothing to import."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import afterimage_video

PACKAGE = Path(afterimage_video.__file__).resolve().parent


def spelled_out_aliases(path: Path) -> list[str]:
    """Names that a module binds to an ndarray type of its own (X = np.ndarray[...])."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        value = node.value if isinstance(node, ast.Assign | ast.AnnAssign) else None
        if isinstance(value, ast.Subscript) and "ndarray" in ast.unparse(value.value):
            found.append(ast.unparse(node).split("=")[0].strip())
    return found


def test_no_module_but_arrays_names_an_array_type_of_its_own() -> None:
    named = {
        str(path.relative_to(PACKAGE)): names
        for path in PACKAGE.rglob("*.py")
        if path.name != "arrays.py" and (names := spelled_out_aliases(path))
    }
    assert named == {}


def test_the_array_types_load_no_numpy() -> None:
    """A module that names an image type (the timeline's, the pages' plans) loads no numpy."""
    code = "import sys, afterimage_video.arrays; print('numpy' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"
