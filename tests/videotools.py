"""Helpers for the video tests: small images built by the core stages, decoding, a tiny font."""

from __future__ import annotations

import subprocess
from pathlib import Path
from typing import Any

import imageio_ffmpeg
import numpy as np
from fontTools.fontBuilder import FontBuilder
from fontTools.pens.ttGlyphPen import TTGlyphPen

from afterimage_video.arrays import RGB
from afterimage_video.grid import Geometry
from afterimage_video.rendering.encode import encode_sequence
from afterimage_video.rendering.images import Crosshair, bias_image, trigger_image
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, RuleSet, to_grey


def sequence_images(
    geometry: Geometry,
    rules: RuleSet | None = None,
    triggers: int = 1,
    blur: int = 5,
    seed: int = 3,
) -> tuple[dict[str, RGB], dict[str, np.ndarray[Any, Any]]]:
    """Bias and trigger images for random target grids, and the cell greys they were made from."""
    rules = rules or BUILTIN_RULE_SETS["f6"]
    rng = np.random.default_rng(seed)
    targets = [rng.integers(1, rules.levels + 1, size=geometry.shape) for _ in range(triggers)]
    encoded = encode_sequence(targets, rules, seed)
    crosshair = Crosshair()
    images = {"bias": bias_image(encoded.bias, geometry, crosshair)}
    greys = {"bias": np.vectorize(to_grey)(encoded.bias)}
    for k, trigger in enumerate(encoded.triggers, 1):
        images[f"trigger-{k}"] = trigger_image(trigger, geometry, blur, crosshair)
        greys[f"trigger-{k}"] = np.vectorize(to_grey)(trigger)
    return images, greys


def decode(path: Path) -> tuple[dict[str, Any], list[RGB]]:
    """Every frame of a video as RGB, through the ffmpeg that imageio-ffmpeg ships."""
    reader = imageio_ffmpeg.read_frames(str(path), pix_fmt="rgb24")
    meta = next(reader)
    width, height = meta["size"]
    frames = [np.frombuffer(raw, np.uint8).reshape(height, width, 3).copy() for raw in reader]
    return meta, frames


def ffmpeg_info(path: Path) -> str:
    """ffmpeg's description of a file's streams (it has no ffprobe here)."""
    command = [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(path)]
    result = subprocess.run(command, capture_output=True, text=True, check=False)
    return result.stderr


def keyframe_count(path: Path) -> int:
    """Decode only the keyframes and count them."""
    command = [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-loglevel", "error"]
    command += ["-skip_frame", "nokey", "-i", str(path), "-f", "framecrc", "-"]
    lines = subprocess.run(command, capture_output=True, text=True, check=True).stdout
    return sum(1 for line in lines.splitlines() if line and not line.startswith("#"))


def cell_centres(geometry: Geometry) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    """Pixel rows and columns of the centres of the cells that lie wholly inside the image."""
    m = geometry.square
    x0, y0 = geometry.origin
    columns = np.arange(geometry.columns) * m + x0 + m // 2
    rows = np.arange(geometry.rows) * m + y0 + m // 2
    inside_c = (np.arange(geometry.columns) * m + x0 >= 0) & (
        columns + m - m // 2 <= geometry.width
    )
    inside_r = (np.arange(geometry.rows) * m + y0 >= 0) & (rows + m - m // 2 <= geometry.height)
    return rows[inside_r], columns[inside_c]


def away_from_crosshair(geometry: Geometry, rows: Any, columns: Any) -> tuple[Any, Any]:
    """Cell-centre pixels outside the crosshair's box (which is drawn over the cells)."""
    cx, cy = geometry.centre
    reach = 30
    keep_r = np.abs(rows - cy) > reach
    keep_c = np.abs(columns - cx) > reach
    return rows[keep_r], columns[keep_c]


def default_crosshair(width: int, height: int) -> np.ndarray[Any, Any]:
    """Section 2.1's crosshair as drawn by default: 40 px hairlines, 3 px black edges."""
    cx, cy = width // 2, height // 2
    drawn = np.zeros((height, width), dtype=bool)
    drawn[max(cy - 3, 0) : cy + 4, max(cx - 23, 0) : cx + 23] = True
    drawn[max(cy - 23, 0) : cy + 23, max(cx - 3, 0) : cx + 4] = True
    return drawn


def every_cell_centre(width: int, height: int, square: int) -> np.ndarray[Any, Any]:
    """The centre pixel of every cell, cut cells too: a grid corner sits at the image centre."""
    cx, cy = width // 2, height // 2
    columns = (np.arange(width) - cx) % square == square // 2
    rows = (np.arange(height) - cy) % square == square // 2
    return rows[:, None] & columns[None, :]


def build_block_font(path: Path) -> Path:
    """A TTF whose lowercase letters are solid blocks 3 units wide on a cap height of 5.

    At letter height 5 every glyph covers whole cells, so tests get known,
    font-independent targets without the project's grid font.
    """
    units = 100
    builder = FontBuilder(unitsPerEm=units * 10, isTTF=True)
    letters = [chr(c) for c in range(ord("a"), ord("z") + 1)]
    names = [".notdef", "space", *letters]
    builder.setupGlyphOrder(names)
    builder.setupCharacterMap({ord(" "): "space", **{ord(c): c for c in letters}})
    glyphs = {}
    for name in names:
        pen = TTGlyphPen(None)
        if name not in (".notdef", "space"):
            width, height = 3 * units, 5 * units
            pen.moveTo((0, 0))
            pen.lineTo((0, height))
            pen.lineTo((width, height))
            pen.lineTo((width, 0))
            pen.closePath()
        glyphs[name] = pen.glyph()
    builder.setupGlyf(glyphs)
    builder.setupHorizontalMetrics({name: (4 * units, 0) for name in names})
    builder.setupHorizontalHeader(ascent=8 * units, descent=-2 * units)
    builder.setupNameTable({"familyName": "Blocks", "styleName": "Regular"})
    builder.setupOS2(sCapHeight=5 * units, sTypoAscender=8 * units, usWinAscent=8 * units)
    builder.setupPost()
    builder.save(str(path))
    return path


def ffmpeg_failing_at_mux(folder: Path, when_muxing: str) -> Path:
    """An ffmpeg that encodes for real but, when muxing (the run with -movflags), runs the
    shell command `when_muxing` instead, with $out the MP4 it was to write (after -f mp4)."""
    real = imageio_ffmpeg.get_ffmpeg_exe()
    script = folder / "ffmpeg"
    script.write_text(
        "#!/bin/sh\n"
        "out=; before=; format=\n"
        'for word; do [ "$before $format" = "-f mp4" ] && out=$word;'
        " before=$format; format=$word; done\n"
        f'case " $* " in *" -movflags "*) {when_muxing};; esac\n'
        f'exec "{real}" "$@"\n'
    )
    script.chmod(0o755)
    return script
