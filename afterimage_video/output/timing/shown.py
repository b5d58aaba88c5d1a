"""The images a timeline shows: their names, what each name means, and the images themselves.

A segment's image is named ``bias``, ``trigger-K`` (K from 1), ``rest`` or
``card``; a playlist names each item's images behind ``item-N/``
(``item-2/trigger-1``), and the test chart's one image is ``chart``. The
timeline, the writers, the previews, the pages and the manifests all ask here
what a name shows, rather than reading the name each in its own way, so that a
new kind of segment is known to all of them at once.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from afterimage_video.arrays import (
        RGB,  # the names are wanted where no image is (the timeline, the pages' plans)
    )
    from afterimage_video.output.pictures.exhibition import Exhibition
    from afterimage_video.rendering.pipeline import Rendered


BIAS = "bias"
TRIGGER = "trigger"
REST = "rest"
CARD = "card"
CHART = "chart"  # the test chart's (cli/commands/chart.py), the one image of its file
KINDS = (BIAS, TRIGGER, REST, CARD, CHART)
_NAME = re.compile(r"(?:item-([1-9]\d*)/)?(?:(bias|rest|card|chart)|trigger-([1-9]\d*))")


@dataclass(frozen=True)
class ShownImage:
    """What an image's name says: its kind, the K of trigger-K, the N of a playlist's item-N
    (0 where the name has none)."""

    kind: str
    trigger: int = 0
    item: int = 0

    @property
    def adapts(self) -> bool:
        """Whether the eye adapts to it: the bias, which the afterimage is the trace of."""
        return self.kind == BIAS


def trigger_name(k: int) -> str:
    return f"{TRIGGER}-{k}"


def item_name(index: int, name: str) -> str:
    """An image of a playlist's item `index` (from 1): item-N/bias ..."""
    return f"item-{index}/{name}"


def shown_image(name: str) -> ShownImage:
    """What the name `name` shows; a name no timeline makes is a bug (ValueError)."""
    match = _NAME.fullmatch(name)
    if match is None:
        message = f"no timeline shows an image named {name!r}"
        raise ValueError(message)
    item, plain, trigger = match.groups()
    return ShownImage(plain or TRIGGER, int(trigger) if trigger else 0, int(item) if item else 0)


def sequence_images(
    rendered: Rendered, shown: Iterable[str] = (), exhibition: Exhibition | None = None
) -> dict[str, RGB]:
    """Every image of a render by the name the timeline gives it: the bias, each trigger,
    and the rest and the card where `shown` (the timeline's images) names them."""
    from afterimage_video.output.pictures.exhibition import (
        Exhibition,
        card_image,
        rest_grey,
        rest_image,
    )

    images = {BIAS: rendered.bias_image}
    for k, image in enumerate(rendered.trigger_images, 1):
        images[trigger_name(k)] = image
    kinds = {shown_image(name).kind for name in shown}
    if REST not in kinds and CARD not in kinds:
        return images
    exhibition = exhibition or Exhibition()
    last_trigger = rendered.trigger_images[-1]
    grey = rest_grey(last_trigger, exhibition.rest_level)
    height, width = last_trigger.shape[:2]
    crosshair = rendered.settings.crosshair
    if REST in kinds:
        images[REST] = rest_image(grey, (width, height), crosshair)
    if CARD in kinds:
        images[CARD] = card_image(exhibition.card, grey, (width, height), crosshair)
    return images
