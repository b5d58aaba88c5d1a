"""The one place that calls the stages in order: shapes -> targets -> rule set -> images.

Settings arrive as a frozen :class:`RenderSettings`; the result is a frozen
:class:`Rendered` holding every intermediate value, for writers and tests.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING

from afterimage_video.arrays import RGB, Grid, Intensities
from afterimage_video.errors import InputError, WordMisfitError
from afterimage_video.grid import Geometry
from afterimage_video.limits import SEED
from afterimage_video.rendering.budget import check_budget
from afterimage_video.rendering.encode import encode_sequence
from afterimage_video.rendering.images import (
    DEFAULT_BLUR,
    Crosshair,
    bias_image,
    check_blur,
    target_image,
    trigger_image,
)
from afterimage_video.rules.properties import background_order, word_levels
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, RuleSet
from afterimage_video.shapes.target import TargetSpec, TextTarget, checked_layer

if TYPE_CHECKING:  # colour's modules load only for a colour render
    from afterimage_video.rules.colour import ChannelRules
    from afterimage_video.shapes.colour import TargetColours

DEFAULT_SEED = 0


@dataclass(frozen=True)
class RenderSettings:
    """Everything that decides the images; the paper's values are the defaults (Section 2)."""

    targets: tuple[TargetSpec, ...]
    rules: RuleSet = BUILTIN_RULE_SETS["f6"]
    seed: int = DEFAULT_SEED
    geometry: Geometry = field(default_factory=Geometry)
    blur: int = DEFAULT_BLUR
    crosshair: Crosshair = field(default_factory=Crosshair)
    # A rule set whose pairs contradict the naive model of Section 2.3 is refused unless set.
    ignore_naive_model: bool = False
    # Colour (--channels): one rule set per channel (rendering/colour.py); None: grey, the
    # paper's method, with `rules`. The colours of words and backgrounds, for colour only.
    colour: ChannelRules | None = None
    target_colours: TargetColours | None = None

    def __post_init__(self) -> None:
        # numpy takes any non-negative seed; the bound keeps seeds 64-bit, as manifests store them.
        problem = SEED.problem(self.seed)
        if problem is not None:
            message = f"seed {problem}"
            raise InputError(message)


@dataclass(frozen=True)
class Rendered:
    """A render's result: its settings, each target's grid of ranks, the bias and trigger
    intensities per cell, and the images (bias, one trigger and one target per target)."""

    settings: RenderSettings
    targets: tuple[Grid, ...]
    bias: Intensities
    triggers: tuple[Intensities, ...]
    bias_image: RGB
    trigger_images: tuple[RGB, ...]
    notes: tuple[str, ...] = ()  # for the user: the letters of a word drawn narrow to fit

    @cached_property
    def target_images(self) -> tuple[RGB, ...]:
        """Each target as the paper's figures show it: drawn when first asked for (by the
        stills and sheets), since a video shows only the bias and trigger images."""
        levels, geometry = self.settings.rules.levels, self.settings.geometry
        if self.settings.colour is not None:
            from afterimage_video.rendering.colour import colour_target_image

            return tuple(
                colour_target_image(t, self.settings.colour, geometry) for t in self.targets
            )
        return tuple(target_image(t, levels, geometry) for t in self.targets)

    def stills(self) -> dict[str, RGB]:
        """The still images by file name: bias.png, trigger-K.png, target-K.png."""
        named = {"bias.png": self.bias_image}
        for k, image in enumerate(self.trigger_images, 1):
            named[f"trigger-{k}.png"] = image
        for k, image in enumerate(self.target_images, 1):
            named[f"target-{k}.png"] = image
        return named


def with_word_levels(spec: TargetSpec, rules: RuleSet) -> TargetSpec:
    """A text target with its word and background levels chosen for this rule set."""
    if not isinstance(spec, TextTarget):
        return spec
    level, background = word_levels(rules, spec.level, spec.background)
    return replace(spec, level=level, background=background)


def render(settings: RenderSettings) -> Rendered:
    """Targets to the bias image and one blurred trigger image per target."""
    geometry, rules = settings.geometry, settings.rules
    check_blur(settings.blur, geometry.square)
    check_budget(geometry, len(settings.targets))
    # The built-in rule sets fit the naive model (the tests hold each to it): only a rule set
    # of the user's own is checked here, which spares every render of f1..f6 the model.
    if settings.colour is not None:
        return _render_colour(settings, settings.colour)
    if not settings.ignore_naive_model and rules not in BUILTIN_RULE_SETS.values():
        from afterimage_video.rules.naive_model import require_consistent

        require_consistent(rules)
    specs = tuple(with_word_levels(spec, rules) for spec in settings.targets)
    try:
        order = background_order(rules)
        layers = tuple(checked_layer(spec, geometry, rules.levels, order) for spec in specs)
    except WordMisfitError as error:
        # Only here is the blur known: a suggested smaller square must stay >= it.
        raise WordMisfitError(error.misfit, settings.blur) from None
    targets = tuple(layer.ranks for layer in layers)
    encoded = encode_sequence(targets, rules, settings.seed)
    return Rendered(
        settings=settings,
        targets=targets,
        bias=encoded.bias,
        triggers=encoded.triggers,
        bias_image=bias_image(encoded.bias, geometry, settings.crosshair),
        trigger_images=tuple(
            trigger_image(t, geometry, settings.blur, settings.crosshair) for t in encoded.triggers
        ),
        notes=tuple(note for layer in layers for note in layer.notes),
    )


def _render_colour(settings: RenderSettings, channels: ChannelRules) -> Rendered:
    """A colour render: the method in each channel (see rendering/colour.py)."""
    from afterimage_video.rendering.colour import render_channels

    if not settings.ignore_naive_model:
        from afterimage_video.rules.naive_model import require_consistent

        for rules in channels.rules:
            if rules not in BUILTIN_RULE_SETS.values():
                require_consistent(rules)
    made = render_channels(
        settings.targets,
        channels,
        settings.target_colours,
        settings.seed,
        settings.geometry,
        settings.blur,
        settings.crosshair,
    )
    return Rendered(
        settings=settings,
        targets=made.targets,
        bias=made.bias,
        triggers=made.triggers,
        bias_image=made.bias_image,
        trigger_images=made.trigger_images,
        notes=made.notes,
    )
