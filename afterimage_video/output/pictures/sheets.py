"""Contact sheets like the paper's figures: bias, trigger and target side by side.

One row per trigger: the bias image (shown again on every row, as Figure 11
shows it twice), that trigger image and its target pattern, each labelled.
Optionally every image is cropped to its middle section around the crosshair,
as Figures 3 and 11 are. The images are placed pixel for pixel, never scaled,
so the cells and the blur look exactly as they will on screen.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.output.writers.stills import png_writer
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.shapes.text.lettering import drawable
from afterimage_video.shapes.text.lettering import label_font as text_label_font

BACKGROUND = (255, 255, 255)
INK = (34, 34, 34)
MUTED = (110, 110, 110)
FRAME = (150, 150, 150)

MARGIN = 16
GAP = 14
TITLE_HEIGHT = 34
LABEL_HEIGHT = 24
ROW_GAP = 18
FOOTER_HEIGHT = 28


@dataclass(frozen=True)
class SheetContent:
    """What a sheet shows: one bias image, and one trigger and one target per row, and where
    given, the predicted afterimage of each trigger (perception.previews) before its target."""

    bias: RGB
    triggers: tuple[RGB, ...]
    targets: tuple[RGB, ...]
    levels: int
    title: str
    predicted: tuple[RGB, ...] = ()
    legend: str | None = None  # how the targets show their levels, if not as greys


def crop_middle(image: RGB, size: tuple[int, int]) -> RGB:
    """The width x height section centred on the crosshair's pixel (width // 2, height // 2)."""
    width, height = size
    full_height, full_width = image.shape[:2]
    left = full_width // 2 - width // 2
    top = full_height // 2 - height // 2
    return image[top : top + height, left : left + width]


def check_crop(size: tuple[int, int], image_size: tuple[int, int]) -> None:
    width, height = size
    full_width, full_height = image_size
    if width < 1 or height < 1 or width > full_width or height > full_height:
        message = (
            f"sheet crop {width}x{height} must be at least 1x1 and fit the"
            f" {full_width}x{full_height} images"
        )
        raise InputError(message)


def level_legend(levels: int) -> str:
    """How the target images show the levels: a1 black ... a_|A| white."""
    if levels == 2:
        return "targets: a1 shown as black, a2 as white"
    return f"targets: a1 black to a{levels} white, a_r as grey (r - 1)/{levels - 1}"


def _row_height(panel_height: int) -> int:
    """A row's label above a panel in a frame 1 px wide."""
    return LABEL_HEIGHT + panel_height + 2


def _sheet_size(
    rows: int, panel_width: int, panel_height: int, columns: int = 3
) -> tuple[int, int]:
    """Width and height of a sheet of `rows` rows of `columns` framed panels, title and footer."""
    width = 2 * MARGIN + columns * (panel_width + 2) + (columns - 1) * GAP
    row_height = _row_height(panel_height)
    height = (
        MARGIN + TITLE_HEIGHT + rows * row_height + (rows - 1) * ROW_GAP + FOOTER_HEIGHT + MARGIN
    )
    return width, height


def _draw_row(
    sheet: Image.Image,
    draw: ImageDraw.ImageDraw,
    top: int,
    images: tuple[RGB, ...],
    labels: tuple[str, ...],
    font: ImageFont.FreeTypeFont | ImageFont.ImageFont,
) -> None:
    """One row of panels, each labelled above and framed, its top edge at `top`."""
    panel_height, panel_width = images[0].shape[:2]
    row_height = _row_height(panel_height)
    for column, (image, label) in enumerate(zip(images, labels, strict=True)):
        left = MARGIN + column * (panel_width + 2 + GAP)
        shown = panel_label(label, panel_width + 2 + GAP - 4, font)
        # A glyph whose ink reaches left of its pen (a T) is moved right to start at `left`.
        start = left + _overhang(shown, font)
        draw.text((start, top + LABEL_HEIGHT / 2 - 2), shown, INK, font, "lm")
        frame = (left, top + LABEL_HEIGHT, left + panel_width + 1, top + row_height - 1)
        draw.rectangle(frame, outline=FRAME)
        sheet.paste(Image.fromarray(image, mode="RGB"), (left + 1, top + LABEL_HEIGHT + 1))


def contact_sheet(content: SheetContent, crop: tuple[int, int] | None = None) -> RGB:
    """The sheet as one RGB image."""
    full_height, full_width = content.bias.shape[:2]
    if crop is not None:
        check_crop(crop, (full_width, full_height))

    def section(image: RGB) -> RGB:
        return image if crop is None else crop_middle(image, crop)

    predicted = content.predicted or (None,) * len(content.triggers)
    rows = [
        tuple(
            section(image) for image in (content.bias, trigger, seen, target) if image is not None
        )
        for trigger, seen, target in zip(content.triggers, predicted, content.targets, strict=True)
    ]
    panel_height, panel_width = rows[0][0].shape[:2]
    size = _sheet_size(len(rows), panel_width, panel_height, len(rows[0]))
    sheet = Image.new("RGB", size, BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    title_font, label_font = text_label_font(18), text_label_font(15)
    title = drawable(content.title)  # a rule set's name, in any script
    draw.text((MARGIN, MARGIN + TITLE_HEIGHT / 2 - 4), title, INK, title_font, "lm")
    top = MARGIN + TITLE_HEIGHT
    for k, images in enumerate(rows, 1):
        labels: tuple[str, ...] = (_bias_label(k, len(rows)), f"trigger {k}", f"target {k}")
        if content.predicted:
            labels = (*labels[:2], f"predicted afterimage {k}", labels[2])
        _draw_row(sheet, draw, top, images, labels, label_font)
        top += _row_height(panel_height) + ROW_GAP
    footer = content.legend or level_legend(content.levels)
    if crop is not None:
        footer += f"; middle {crop[0]}x{crop[1]} px of the {full_width}x{full_height} images"
    draw.text((MARGIN, top - ROW_GAP + FOOTER_HEIGHT / 2 + 2), footer, MUTED, label_font, "lm")
    return np.asarray(sheet, dtype=np.uint8)


# Shorter forms of a panel's label, longest first: B, T and A as the paper's diagrams
# name the bias, the trigger and the afterimage (the target is the afterimage's pattern).
_SHORT_FORMS = {"bias (the same image)": ("bias (same)", "bias", "B"), "bias": ("B",)}
_LETTERS = {"trigger": "T", "target": "A"}


def panel_label(label: str, room: float, font: ImageFont.FreeTypeFont | ImageFont.ImageFont) -> str:
    """The label, or the longest shorter form of it no wider than `room` px ("" if none is):
    a label may reach into the gap after its panel, never to the next panel's label."""
    word, _, number = label.partition(" ")
    forms = (label, *_SHORT_FORMS.get(label, ()))
    if word in _LETTERS and number.isdigit():
        forms = (label, f"{word[:4]}. {number}", f"{_LETTERS[word]}{number}")
    if label.startswith("predicted afterimage "):
        k = label.rsplit(" ", 1)[1]
        forms = (label, f"predicted {k}", f"pred. {k}", f"P{k}")
    return next(
        (form for form in forms if font.getlength(form) + _overhang(form, font) <= room), ""
    )


def _overhang(text: str, font: ImageFont.FreeTypeFont | ImageFont.ImageFont) -> int:
    """How far the text's ink reaches left of where it is drawn, in px (0 for most)."""
    return max(0, -int(font.getbbox(text)[0])) if text else 0


def _bias_label(row: int, rows: int) -> str:
    if rows == 1:
        return "bias"
    return "bias" if row == 1 else "bias (the same image)"


def sheet_content(rendered: Rendered, predicted: tuple[RGB, ...] = ()) -> SheetContent:
    """A render's images, with a title that says how they were made."""
    settings = rendered.settings
    legend = None
    if settings.colour is not None:
        from afterimage_video.output.writers.colourmanifest import colour_sheet_text

        title, legend = colour_sheet_text(rendered, settings.colour)
    else:
        title = (
            f"rule set {settings.rules.name}, seed {settings.seed}, square"
            f" {settings.geometry.square} px, blur {settings.blur}"
        )
    return SheetContent(
        bias=rendered.bias_image,
        triggers=rendered.trigger_images,
        targets=rendered.target_images,
        levels=settings.rules.levels,
        title=title,
        predicted=predicted,
        legend=legend,
    )


def check_sheet_path(path: Path) -> None:
    """A sheet is PNG data, so its name must say .png (a .jpg name would mislead)."""
    if path.suffix.lower() != ".png":
        message = f"{path}: a contact sheet is written as .png, not {path.suffix or 'no suffix'!r}"
        raise InputError(message)


def sheet_writer(
    rendered: Rendered, crop: Sequence[int] | None = None, predicted: tuple[RGB, ...] = ()
) -> Callable[[Path], None]:
    """A writer for :func:`afterimage_video.output.export.atomic.write_all`, the sheet drawn
    beforehand."""
    size = None if crop is None else (int(crop[0]), int(crop[1]))
    return png_writer(contact_sheet(sheet_content(rendered, predicted), size))
