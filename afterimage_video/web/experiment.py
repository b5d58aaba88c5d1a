"""The experiment page: a design's stimuli rendered and put into one HTML file.

Every stimulus is a preset rendered as `render` would render it (so the page
shows the very images of `render PRESET --stills`); the design's timing, not
the preset's, decides how long each image shows, per condition.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from afterimage_video.errors import InputError
from afterimage_video.output.export.clash import Input
from afterimage_video.output.timing.shown import sequence_images
from afterimage_video.output.timing.timeline import Timing
from afterimage_video.rendering.pipeline import Rendered, render
from afterimage_video.sequences.catalogue import find_preset
from afterimage_video.sequences.options import displayed_options, render_settings
from afterimage_video.sequences.presets import load_preset, preset_inputs
from afterimage_video.shapes.target import TextTarget
from afterimage_video.web.analysis import COLUMNS
from afterimage_video.web.design import CONDITIONS, ConditionTiming, Design, Stimulus
from afterimage_video.web.page import page_html, png_data_uri, surround_hex
from afterimage_video.web.player import segments_data, sequence_segments


@dataclass(frozen=True)
class Overrides:
    """Durations given on the command line, for both conditions (dry runs of a design)."""

    bias_seconds: Fraction | None = None
    trigger_seconds: tuple[Fraction, ...] | None = None


def condition_timing(design: Design, overrides: Overrides) -> dict[str, ConditionTiming]:
    timing = {}
    for condition in CONDITIONS:
        given = design.timing[condition]
        timing[condition] = ConditionTiming(
            overrides.bias_seconds or given.bias_seconds,
            overrides.trigger_seconds or given.trigger_seconds,
        )
    return timing


def target_word(design: Design, stimulus: Stimulus, rendered: Rendered) -> str:
    """The word a stimulus is to be recognised as: the design's, or its preset's only word."""
    if stimulus.target is not None:
        return stimulus.target.strip()
    words = [t.word for t in rendered.settings.targets if isinstance(t, TextTarget)]
    if len(words) == 1 and len(rendered.settings.targets) == 1:
        return words[0]
    recorded = any(stimulus.name in b.stimuli for b in design.blocks if b.kind == "trials")
    if recorded:
        message = (
            f"{design.path}: key 'stimuli.{stimulus.name}': its preset draws no single word;"
            " give target = the word a participant should report"
        )
        raise InputError(message)
    return ""


def design_inputs(design: Design, allow_outside: bool = False) -> list[Input]:
    """Every file the session page of `design` reads: the design, and the presets of the
    stimuli its blocks show with the files they name."""
    inputs: list[Input] = [("the design", design.path)]
    used = dict.fromkeys(name for block in design.blocks for name in block.stimuli)
    for name in used:
        preset = load_preset(find_preset(design.stimuli[name].preset), allow_outside)
        inputs += [(f"{role} (stimulus {name!r})", path) for role, path in preset_inputs(preset)]
    return inputs


def render_stimulus(stimulus: Stimulus, allow_outside: bool) -> Rendered:
    preset = load_preset(find_preset(stimulus.preset), allow_outside)
    return render(render_settings(displayed_options(preset.options)))  # as render shows it


def _segments(
    design: Design, stimulus: Stimulus, triggers: int, timing: Mapping[str, ConditionTiming]
) -> dict[str, list[dict[str, Any]]]:
    segments = {}
    for condition in CONDITIONS:
        given = timing[condition]
        try:
            shown = sequence_segments(
                Timing(
                    bias_seconds=given.bias_seconds,
                    trigger_seconds=given.trigger_seconds,
                    order=condition,
                ),
                triggers,
            )
        except InputError as error:
            message = f"{design.path}: key 'timing.{condition}' for {stimulus.name!r}: {error}"
            raise InputError(message) from None
        data = segments_data(shown)
        segments[condition] = [{**s, "image": f"{stimulus.name}/{s['image']}"} for s in data]
    return segments


def experiment_data(
    design: Design, overrides: Overrides = Overrides(), allow_outside: bool = False
) -> dict[str, Any]:
    timing = condition_timing(design, overrides)
    used = dict.fromkeys(name for block in design.blocks for name in block.stimuli)
    images: dict[str, str] = {}
    stimuli: dict[str, Any] = {}
    triggers_shown = []
    in_colour = False
    size = None
    for name in used:
        stimulus = design.stimuli[name]
        rendered = render_stimulus(stimulus, allow_outside)
        shape = rendered.bias_image.shape[:2]
        if size is not None and shape != size:
            message = (
                f"{design.path}: key 'stimuli.{name}': its images are {shape[1]}x{shape[0]} px,"
                f" the others' {size[1]}x{size[0]}; one session shows one size"
            )
            raise InputError(message)
        size = shape
        for image, pixels in sequence_images(rendered).items():
            images[f"{name}/{image}"] = png_data_uri(pixels)
        triggers_shown.append(rendered.trigger_images[-1])
        in_colour = in_colour or rendered.settings.colour is not None
        stimuli[name] = {
            "rules": (rendered.settings.colour or rendered.settings.rules).name,
            "target": target_word(design, stimulus, rendered),
            "preset": stimulus.preset,
            "segments": _segments(design, stimulus, len(rendered.trigger_images), timing),
        }
    if size is None:
        message = f"{design.path}: key 'blocks': no block shows a stimulus"
        raise InputError(message)
    return {
        "title": design.title,
        "question": design.question,
        "texts": dict(design.texts),
        "width": int(size[1]),
        "height": int(size[0]),
        # The triggers' mean, channel by channel where a stimulus is in colour (each cone
        # class adapts to its own mean), as the player's; a grey design's mean grey.
        "surround": surround_hex(in_colour, *triggers_shown),
        "columns": list(COLUMNS),  # of the results' CSV, which the analysis reads back
        "images": images,
        "stimuli": stimuli,
        "blocks": blocks_data(design),
    }


def experiment_html(
    design: Design, overrides: Overrides = Overrides(), allow_outside: bool = False
) -> str:
    return page_html("experiment.html", experiment_data(design, overrides, allow_outside))


def blocks_data(design: Design) -> list[dict[str, Any]]:
    """The design's blocks as the experiment page and a jsPsych study read them."""
    return [
        {
            "name": block.name,
            "kind": block.kind,
            "title": block.title,
            "instructions": block.instructions,
            "order": block.order,
            "stimuli": list(block.stimuli),
        }
        for block in design.blocks
    ]
