"""The predicted afterimage of a colour render, and the exclusivity audit in every view.

Model. Each cone class adapts on its own (the paper's Section 1.2: the cells
that respond to green and blue light adapt to a red figure, the others do
not), which is von Kries' coefficient law of chromatic adaptation (von Kries
1905; the Hunt-Pointer-Estevez cone space is the one used with it). So the
grey model of :mod:`perception.model` runs once per channel, with the gain k
fitted to that channel's rule set (:func:`previews.rule_set_params`): the
percept of channel c is t_c + k_c w (t_c - b~_c). On the lms basis the
channels are the cone excitations the display gives (:mod:`channels`); on the
rgb basis each primary stands for the cone class it drives most, which the
primaries' cross-talk makes only approximately so (docs/colour.md).

Audit. A viewer may see a shape in any one channel, in the light and dark of
the whole (luminance) or in its hue (the red-green and blue-yellow opponent
signals). Each of the bias, the trigger and the predicted afterimage is
therefore scored in six views, each against every target colour's cells (one
colour against the rest: for a word, the word), and for a word tesseract tries
to read it in each view. The bias and the trigger must show the target in no
view; the afterimage in at least one.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from afterimage_video.arrays import RGB, Grey, Intensities
from afterimage_video.channels import from_display, luminance, opponent, to_display
from afterimage_video.perception.audit import (
    RECOGNISABLE_SCORE,
    _word_box,
    best_reads,
    ocr_variants,
    score_document,
    shape_score,
    verdict_warnings,
    verdicts_document,
)
from afterimage_video.perception.model import ModelParams, adapted, gain, onset
from afterimage_video.perception.ocr import same_word, tesseract_path
from afterimage_video.perception.previews import (
    Fading,
    OnScreen,
    Seconds,
    Shown,
    rule_set_params,
    screens_seen,
)
from afterimage_video.rendering.colour import cell_colours
from afterimage_video.rendering.images import (
    Crosshair,
    blurred_cells,
    cells_to_pixels,
    draw_crosshair,
    to_greys,
)
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.rendering.viewing import Viewing
from afterimage_video.rules.colour import ChannelRules
from afterimage_video.shapes.target import TextTarget

IMAGES = ("bias", "trigger", "afterimage")
VIEWS = ("channel 1", "channel 2", "channel 3", "luminance", "red-green", "blue-yellow")


def _channels_of(rendered: Rendered) -> ChannelRules:
    channels = rendered.settings.colour
    if channels is None:
        message = "a colour render was expected"
        raise ValueError(message)
    return channels


def shown_channels(rendered: Rendered) -> tuple[Intensities, tuple[Intensities, ...]]:
    """The bias and each trigger as displayed, without the crosshair, as channel intensities
    (3, height, width): what each cone class adapts to and then sees."""
    channels = _channels_of(rendered)
    settings = rendered.settings
    geometry, basis = settings.geometry, channels.basis

    def displayed(cells: Intensities, blur: int) -> Intensities:
        colours = cell_colours(cells, basis)
        planes = [
            blurred_cells(np.ascontiguousarray(colours[..., c]), geometry, blur) for c in range(3)
        ]
        return from_display(np.stack(planes, axis=-1) / 255.0, basis)

    bias = displayed(rendered.bias, 1)
    return bias, tuple(displayed(t, settings.blur) for t in rendered.triggers)


@dataclass(frozen=True)
class ChannelFading:
    """The percept of one trigger in every channel, each channel's model of its own."""

    fadings: tuple[Fading, Fading, Fading]

    def at(self, after: float) -> Intensities:
        return np.stack([fading.at(after) for fading in self.fadings])


def channel_fadings(
    rendered: Rendered, seconds: Seconds, params: ModelParams | None, viewing: Viewing | None
) -> list[ChannelFading]:
    channels = _channels_of(rendered)
    bias, triggers = shown_channels(rendered)
    models = [rule_set_params(rules, params) for rules in channels.rules]
    shown = [Shown(bias[c], tuple(trigger[c] for trigger in triggers)) for c in range(3)]
    found = []
    for index in range(len(triggers)):
        first, second, third = (
            Fading(shown[c], index, models[c], seconds, viewing) for c in range(3)
        )
        found.append(ChannelFading((first, second, third)))
    return found


def percept_colour_rgb(percept: Intensities, basis: str, crosshair: Crosshair) -> RGB:
    """A percept (3, height, width) as the colour image a display would show for it (each
    channel clipped to what it shows), with the crosshair on top."""
    shown = to_display(np.clip(percept, 0.0, 1.0), "lms" if basis == "lms" else "rgb")
    return draw_crosshair(to_greys(shown), crosshair)


def colour_previews(
    rendered: Rendered,
    seconds: Seconds,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
) -> tuple[RGB, ...]:
    """The predicted afterimage at each trigger's onset, in colour."""
    basis = _channels_of(rendered).basis
    crosshair = rendered.settings.crosshair
    return tuple(
        percept_colour_rgb(fading.at(0.0), basis, crosshair)
        for fading in channel_fadings(rendered, seconds, params, viewing)
    )


def colour_seen_frames(
    rendered: Rendered,
    screens: Sequence[OnScreen],
    fps: float,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
) -> Iterator[RGB]:
    """What the viewer is predicted to see, frame by frame, as perception.previews.seen_frames
    has it for grey: every image after the bias with the bias's afterimage on it, each channel
    with its own adaptation and gain."""
    channels = _channels_of(rendered)
    basis, crosshair = channels.basis, rendered.settings.crosshair
    bias, _ = shown_channels(rendered)
    models = [rule_set_params(rules, params) for rules in channels.rules]
    adapted_bias = np.stack([adapted(bias[c], models[c], viewing) for c in range(3)])

    def after_bias(image: RGB, bias_seconds: float, frames: range) -> Iterator[RGB]:
        shown = from_display(image / 255.0, basis)
        difference = shown - adapted_bias
        for frame in frames:
            weights = [gain(model, onset(bias_seconds, frame / fps)) for model in models]
            percept = shown + np.array(weights)[:, None, None] * difference
            yield percept_colour_rgb(percept, basis, crosshair)

    return screens_seen(screens, fps, after_bias)


def views(channels: Intensities, basis: str) -> dict[str, Intensities]:
    """The six views of an image given as channel intensities (3, height, width)."""
    shown = to_display(np.clip(channels, 0.0, 1.0), "lms" if basis == "lms" else "rgb")
    if basis == "rgb":  # the rgb percept may leave [0, 1]: its views keep the whole of it
        shown = np.moveaxis(np.asarray(channels, dtype=np.float64), 0, -1)
    red_green, blue_yellow = opponent(shown)
    found = {VIEWS[c]: np.asarray(channels[c], dtype=np.float64) for c in range(3)}
    found |= {"luminance": luminance(shown), "red-green": red_green, "blue-yellow": blue_yellow}
    return found


def colour_patterns(target: np.ndarray[Any, Any], rendered: Rendered) -> list[Intensities]:
    """One pattern per colour the target uses: 1 on its cells, 0 elsewhere, as pixels."""
    codes = target[0] * 10_000 + target[1] * 100 + target[2]
    geometry = rendered.settings.geometry
    return [
        cells_to_pixels((codes == code).astype(np.uint8), geometry).astype(np.float64)
        for code in np.unique(codes)
    ]


@dataclass(frozen=True)
class ViewVerdict:
    score: float
    ocr: str | None
    recognisable: bool


@dataclass(frozen=True)
class ColourImageVerdict:
    views: dict[str, ViewVerdict]

    @property
    def recognisable(self) -> bool:
        return any(view.recognisable for view in self.views.values())

    @property
    def seen_in(self) -> tuple[str, ...]:
        return tuple(name for name, view in self.views.items() if view.recognisable)

    @property
    def strongest(self) -> str:
        """The view that shows the target most: one it is recognisable in first, then the
        highest score (what a one-line summary, the studio's, gives for the image)."""
        return max(
            self.views, key=lambda name: (self.views[name].recognisable, self.views[name].score)
        )


@dataclass(frozen=True)
class ColourTargetVerdict:
    target: str
    images: dict[str, ColourImageVerdict]

    @property
    def leaking(self) -> tuple[str, ...]:
        return tuple(name for name in ("bias", "trigger") if self.images[name].recognisable)

    @property
    def exclusive(self) -> bool:
        return self.images["afterimage"].recognisable and not self.leaking


@dataclass(frozen=True)
class ColourAudit:
    targets: tuple[ColourTargetVerdict, ...]
    ocr: str
    view_names: tuple[str, ...]

    @property
    def exclusive(self) -> bool:
        return all(target.exclusive for target in self.targets)


def _named_views(channels: ChannelRules) -> tuple[str, ...]:
    return (*channels.channel_names, *VIEWS[3:])


def audit_colour(
    rendered: Rendered,
    seconds: Seconds,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
    ocr: bool = True,
) -> ColourAudit:
    """Every target's bias, trigger and predicted afterimage, in every view."""
    channels = _channels_of(rendered)
    basis, square = channels.basis, rendered.settings.geometry.square
    bias, triggers = shown_channels(rendered)
    fadings = channel_fadings(rendered, seconds, params, viewing)
    specs = rendered.settings.targets
    words = [spec.word if isinstance(spec, TextTarget) else None for spec in specs]
    tesseract = tesseract_path() if ocr else None
    per_target = [
        {
            "bias": views(bias, basis),
            "trigger": views(triggers[index], basis),
            "afterimage": views(fadings[index].at(0.0), basis),
        }
        for index in range(len(triggers))
    ]
    reads = _reads(rendered, per_target, words, tesseract)
    names = _named_views(channels)
    verdicts = []
    for index, spec in enumerate(specs):
        patterns = colour_patterns(rendered.targets[index], rendered)
        images = {}
        for image in IMAGES:
            found = {}
            for view, shown_name in zip(VIEWS, names, strict=True):
                picture = per_target[index][image][view]
                score = max(shape_score(pattern, picture, square) for pattern in patterns)
                read = reads.get((index, image, view))
                word = words[index]
                seen = score >= RECOGNISABLE_SCORE or (
                    read is not None and word is not None and same_word(read, word)
                )
                found[shown_name] = ViewVerdict(score, read, seen)
            images[image] = ColourImageVerdict(found)
        verdicts.append(ColourTargetVerdict(spec.label, images))
    if not ocr:
        note = "skipped (--no-ocr)"
    elif tesseract is None:
        note = "skipped: tesseract not found (Debian: apt-get install tesseract-ocr)"
    else:
        note = "used" if any(words) else "not needed (no words)"
    return ColourAudit(tuple(verdicts), note, names)


def _reads(
    rendered: Rendered,
    per_target: Sequence[dict[str, dict[str, Intensities]]],
    words: Sequence[str | None],
    tesseract: str | None,
) -> dict[tuple[int, str, str], str]:
    """What OCR read of each word's every image and view, all in one tesseract run."""
    if tesseract is None:
        return {}
    square = rendered.settings.geometry.square
    pages: list[Grey] = []
    owners: list[tuple[int, str, str]] = []
    for index, word in enumerate(words):
        if word is None:
            continue
        target = rendered.targets[index]
        codes = target[0] * 10_000 + target[1] * 100 + target[2]
        box = _word_box(codes, rendered.settings.geometry)
        for image in IMAGES:
            for view in VIEWS:
                variants = ocr_variants(per_target[index][image][view], box, square)
                pages += variants
                owners += [(index, image, view)] * len(variants)
    return best_reads(pages, owners, words, tesseract)


def _verdict_text(verdict: ColourTargetVerdict) -> str:
    if verdict.exclusive:
        return "exclusive to the afterimage"
    if verdict.leaking:
        parts = [
            f"the {name} ({', '.join(verdict.images[name].seen_in)})" for name in verdict.leaking
        ]
        return "LEAKS: recognisable in " + " and ".join(parts)
    return "NOT SHOWN: the predicted afterimage does not show it in any view"


def colour_audit_text(audit: ColourAudit, rules_name: str) -> str:
    lines = []
    for verdict in audit.targets:
        lines.append(f"{verdict.target} ({rules_name}): {_verdict_text(verdict)}")
        lines.append("  " + " " * 11 + "".join(f"{name:>13}" for name in audit.view_names))
        for image in IMAGES:
            views_found = verdict.images[image].views
            cells = "".join(
                f"{views_found[name].score:>12.2f}{'*' if views_found[name].recognisable else ' '}"
                for name in audit.view_names
            )
            lines.append(f"  {image:<11}{cells}")
    lines.append(
        f"score per view (* recognisable: a score of {RECOGNISABLE_SCORE} or more, or OCR"
        f" reading the word); OCR {audit.ocr}"
    )
    return "\n".join(lines)


def colour_audit_document(audit: ColourAudit) -> dict[str, Any]:
    def view(found: ViewVerdict) -> dict[str, Any]:
        return score_document(found.score, found.ocr, found.recognisable)

    def image(verdict: ColourTargetVerdict, name: str) -> dict[str, Any]:
        # The strongest view's score and reading under the grey audit's keys, then every view.
        found = verdict.images[name]
        strongest = found.strongest
        return {
            **view(found.views[strongest]),
            "recognisable": found.recognisable,
            "view": strongest,
            "views": {name: view(seen) for name, seen in found.views.items()},
        }

    return {**verdicts_document(audit, image), "views": list(audit.view_names)}


def colour_audit_warnings(audit: ColourAudit) -> tuple[str, ...]:
    return verdict_warnings(audit, _verdict_text)
