"""The package's folders are its data flow: one subpackage a stage, each importing only from
the stages before it, no import cycle (imports inside functions and those only a type checker
reads count), no folder of more than 12 modules, no module over 600 lines."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import afterimage_video
from afterimage_video.sequences.batch import code_sources

PACKAGE = Path(afterimage_video.__file__).resolve().parent
ROOT = PACKAGE.parent
# The stages in the order the data flows; the top level holds the shared leaves.
STAGES = (
    "",
    "shapes",
    "rules",
    "rendering",
    "perception",
    "output",
    "sequences",
    "web",
    "api",
    "studio",
    "cli",
)
# shapes and rules are side by side: neither needs the other.
SIDE_BY_SIDE = {frozenset({"shapes", "rules"})}
MAX_LOOSE_MODULES = 8
# A folder is one job: past a dozen modules it is doing several, and `ls` no longer says which.
MAX_FOLDER_MODULES = 12
MAX_LINES = 600


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


MODULES = {module_name(path): path for path in PACKAGE.rglob("*.py")}


def stage_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 2 or (len(parts) == 2 and parts[1] in STAGES) else ""


def imported_modules(path: Path) -> set[str]:
    """The package's modules that `path` imports when it runs, in functions too."""
    found = set()
    tree = ast.parse(path.read_text("utf-8"))
    # Imports only a type checker runs (`if TYPE_CHECKING:`) count too: a type that a module
    # names ties it to its home as an import does, and a cycle of them is one to undo.
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            message = f"{path}: relative import; import by the full name"
            raise AssertionError(message)
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("afterimage_video"):
            for alias in node.names:
                candidate = f"{node.module}.{alias.name}"
                found.add(candidate if candidate in MODULES else str(node.module))
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("afterimage_video"))
    return found - {"afterimage_video"}


IMPORTS = {name: imported_modules(path) - {name} for name, path in MODULES.items()}


def test_the_top_level_holds_only_shared_leaves() -> None:
    loose = [p.name for p in PACKAGE.glob("*.py") if p.name not in {"__init__.py", "__main__.py"}]
    assert len(loose) <= MAX_LOOSE_MODULES, loose
    for name in loose:
        module = f"afterimage_video.{name[:-3]}"
        deeper = [m for m in IMPORTS[module] if stage_of(m)]
        assert not deeper, f"{module} is a shared leaf but imports {deeper}"


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m != "afterimage_video.__main__"))
def test_no_module_imports_a_later_stage(module: str) -> None:
    if module == "afterimage_video":
        return  # the public names are looked up lazily from their homes
    own = STAGES.index(stage_of(module))
    for other in IMPORTS[module]:
        theirs = STAGES.index(stage_of(other))
        side_by_side = frozenset({stage_of(module), stage_of(other)}) in SIDE_BY_SIDE
        assert theirs <= own or side_by_side, f"{module} imports the later {other}"


def test_no_import_cycle() -> None:
    def reachable(start: str) -> set[str]:
        seen: set[str] = set()
        todo = list(IMPORTS[start])
        while todo:
            module = todo.pop()
            if module not in seen and module in IMPORTS:
                seen.add(module)
                todo.extend(IMPORTS[module])
        return seen

    cycles = [m for m in IMPORTS if m in reachable(m)]
    assert not cycles


FOLDERS = sorted({path.parent for path in PACKAGE.rglob("*.py")})


@pytest.mark.parametrize("folder", FOLDERS, ids=lambda folder: module_name(folder / "x.py")[:-2])
def test_no_folder_holds_more_than_12_modules(folder: Path) -> None:
    modules = sorted(path.name for path in folder.glob("*.py") if path.name != "__init__.py")
    assert len(modules) <= MAX_FOLDER_MODULES, (
        f"{folder.relative_to(ROOT)} holds {len(modules)} modules, more than"
        f" {MAX_FOLDER_MODULES}: split it by job ({', '.join(modules)})"
    )


def test_no_module_is_over_600_lines() -> None:
    long = {m: n for m, p in MODULES.items() if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert not long


def test_the_batch_fingerprint_reads_every_module() -> None:
    assert set(code_sources()) == set(MODULES.values())


@pytest.mark.parametrize("name", afterimage_video.__all__)
def test_every_public_name_says_what_it_holds(name: str) -> None:
    value = getattr(afterimage_video, name)
    holder = value if callable(value) else type(value)
    doc = holder.__doc__ or ""
    # A dataclass without a docstring gets its signature as one; a plain dict, dict's.
    assert doc.strip() and not doc.startswith(f"{holder.__name__}(") and doc != dict.__doc__
