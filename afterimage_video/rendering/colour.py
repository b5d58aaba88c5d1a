"""A colour render: the grey method in each of three channels, then one colour image.

Each target is first one rank per channel and cell (:mod:`shapes.colour`).
Channel k's ranks are then encoded with channel k's rule set exactly as a grey
target is (:func:`encode.encode_sequence`), from a generator of its own
(:func:`rules.colour.channel_seed`), so that each channel's bias and trigger
intensities are those a grey render of that channel's levels would draw, and
independent of the other channels'. The images are the three channels side by
side: on the rgb basis a channel's 8-bit value is round(intensity x 255), as a
grey's, so the blur and the cell centres behave exactly as in grey; on the lms
basis each cell's cone excitations are turned into the sRGB colour that gives
them (:func:`channels.to_display`), rounded to 8 bits, and then blurred.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afterimage_video.arrays import RGB, Grid, Intensities
from afterimage_video.channels import to_display
from afterimage_video.grid import Geometry
from afterimage_video.rendering.encode import encode_sequence
from afterimage_video.rendering.images import (
    Crosshair,
    blurred_cells,
    cells_to_pixels,
    draw_crosshair,
    to_greys,
)
from afterimage_video.rules.colour import ChannelRules, channel_seed
from afterimage_video.shapes.colour import ColourContext, TargetColours, colour_layer
from afterimage_video.shapes.target import TargetSpec


@dataclass(frozen=True)
class ChannelRender:
    """Each target's ranks, the bias and triggers, all (3, rows, columns); the images."""

    targets: tuple[Grid, ...]
    bias: Intensities
    triggers: tuple[Intensities, ...]
    bias_image: RGB
    trigger_images: tuple[RGB, ...]
    notes: tuple[str, ...]


def cell_colours(channels: Intensities, basis: str) -> RGB:
    """Channel intensities (3, rows, columns) to each cell's 8-bit colour (rows, columns, 3)."""
    if basis == "rgb":
        return np.stack([to_greys(channel) for channel in channels], axis=-1)
    shown = to_display(channels, "lms")
    return to_greys(shown)


def colour_bias_image(
    bias: Intensities, basis: str, geometry: Geometry, crosshair: Crosshair
) -> RGB:
    cells = cell_colours(bias, basis)
    planes = [cells_to_pixels(np.ascontiguousarray(cells[..., c]), geometry) for c in range(3)]
    return draw_crosshair(np.stack(planes, axis=-1), crosshair)


def colour_trigger_image(
    trigger: Intensities, basis: str, geometry: Geometry, blur: int, crosshair: Crosshair
) -> RGB:
    cells = cell_colours(trigger, basis)
    planes = [blurred_cells(np.ascontiguousarray(cells[..., c]), geometry, blur) for c in range(3)]
    return draw_crosshair(np.stack(planes, axis=-1), crosshair)


def colour_target_image(ranks: Grid, channels: ChannelRules, geometry: Geometry) -> RGB:
    """A colour target as a picture: channel level r of |A| at (r - 1) / (|A| - 1), in the
    basis, so it shows the reachable colours the target was mapped to."""
    fractions = np.stack([(ranks[c] - 1) / (channels.levels[c] - 1) for c in range(3)]).astype(
        np.float64
    )
    cells = cell_colours(fractions, channels.basis)
    planes = [cells_to_pixels(np.ascontiguousarray(cells[..., c]), geometry) for c in range(3)]
    return np.stack(planes, axis=-1)


def encode_channels(
    targets: Sequence[Grid], channels: ChannelRules, seed: int
) -> tuple[Intensities, tuple[Intensities, ...]]:
    """Every channel's bias and triggers, each drawn from the channel's own generator."""
    encoded = [
        encode_sequence([target[c] for target in targets], rules, channel_seed(seed, c))
        for c, rules in enumerate(channels.rules)
    ]
    bias = np.stack([found.bias for found in encoded])
    triggers = tuple(
        np.stack([found.triggers[k] for found in encoded]) for k in range(len(targets))
    )
    return bias, triggers


def render_channels(
    specs: Sequence[TargetSpec],
    channels: ChannelRules,
    colours: TargetColours | None,
    seed: int,
    geometry: Geometry,
    blur: int,
    crosshair: Crosshair,
) -> ChannelRender:
    """Targets to the colour bias image and one blurred colour trigger per target."""
    context = ColourContext(
        channels.levels, channels.basis, colours or TargetColours(), channels.describe()
    )
    layers = [colour_layer(spec, geometry, context) for spec in specs]
    targets = tuple(layer.ranks for layer in layers)
    bias, triggers = encode_channels(targets, channels, seed)
    return ChannelRender(
        targets=targets,
        bias=bias,
        triggers=triggers,
        bias_image=colour_bias_image(bias, channels.basis, geometry, crosshair),
        trigger_images=tuple(
            colour_trigger_image(t, channels.basis, geometry, blur, crosshair) for t in triggers
        ),
        notes=tuple(note for layer in layers for note in layer.notes),
    )
