"""A test chart for checking a playback chain (editor, player, projector) by eye.

One image: all 256 greys as labelled steps (16 rows of 16), the built-in rule
sets' greys as labelled patches, gratings of 1-px black and white lines
(horizontal and vertical), the crosshair at the centre, and a line naming
the file's format and tags. A chain that crushes, clips or shifts greys shows
it in the steps (neighbours that look alike, labels that disagree with a
meter), one that scales or filters shows it in the gratings (grey mush
instead of lines), and the rule-set patches are the greys the method needs.
"""

from __future__ import annotations

import numpy as np

from afterimage_video.arrays import RGB
from afterimage_video.rendering.images import Crosshair, draw_crosshair
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, to_grey

BACKGROUND = 128
LEAST_SIZE = (640, 360)


def rule_set_greys() -> list[tuple[str, float, int]]:
    """(rule set, intensity, 8-bit grey) for every distinct bias and trigger value."""
    found: list[tuple[str, float, int]] = []
    for name in sorted(BUILTIN_RULE_SETS):
        values = sorted({v for b, t, _ in BUILTIN_RULE_SETS[name].as_triples() for v in (b, t)})
        found += [(name, float(value), to_grey(float(value))) for value in values]
    return found


def chart_image(width: int, height: int, description: str, crosshair: Crosshair) -> RGB:
    """The chart at `width` x `height` px, `description` (format and tags) written on it."""
    from PIL import Image, ImageDraw  # only for a chart

    from afterimage_video.shapes.text.lettering import drawable, label_font

    canvas = Image.new("RGB", (width, height), (BACKGROUND,) * 3)
    draw = ImageDraw.Draw(canvas)
    unit = max(8, height // 60)
    font = label_font(unit)
    small = label_font(max(6, unit * 3 // 4))
    margin = unit
    # The description names the output file, whose name may be in any script.
    draw.text((margin, margin // 2), drawable(description), fill=(255, 255, 255), font=font)
    top = margin * 2 + unit
    # 256 steps, 16 x 16, on the left half
    steps_width = width // 2 - 2 * margin
    cell_w, cell_h = steps_width // 16, (height - top - margin) // 16
    for grey in range(256):
        row, column = divmod(grey, 16)
        x0, y0 = margin + column * cell_w, top + row * cell_h
        draw.rectangle((x0, y0, x0 + cell_w - 1, y0 + cell_h - 1), fill=(grey,) * 3)
        ink = (0, 0, 0) if grey >= 128 else (255, 255, 255)
        draw.text((x0 + 2, y0 + 1), str(grey), fill=ink, font=small)
    # the rule sets' greys, on the right half's upper part
    right = width // 2 + margin
    patches = rule_set_greys()
    columns = 6
    patch_w = (width - right - margin) // columns
    patch_h = max(unit * 2, (height // 2 - top) // (-(-len(patches) // columns)))
    for index, (name, value, grey) in enumerate(patches):
        row, column = divmod(index, columns)
        x0, y0 = right + column * patch_w, top + row * patch_h
        draw.rectangle((x0, y0, x0 + patch_w - 2, y0 + patch_h - 2), fill=(grey,) * 3)
        ink = (0, 0, 0) if grey >= 128 else (255, 255, 255)
        draw.text((x0 + 2, y0 + 1), f"{name} {value:g} ({grey})", fill=ink, font=small)
    image = np.asarray(canvas, dtype=np.uint8).copy()
    # 1-px gratings, on the right half's lower part: lines across, then lines down
    g_top, g_left = height // 2 + 2 * margin, right
    g_bottom, g_right = height - margin, width - margin
    g_middle = (g_left + g_right) // 2
    rows = np.arange(g_top, g_bottom)
    image[g_top:g_bottom, g_left:g_middle] = np.where(rows % 2 == 0, 0, 255)[:, None, None]
    cols = np.arange(g_middle, g_right)
    image[g_top:g_bottom, g_middle:g_right] = np.where(cols % 2 == 0, 0, 255)[None, :, None]
    return draw_crosshair(image, crosshair)
