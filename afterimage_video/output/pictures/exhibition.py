"""Exhibition loops: the rest between plays and the card before each, as images.

A rest is a uniform grey with the crosshair. Its default level is the mean
grey of the last trigger image, the image the eyes have just adapted to:
a rest at that level changes the mean stimulation as little as one image can,
so no new afterimage of note forms while the eyes recover before the next
bias (a black or white rest would itself leave one). A card shows a line of
text (the paper's viewing instruction by default) or a PNG, on the rest's
grey, with the crosshair, so that the viewer can fixate before the bias starts.
The text is lettered in the shipped text font, in any script it draws, and a
character it lacks is refused by name (shapes/text/lettering.py).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.limits import MAX_TOTAL_SECONDS
from afterimage_video.rendering.images import Crosshair, draw_crosshair

DEFAULT_CARD = "Fixate the centre of the cross until the image changes; keep fixating."
DEFAULT_CARD_SECONDS = Fraction(5)
DURATION = re.compile(r"(\d+(?:\.\d+)?)\s*(s|min|h)?")
UNIT_SECONDS = {"s": 1, "min": 60, "h": 3600, None: 1}
LONGEST_CARD_TEXT = 200
CARD_FILE_BYTES = 64 * 2**20


@dataclass(frozen=True)
class Exhibition:
    """How the loop rests and what its card shows; None: no card, the default rest level."""

    rest_level: float | None = None  # 0..1
    card: str | None = None  # text, or the path of a .png


def parse_duration(text: str) -> Fraction:
    """'1h', '90min', '45s', '600' (seconds) -> seconds, exactly; at most 24 hours."""
    match = DURATION.fullmatch(text.strip())
    if match is None:
        message = f"--duration {text!r}: give a number with s, min or h, e.g. 1h or 90min"
        raise InputError(message)
    seconds = Fraction(match.group(1)) * UNIT_SECONDS[match.group(2)]
    if not 0 < seconds <= MAX_TOTAL_SECONDS:
        message = f"--duration {text}: must be more than 0 and at most 24 h"
        raise InputError(message)
    return seconds


def check_rest_level(level: float, where: str = "--rest-level") -> float:
    if not 0 <= level <= 1:
        message = f"{where} {level:g} is outside 0..1 (0 black, 1 white)"
        raise InputError(message)
    return level


def mean_grey(image: RGB) -> int:
    """The 8-bit grey of an image's mean value (the crosshair's few pixels included)."""
    return int(np.floor(float(image.mean()) + 0.5))


def rest_image(grey: int, size: tuple[int, int], crosshair: Crosshair) -> RGB:
    width, height = size
    return draw_crosshair(np.full((height, width, 3), grey, np.uint8), crosshair)


def check_card_text(card: str | None, where: str = "--card") -> None:
    """Refuse, before any work, a card's text that is too long or has a character the text
    font cannot draw (named); a .png card is checked where it is read."""
    if card is None or card.lower().endswith(".png"):
        return
    if len(card) > LONGEST_CARD_TEXT:
        message = f"{where}: {len(card)} characters; a card holds {LONGEST_CARD_TEXT} at most"
        raise InputError(message)
    from afterimage_video.shapes.text.lettering import check_lettering  # only for a card's text

    check_lettering(card, where)


def card_image(card: str | None, grey: int, size: tuple[int, int], crosshair: Crosshair) -> RGB:
    """The card: text (or a PNG scaled to fit) on the rest grey, the crosshair on top."""
    width, height = size
    if card is not None and card.lower().endswith(".png"):
        from PIL import Image  # only for a card's picture

        canvas = Image.new("RGB", size, (grey, grey, grey))
        picture = _card_picture(Path(card))
        scale = min(width / picture.width, height / picture.height)  # fit, up or down
        fitted = (max(1, round(picture.width * scale)), max(1, round(picture.height * scale)))
        picture = picture.resize(fitted, Image.Resampling.LANCZOS)
        canvas.paste(picture, ((width - picture.width) // 2, (height - picture.height) // 2))
        return draw_crosshair(np.asarray(canvas, dtype=np.uint8), crosshair)
    from afterimage_video.shapes.text.lettering import letter_lines, wrapped

    text = DEFAULT_CARD if card is None else card
    check_card_text(text)
    ink = 0 if grey >= 128 else 255
    font_size = max(8, height // 24)
    step = font_size * 5 // 4
    lines = wrapped(text, font_size, int(width * 0.9))
    top = height // 2 - crosshair.hairline_length - (len(lines) + 1) * step
    blank: RGB = np.full((height, width, 3), grey, dtype=np.uint8)
    lettered = letter_lines(blank, lines, font_size, ink, top, step)
    return draw_crosshair(lettered, crosshair)


def _card_picture(path: Path) -> Any:
    import io

    from PIL import Image, UnidentifiedImageError

    from afterimage_video.sourcefile import read_limited  # a FIFO or a device is said to be one

    try:
        data = read_limited(path, CARD_FILE_BYTES, "card picture", InputError)
    except InputError as error:
        raise InputError(f"--card {error}") from None
    try:
        with Image.open(io.BytesIO(data)) as opened:
            if opened.width * opened.height > 8192 * 8192:
                message = f"--card {path}: {opened.width}x{opened.height} px is too large"
                raise InputError(message)
            return opened.convert("RGB")
    except (OSError, UnidentifiedImageError) as error:
        message = f"--card {path}: not a readable PNG ({error})"
        raise InputError(message) from None


def rest_grey(last_trigger: RGB, level: float | None) -> int:
    """The rest's 8-bit grey: `level` (0..1) where given, else the last trigger's mean grey."""
    return mean_grey(last_trigger) if level is None else int(np.floor(level * 255 + 0.5))
