"""The `jspsych` command, and `experiment ... --jspsych`: jsPsych study folders.

`jspsych [PRESET...] [targets and options as render] -o DIR` renders each preset (or the
targets given) as `render` would and writes a study folder (web/jspsych/study.py): one
afterimage trial a sequence, in the timeline a researcher edits. Options given apply to every
preset; a video's own options (frame rate, profile, stills, cards, loops) are refused, since
the plugin shows the stills themselves and counts their durations in the display's frames.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path
from typing import Any

from afterimage_video.cli.terminal import tell_notes
from afterimage_video.errors import InputError

# render's options that a study uses; every other one belongs to a video file.
_STUDY_OPTIONS = {
    "command",
    "targets",
    "font",
    "letter_height",
    "fit",
    "offset",
    "text_level",
    "background_level",
    "thresholds",
    "rules",
    "seed",
    "square",
    "blur",
    "size",
    "viewing",
    "display",
    "output",
    "ignore_naive_model",
    "allow_outside_paths",
    "preset",
    "bias_seconds",
    "trigger_seconds",
    "order",
    "refresh_samples",
}


def add_jspsych(parser: argparse.ArgumentParser) -> None:
    from afterimage_video.cli.options.render import add_render_options

    parser.description = (
        "jspsych [PRESET...] [targets and options as render] -o DIR: a jsPsych 8"
        " study that runs from disk or any static server (JATOS, Pavlovia): index.html,"
        " jsPsych and its plugins, the afterimage plugin, the stimuli as PNG, and"
        " timeline.js to edit."
    )

    add_render_options(parser)
    add_refresh_samples(parser.add_argument)
    for action in parser._actions:
        if action.dest == "preset":
            action.nargs = "*"
            action.metavar = "PRESET"
            action.help = "presets (files or packaged names), one trial each; options override them"
        elif action.dest == "output":
            action.metavar = "DIR"
            action.help = "the study folder: new, empty, or one this command wrote (replaced)"
        elif action.dest not in _STUDY_OPTIONS:
            action.help = argparse.SUPPRESS


def add_refresh_samples(add: Any) -> None:
    from afterimage_video import limits
    from afterimage_video.cli.options.render import bounded

    add(
        "--refresh-samples",
        type=bounded(limits.REFRESH_SAMPLES),
        metavar="N",
        help="animation frames the refresh is measured over before every showing, 10..600"
        " (default 40: 0.7 s at 60 Hz)",
    )


def _refuse_video_options(args: argparse.Namespace) -> None:
    for action_dest, value in vars(args).items():
        if action_dest in _STUDY_OPTIONS or value in (None, False, []):
            continue
        flag = "--" + action_dest.replace("_", "-")
        message = (
            f"{flag} is for video files; a jsPsych study shows the still images themselves and"
            " counts their durations in the display's own frames"
        )
        raise InputError(message)


def study_output(output: Path | None) -> Path:
    if output is None:
        message = "no -o: give the study folder to write, -o DIR"
        raise InputError(message)
    if output.suffix.lower() in (".html", ".htm", ".zip"):
        message = f"-o {output}: a jsPsych study is a folder; give -o DIR (index.html goes in it)"
        raise InputError(message)
    return output


def _stimulus_name(preset: str | None, index: int) -> str:
    if preset is None:
        return "stimulus" if index == 1 else f"stimulus-{index}"
    return Path(preset).stem


def run_jspsych(args: argparse.Namespace) -> int:
    """Writes the study, then its notes."""
    tell_notes(write_study(args))
    return 0


def write_study(args: argparse.Namespace) -> list[str]:
    """Writes the study; returns the notes to print."""
    from afterimage_video.cli.options.render import combined_options, given_inputs
    from afterimage_video.output.export.export import target_inputs
    from afterimage_video.output.timing.timeline import bias_duration, trigger_durations
    from afterimage_video.program import PROG
    from afterimage_video.rendering.pipeline import render
    from afterimage_video.sequences.catalogue import find_preset, preset_title
    from afterimage_video.sequences.options import render_settings
    from afterimage_video.shapes.target import TextTarget
    from afterimage_video.web.jspsych.folder import (
        check_study_folder,
        refuse_inputs_inside,
        write_study_folder,
    )
    from afterimage_video.web.jspsych.study import StudyStimulus, study_files

    _refuse_video_options(args)
    output = study_output(args.output)
    presets: list[str | None] = list(args.preset) or [None]
    if len(presets) > 1 and args.targets:
        message = (
            "several presets with targets (--text, --svg, ...): give the presets or the targets"
        )
        raise InputError(message)
    check_study_folder(output)
    planned = []
    for index, preset in enumerate(presets, 1):
        one = argparse.Namespace(**{**vars(args), "preset": preset})
        options, notes = combined_options(one)
        settings = replace(render_settings(options), ignore_naive_model=args.ignore_naive_model)
        refuse_inputs_inside(output, [*target_inputs(settings.targets), *given_inputs(one)])
        planned.append((_stimulus_name(preset, index), preset, options, settings, notes))
    stimuli = []
    all_notes: list[str] = []
    for name, preset, options, settings, notes in planned:
        rendered = render(settings)
        triggers = len(rendered.trigger_images)
        words = [t.word for t in settings.targets if isinstance(t, TextTarget)]
        stimuli.append(
            StudyStimulus(
                name=name,
                rendered=rendered,
                bias_seconds=bias_duration(options.bias_seconds, triggers),
                trigger_seconds=trigger_durations(options.trigger_seconds, triggers),
                order=options.order or "afterimage",
                target=words[0] if len(words) == 1 == len(settings.targets) else "",
                preset=preset,
            )
        )
        all_notes += [*notes, *rendered.notes]
    title = preset_title(find_preset(presets[0])) if presets[0] and len(presets) == 1 else PROG
    files = study_files(title, stimuli, refresh_samples=args.refresh_samples)
    write_study_folder(output, files, "jspsych")
    return all_notes


def run_experiment_study(args: argparse.Namespace, design_path: Path) -> None:
    """`experiment DESIGN --jspsych -o DIR`: the design's session as a study folder."""
    from afterimage_video.cli.options.render import timing_args
    from afterimage_video.web.design import load_design
    from afterimage_video.web.experiment import Overrides, design_inputs
    from afterimage_video.web.jspsych.design_study import design_study_files
    from afterimage_video.web.jspsych.folder import (
        check_study_folder,
        refuse_inputs_inside,
        write_study_folder,
    )

    output = study_output(args.output)
    bias_seconds, trigger_seconds = timing_args(args)
    overrides = Overrides(bias_seconds=bias_seconds, trigger_seconds=trigger_seconds)
    design = load_design(design_path)
    check_study_folder(output)
    refuse_inputs_inside(output, design_inputs(design, args.allow_outside_paths))
    files = design_study_files(design, overrides, args.allow_outside_paths, args.refresh_samples)
    write_study_folder(output, files, "experiment --jspsych")
