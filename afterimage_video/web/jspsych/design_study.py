"""A design's session (by default the paper's, Section 3.2) as a jsPsych study folder.

The stimuli are the design's presets, rendered as the experiment page renders them; the
timeline (experiment-timeline.js, written as the folder's timeline.js) runs the design's
blocks as the page does, under the condition's timing, and jsPsych saves the data. The
design goes into study.js as the page gets it: texts, timing per condition, blocks, and
every stimulus' rule set and target word.
"""

from __future__ import annotations

from typing import Any

from afterimage_video.errors import InputError
from afterimage_video.output.timing.timeline import bias_duration, trigger_durations
from afterimage_video.web.design import CONDITIONS, Design
from afterimage_video.web.experiment import (
    Overrides,
    blocks_data,
    condition_timing,
    render_stimulus,
    target_word,
)
from afterimage_video.web.jspsych.study import (
    DESIGN_TIMELINE,
    StudyStimulus,
    study_files,
)


def _seconds(value: Any) -> float | int:
    return int(value) if value.denominator == 1 else float(value)


def design_data(design: Design, overrides: Overrides, targets: dict[str, Any]) -> dict[str, Any]:
    timing = condition_timing(design, overrides)
    return {
        "title": design.title,
        "question": design.question,
        "texts": dict(design.texts),
        "timing": {
            condition: {
                "bias_seconds": _seconds(timing[condition].bias_seconds),
                "trigger_seconds": [_seconds(s) for s in timing[condition].trigger_seconds],
            }
            for condition in CONDITIONS
        },
        "stimuli": targets,
        "blocks": blocks_data(design),
    }


def _check_timing(design: Design, overrides: Overrides, name: str, triggers: int) -> None:
    """Refuse now what the plugin would refuse in the participant's browser: trigger
    durations that do not fit the stimulus' triggers, in either condition."""
    for condition, given in condition_timing(design, overrides).items():
        try:
            trigger_durations(given.trigger_seconds, triggers)
        except InputError as error:
            message = f"{design.path}: key 'timing.{condition}' for {name!r}: {error}"
            raise InputError(message) from None


def design_study_files(
    design: Design,
    overrides: Overrides | None = None,
    allow_outside: bool = False,
    refresh_samples: int | None = None,
) -> dict[str, bytes]:
    """The study folder's files for `design`: every stimulus its blocks show."""
    overrides = overrides or Overrides()
    timing = condition_timing(design, overrides)["afterimage"]
    used = dict.fromkeys(name for block in design.blocks for name in block.stimuli)
    stimuli = []
    targets = {}
    for name in used:
        stimulus = design.stimuli[name]
        rendered = render_stimulus(stimulus, allow_outside)
        triggers = len(rendered.trigger_images)
        _check_timing(design, overrides, name, triggers)
        target = target_word(design, stimulus, rendered)
        stimuli.append(
            StudyStimulus(
                name=name,
                rendered=rendered,
                bias_seconds=bias_duration(timing.bias_seconds, triggers),
                trigger_seconds=trigger_durations(timing.trigger_seconds, triggers),
                order="afterimage",
                target=target,
                preset=stimulus.preset,
            )
        )
        targets[name] = {"rules": rendered.settings.rules.name, "target": target}
    data = design_data(design, overrides, targets)
    return study_files(design.title, stimuli, DESIGN_TIMELINE, data, refresh_samples)
