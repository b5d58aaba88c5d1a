"""The package as an installer meets it: a wheel that holds every module and data file,
built without a single warning, and the versions that build and run it locked in one place."""

from __future__ import annotations

import ast
import importlib.metadata
import os
import re
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

import afterimage_video

PACKAGE = Path(afterimage_video.__file__).resolve().parent
ROOT = PACKAGE.parent
# What a checkout holds beside the sources: none of it goes into a wheel.
NOT_SOURCES = shutil.ignore_patterns(
    ".git", ".venv*", ".tools", "node_modules", "videos", "build", "*.egg-info", "__pycache__",
    ".*_cache", ".hypothesis", "bench",
)  # fmt: skip
DATA_SUFFIXES = {".html", ".js", ".css", ".toml", ".svg", ".ttf", ".json", ".txt"}


def pyproject() -> dict[str, object]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def locked_versions() -> dict[str, str]:
    lock = tomllib.loads((ROOT / "uv.lock").read_text(encoding="utf-8"))
    return {package["name"]: package.get("version", "") for package in lock["package"]}


@pytest.fixture(scope="module")
def built_wheel(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """The wheel, built from a copy of the sources by the locked setuptools, and all that the
    build printed. A copy, so that the build's own folders never land in the checkout."""
    work = tmp_path_factory.mktemp("wheel")
    source = work / "source"
    shutil.copytree(ROOT, source, ignore=NOT_SOURCES)
    out = work / "dist"
    out.mkdir()
    build = "import sys, setuptools.build_meta as b; b.build_wheel(sys.argv[1])"
    # Without bytecode, setuptools warns that it compiles none: a setting of the shell's,
    # not of the package's configuration.
    environment = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    done = subprocess.run(
        [sys.executable, "-W", "default", "-c", build, str(out)],
        cwd=source, env=environment, capture_output=True, text=True, timeout=300, check=True,
    )  # fmt: skip
    (wheel,) = out.glob("*.whl")
    return wheel, done.stdout + done.stderr


@pytest.mark.slow
def test_a_built_wheel_holds_every_module_and_data_file(built_wheel: tuple[Path, str]) -> None:
    wheel, _ = built_wheel
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = [
        path
        for path in PACKAGE.rglob("*")
        if path.suffix == ".py" or (path.suffix in DATA_SUFFIXES and path.is_file())
    ]
    assert shipped
    for path in shipped:
        if "__pycache__" not in path.parts:
            assert path.relative_to(ROOT).as_posix() in names
    # Data mapped in from the top level: the grid font, the presets, the display profiles.
    for name in (
        "afterimage_video/fonts/AfterimageGrid.ttf",
        "afterimage_video/fonts/AfterimageGrid.cells.json",
        "afterimage_video/shipped_presets/video-example-2-f1-symbol-pattern.toml",
        "afterimage_video/rendering/displays/paper-laptop.toml",
    ):
        assert name in names


@pytest.mark.slow
def test_building_the_wheel_prints_no_warning(built_wheel: tuple[Path, str]) -> None:
    _, printed = built_wheel
    warnings = [line for line in printed.splitlines() if re.search("warn", line, re.IGNORECASE)]
    assert warnings == []


def test_every_folder_of_the_package_is_listed_as_a_package() -> None:
    """A data-only folder missing from the list is what setuptools warns about."""
    listed = set(pyproject()["tool"]["setuptools"]["packages"])  # type: ignore[index]
    mapped = {
        Path(folder).resolve(): name
        for name, folder in pyproject()["tool"]["setuptools"]["package-dir"].items()  # type: ignore[index]
    }
    for folder in [PACKAGE, *(path for path in PACKAGE.rglob("*") if path.is_dir())]:
        if folder.name != "__pycache__":
            name = ".".join(folder.relative_to(ROOT).parts)
            assert name in listed, folder
    for folder, name in mapped.items():
        for sub in (path for path in folder.rglob("*") if path.is_dir()):
            if sub.name != "__pycache__":
                assert ".".join([name, *sub.relative_to(folder).parts]) in listed, sub


def test_the_build_backend_is_pinned_at_the_locked_setuptools() -> None:
    """One version of setuptools: the one uv builds the package with is the one in the lock."""
    (constraint,) = pyproject()["tool"]["uv"]["build-constraint-dependencies"]  # type: ignore[index]
    name, version = constraint.split("==")
    assert locked_versions()[name] == version


def test_the_lock_pins_every_dependency_and_tool_the_project_names() -> None:
    project = pyproject()
    names = [*project["project"]["dependencies"], *project["dependency-groups"]["dev"]]  # type: ignore[index]
    locked = locked_versions()
    for requirement in names:
        name = re.split("[<>=!~ ;\\[]", requirement, maxsplit=1)[0].lower()
        assert re.fullmatch(r"\d+(\.\d+)*", locked[name]), requirement


# In the order they run their tools.
CHECK_RECIPES = ("python-checks", "js-lint", "js-types", "checks")


def make_checks() -> list[str]:
    """The commands of the Makefile's checks (python-checks, js-lint, js-types, then checks's
    pytest), as run in the virtualenv and with the npm packages of node_modules/."""
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    linted = re.search(r"^LINTED := (.+)$", makefile, re.MULTILINE)
    js_linted = re.search(r"^JS_LINTED := (.+)$", makefile, re.MULTILINE)
    recipes = [
        re.search(rf"^{name}:.*\n((?:\t.+\n)+)", makefile, re.MULTILINE) for name in CHECK_RECIPES
    ]
    assert linted and js_linted and all(recipes)
    lines = [line.strip() for recipe in recipes if recipe for line in recipe.group(1).splitlines()]
    return [
        line.replace("$(BIN)/", ".venv/bin/")
        .replace("$(NODE_BIN)/", "node_modules/.bin/")
        .replace("$(LINTED)", linted.group(1))
        .replace("$(JS_LINTED)", js_linted.group(1))
        for line in lines
        if line.startswith(("$(BIN)/", "$(NODE_BIN)/"))
    ]


def test_the_pre_commit_hooks_run_the_linters_of_make_test() -> None:
    config = (ROOT / ".pre-commit-config.yaml").read_text(encoding="utf-8")
    hooks = re.findall(r"^\s+entry: (.+)$", config, re.MULTILINE)
    linters = [command for command in make_checks() if "pytest" not in command]
    assert hooks == linters


# Declared for another library's sake, not imported by the package itself.
USED_THROUGH_ANOTHER = {"brotli": "fontTools reads WOFF2 fonts with it"}


def imported_top_level_modules() -> set[str]:
    found: set[str] = set()
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                found.add(node.module.split(".")[0])
    return found


def test_every_declared_dependency_is_imported_by_the_package() -> None:
    """A dependency that nothing imports is dropped (or named above, with what uses it)."""
    declared = {
        re.split(r"[<>=!~ \[;]", requirement, maxsplit=1)[0].lower().replace("_", "-")
        for requirement in pyproject()["project"]["dependencies"]  # type: ignore[index]
    }
    providers = importlib.metadata.packages_distributions()
    imported = {
        distribution.lower().replace("_", "-")
        for module in imported_top_level_modules()
        for distribution in providers.get(module, [])
    }
    assert declared - imported == set(USED_THROUGH_ANOTHER)


def test_ci_runs_the_sweep_that_make_test_leaves_out() -> None:
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    assert '-m "not sweep"' in makefile and "-m sweep" in makefile
    assert ci.index("make test") < ci.index("make test-sweep")
