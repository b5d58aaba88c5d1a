"""A command imports what it uses and no more (its start-up is most of a small render's time).

Each command runs in a fresh interpreter, which then lists the modules it has
loaded: a word's render has no SVG reader, bitmap reader, diagram code or Pillow
in it, a pattern's not even the fonts, and the listings and --help no numpy.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from afterimage_video.cli.table import COMMANDS, Command

SMALL = ["--size", "160x120", "--square", "10", "--blur", "5", "--fps", "10"]
SMALL += ["--bias-seconds", "1", "--trigger-seconds", "1"]

LOADED = """
import json, sys
from afterimage_video.cli.main import main
status = main(sys.argv[1:])
print(json.dumps([status, sorted(sys.modules)]))
"""


def loaded_modules(args: list[str], cwd: Path) -> set[str]:
    done = subprocess.run(
        [sys.executable, "-c", LOADED, *args], capture_output=True, text=True, cwd=cwd, check=True
    )
    status, modules = json.loads(done.stdout.splitlines()[-1])
    assert status == 0, done.stderr
    return set(modules)


def loaded_any(modules: set[str], *prefixes: str) -> list[str]:
    return sorted(m for m in modules if any(m == p or m.startswith(p + ".") for p in prefixes))


SHAPE_READERS = (
    "afterimage_video.shapes.svg",
    "afterimage_video.shapes.bitmap",
    "afterimage_video.rules.diagrams",
    "PIL",
    "xml",
)
FONTS = ("afterimage_video.shapes.text", "afterimage_video.shapes.raster", "fontTools", "freetype")


@pytest.mark.slow
def test_a_word_render_loads_no_drawing_or_bitmap_reader(tmp_path: Path) -> None:
    out = tmp_path / "hello.mp4"
    modules = loaded_modules(["render", "--text", "hi", *SMALL, "-o", str(out)], tmp_path)
    assert out.stat().st_size > 0
    assert loaded_any(modules, *SHAPE_READERS) == []
    # A plain word in the grid font needs no shaping, and ffmpeg is found without
    # imageio-ffmpeg's lookup (which runs it once); a GIF's writer is not loaded either.
    unused = ("uharfbuzz", "afterimage_video.shapes.text.shaping", "imageio_ffmpeg", "tomllib")
    # f6 is held to the naive model by the tests, and no display or preset is named.
    unused += ("afterimage_video.rules.naive_model", "afterimage_video.rendering.display")
    unused += ("afterimage_video.sequences.presets",)
    assert loaded_any(modules, *unused, "afterimage_video.output.writers.gif") == []
    # The grid font is read from its table of cells, so neither fontTools nor FreeType.
    assert loaded_any(modules, "fontTools", "freetype") == []
    # What it does use is loaded: the text layout, numpy and the MP4 writer.
    assert {
        "afterimage_video.shapes.text.text",
        "afterimage_video.shapes.text.cellface",
        "numpy",
    } <= modules
    assert "afterimage_video.output.writers.mp4" in modules


MP4_WRITER = ("afterimage_video.output.writers.mp4", "afterimage_video.output.codec.h264")
MP4_WRITER += ("afterimage_video.output.codec.cabac", "afterimage_video.output.codec.yuv")


@pytest.mark.slow
def test_a_gif_render_loads_no_mp4_writer_and_pillow_only_to_code_it(tmp_path: Path) -> None:
    out = tmp_path / "hello.gif"
    modules = loaded_modules(["render", "--text", "hi", *SMALL, "-o", str(out)], tmp_path)
    assert out.stat().st_size > 0
    assert loaded_any(modules, *MP4_WRITER, "afterimage_video.output.ffmpeg.piping") == []
    # Pillow codes the frames; its other formats' plugins (loaded by Image.save) are not.
    assert {"afterimage_video.output.writers.gif", "PIL.GifImagePlugin"} <= modules
    assert loaded_any(modules, "PIL.PngImagePlugin", "PIL.JpegImagePlugin") == []


@pytest.mark.slow
def test_a_word_in_another_font_loads_fonttools_and_freetype(
    tmp_path: Path, block_font: Path
) -> None:
    out = tmp_path / "hi.mp4"
    args = ["render", "--text", "hi", "--font", str(block_font), "--letter-height", "5"]
    modules = loaded_modules([*args, *SMALL, "-o", str(out)], tmp_path)
    assert out.stat().st_size > 0
    assert {"fontTools", "freetype"} <= modules


@pytest.mark.slow
def test_a_pattern_render_loads_no_font_either(tmp_path: Path) -> None:
    out = tmp_path / "chequer.mp4"
    modules = loaded_modules(
        ["render", "--pattern", "checkerboard", *SMALL, "-o", str(out)], tmp_path
    )
    assert out.stat().st_size > 0
    assert loaded_any(modules, *SHAPE_READERS, *FONTS) == []
    assert {"afterimage_video.shapes.grids.patterns", "numpy"} <= modules


@pytest.mark.parametrize(
    "args", [["--help"], ["--version"], ["rules", "list"], ["presets", "list"]]
)
def test_listings_and_help_load_no_numpy(args: list[str], tmp_path: Path) -> None:
    # --help and --version end by SystemExit(0); the listings return 0.
    script = f"import sys\ntry:\n{LOADED.replace(chr(10), chr(10) + '    ')}\nexcept SystemExit:\n"
    script += "    import json; print(json.dumps([0, sorted(sys.modules)]))\n"
    done = subprocess.run(
        [sys.executable, "-c", script, *args], capture_output=True, text=True, check=True
    )
    modules = set(json.loads(done.stdout.splitlines()[-1])[1])
    assert loaded_any(modules, "numpy", "PIL", "fontTools", "afterimage_video.rendering") == []
    assert len(done.stdout.splitlines()) > 1  # it printed what was asked


def modules_after(args: list[str]) -> set[str]:
    """The modules loaded by a run of `args` that may end in SystemExit (--help does)."""
    script = f"import sys\ntry:\n{LOADED.replace(chr(10), chr(10) + '    ')}\nexcept SystemExit:\n"
    script += "    import json; print(json.dumps([0, sorted(sys.modules)]))\n"
    done = subprocess.run(
        [sys.executable, "-c", script, *args], capture_output=True, text=True, check=True
    )
    return set(json.loads(done.stdout.splitlines()[-1])[1])


COMMAND_MODULES = "afterimage_video.cli.commands"
SHARED_OPTIONS = "afterimage_video.cli.options"


@pytest.mark.parametrize("args", [["--help"], ["rendr"], []])
def test_the_list_of_commands_loads_none_of_their_modules(args: list[str]) -> None:
    # The help, and the error for a word that names no command, print the table's lines.
    modules = modules_after(args)
    assert loaded_any(modules, COMMAND_MODULES, SHARED_OPTIONS) == []


@pytest.mark.parametrize("command", COMMANDS, ids=lambda command: command.name)
def test_a_command_loads_its_own_module_not_renders(command: Command) -> None:
    modules = modules_after([command.name, "--help"])
    assert f"{COMMAND_MODULES}.{command.module}" in modules
    if command.name != "render":
        assert f"{COMMAND_MODULES}.render" not in modules


def test_a_listing_loads_no_render_options() -> None:
    # Before the table, every command loaded render's options to build its parser.
    assert loaded_any(modules_after(["rules", "list"]), SHARED_OPTIONS) == []


def test_the_version_is_the_installed_packages() -> None:
    # --version and the manifests read the program's own constant (no package metadata to
    # load); pyproject.toml takes it from there, so the installed metadata must agree.
    from importlib import metadata

    from afterimage_video.program import VERSION

    assert metadata.version("afterimage-video") == VERSION
