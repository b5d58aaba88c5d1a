"""The render command's options: their argparse definitions, and the options they give,
merged with a preset's (the command line wins). Apart from the parser's other commands so
that the pages (player, experiment, calibration), which take what render takes, share it."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import replace
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

from afterimage_video import limits
from afterimage_video.errors import InputError, RuleSetError
from afterimage_video.sequences.containment import ALLOW_FLAG

# Only what every command needs is imported here; each command imports its own modules
# when it runs (a render numpy and its shapes' readers, `rules list` none of them), so
# that --help, --version and the listings start in a blink.
if TYPE_CHECKING:
    from afterimage_video.output.export.clash import Input
    from afterimage_video.rendering.display import DisplayProfile
    from afterimage_video.rendering.viewing import Viewing
    from afterimage_video.rules.ruleset import RuleSet
    from afterimage_video.sequences.options import SequenceOptions
    from afterimage_video.sequences.presets import Preset


def bounded(bound: limits.WholeRange) -> Callable[[str], int]:
    """An argparse type: a whole number within `bound`, or an error naming the option."""

    def parse(text: str) -> int:
        value = bound.parse(text)
        if isinstance(value, str):
            raise argparse.ArgumentTypeError(value)
        return value

    return parse


def fps_argument(text: str) -> Fraction:
    """An argparse type: a frame rate (see framerate.parse_fps), or an error naming it."""
    from afterimage_video.output.timing.framerate import parse_fps

    fps = parse_fps(text)
    if isinstance(fps, str):
        raise argparse.ArgumentTypeError(fps)
    return fps


def _add_sheet_options(add: Any) -> None:
    add("--sheet", type=Path, metavar="SHEET.png", help="contact sheet: bias, triggers, targets")
    add(
        "--sheet-crop",
        metavar="WxH",
        help="crop the sheet's images to their middle WxH px around the crosshair",
    )
    add(
        "--ignore-naive-model",
        action="store_true",
        help="render a rule set even if its pairs contradict the naive model (Section 2.3)",
    )
    add_allow_outside(add)


def add_allow_outside(add: Any) -> None:
    """The flag that lets a preset name files outside its folder."""
    add(
        ALLOW_FLAG,
        action="store_true",
        help="let a preset name files outside its own folder (trust the preset)",
    )


def add_preview_options(add: Any) -> None:
    """`render`'s options for the predicted afterimage (perception.previews)."""
    add(
        "--preview",
        type=Path,
        metavar="DIR",
        help="write preview-K.png: the predicted afterimage at the onset of trigger K",
    )
    add(
        "--preview-video",
        type=Path,
        metavar="OUT.mp4",
        help="write an MP4 of one play as the viewer is predicted to see it, the afterimage"
        " fading on the triggers and any rest",
    )
    add(
        "--audit",
        action="store_true",
        help="after rendering, warn where a target shows in the bias or trigger alone",
    )


def add_render_options(render_parser: argparse.ArgumentParser) -> None:
    """Every option of `render` (targets, rule set, sizes, timing, outputs) on its parser."""
    from afterimage_video.cli.options.colour import add_colour_options
    from afterimage_video.cli.options.target import add_target_options
    from afterimage_video.rendering.images import DEFAULT_BLUR
    from afterimage_video.rendering.pipeline import DEFAULT_SEED

    add_target_options(render_parser)
    add = render_parser.add_argument
    add(
        "--rules",
        metavar="f1..f6|RULES.toml",
        help="rule set (default f6); in colour one for all channels or one each, f6,f2,f6",
    )
    add_colour_options(add)
    add(
        "--seed",
        type=bounded(limits.SEED),
        help=f"seed of the random pair choice, 0..2**63-1 (default {DEFAULT_SEED})",
    )
    add(
        "--square",
        type=bounded(limits.SQUARE),
        metavar="M",
        help="cell size m in px, at most the image's shorter side (default 25)",
    )
    add(
        "--blur",
        type=bounded(limits.BLUR),
        metavar="N",
        help=f"trigger box blur n, 1..m (default {DEFAULT_BLUR})",
    )
    add("--size", metavar="WxH", help="image size, 16..8192 px a side (default 800x600)")
    add(
        "--viewing",
        metavar="DPI[@CM]",
        help="the display's pixels per inch and the viewing distance in cm (default 60):"
        " scale the defaults of --size, --square, --blur and the crosshair by"
        " (DPI/98) x (CM/60), so they subtend the paper's angles (98 dpi from 60 cm)",
    )
    add(
        "--display",
        metavar="PROFILE.toml|NAME",
        help="a display profile (calibrate; displays list): its viewing, unless --viewing is"
        " given, and its tuned version of the rule set in effect",
    )
    add("--stills", type=Path, metavar="DIR", help="write bias.png, trigger-K.png, target-K.png")
    add(
        "-o",
        "--output",
        type=Path,
        metavar="OUT",
        help="OUT.mp4 or OUT.gif: the video, plus its manifest OUT.json (OUT.json: manifest"
        " only; OUT.glb or OUT.gltf: a glTF scene)",
    )
    _add_sheet_options(add)
    add_preview_options(add)
    _add_video_options(render_parser)


def _add_video_options(render_parser: argparse.ArgumentParser) -> None:
    """Timeline and video options of `render`; given ones override a preset's values."""
    from afterimage_video.cli.options.delivery import add_delivery_options, add_exhibition_options
    from afterimage_video.cli.options.target import number_argument
    from afterimage_video.output.export.mp4_options import DEFAULT_CRF
    from afterimage_video.output.timing.timeline import ORDERS

    parse_crf = number_argument(limits.crf_problem, "crf {text} is not a number")
    add = render_parser.add_argument
    add(
        "preset",
        nargs="?",
        metavar="PRESET.toml",
        help="a preset file or the name of a packaged preset (presets list); options override it",
    )
    add(
        "--fps",
        type=fps_argument,
        metavar="F",
        help="frames a second, 1..240: a whole number, a fraction such as 24000/1001, or"
        " 23.976, 29.97, 47.952, 59.94, 119.88 (each exactly N x 1000/1001; default 30)",
    )
    add(
        "--bias-seconds",
        metavar="S",
        help="bias duration, at most 1 hour (default 20 s; 30 s with several triggers)",
    )
    add(
        "--trigger-seconds",
        metavar="S[,S...]",
        help="trigger durations (default 5; with several triggers 1.5,5: first ones, last)",
    )
    add(
        "--order",
        choices=ORDERS,
        help="afterimage: bias, then trigger(s) (default); normal: trigger(s) first, the control",
    )
    add_delivery_options(add)
    add_exhibition_options(add)
    add(
        "--crf",
        type=parse_crf,
        help=f"MP4 quality of the browser profile, 0..51 (default {DEFAULT_CRF:g})",
    )
    add(
        "--loop",
        type=bounded(limits.PLAYS),
        metavar="N",
        help="times to play, at most 65536: GIF 0 = forever (default); MP4: the sequence N"
        " times (default 1), 24 hours at most in all",
    )


# The option that sets each of SequenceOptions' fields, to name it in messages.
FLAGS = {
    "rules": "--rules",
    "seed": "--seed",
    "size": "--size",
    "square": "--square",
    "blur": "--blur",
    "fps": "--fps",
    "bias_seconds": "--bias-seconds",
    "trigger_seconds": "--trigger-seconds",
    "order": "--order",
    "profile": "--profile",
    "crf": "--crf",
    "loop": "--loop",
    "viewing": "--viewing",
    "display": "--display",
    "channels": "--channels",
    "channel_rules": "--rules",
    "text_colour": "--text-colour",
    "background_colour": "--background-colour",
}


def _size(text: str) -> tuple[int, int]:
    from afterimage_video.grid import parse_size, size_problem

    width, height = parse_size(text, "--size")
    problem = size_problem(width, height)
    if problem is not None:
        message = f"--size {problem}"
        raise InputError(message)
    return width, height


def _viewing(text: str) -> Viewing:
    from afterimage_video.rendering.viewing import parse_viewing

    viewing = parse_viewing(text)
    if isinstance(viewing, str):
        message = f"--viewing {viewing}"
        raise InputError(message)
    return viewing


def _rules(text: str) -> RuleSet:
    """The rule set --rules names; its errors say that they are about --rules."""
    from afterimage_video.rules.ruleset import resolve_rule_set

    try:
        return resolve_rule_set(text)
    except RuleSetError as error:
        message = f"--rules: {error}"
        raise RuleSetError(message) from None


def timing_args(
    args: argparse.Namespace,
) -> tuple[Fraction | None, tuple[Fraction, ...] | None]:
    """--bias-seconds and --trigger-seconds as given (None where not), read exactly."""
    from afterimage_video.output.timing.timeline import parse_seconds, parse_seconds_list

    bias = None if args.bias_seconds is None else parse_seconds(args.bias_seconds, "--bias-seconds")
    triggers = args.trigger_seconds
    return bias, None if triggers is None else parse_seconds_list(triggers, "--trigger-seconds")


def options_from_args(args: argparse.Namespace) -> SequenceOptions:
    """The options given on the command line but the targets; None where one was not given."""
    from afterimage_video.cli.options.colour import colour_args
    from afterimage_video.sequences.options import SequenceOptions

    bias_seconds, trigger_seconds = timing_args(args)
    colour = colour_args(args)
    per_channel = colour.get("channel_rules") is not None
    return SequenceOptions(
        **colour,
        rules=None if args.rules is None or per_channel else _rules(args.rules),
        seed=args.seed,
        size=None if args.size is None else _size(args.size),
        square=args.square,
        blur=args.blur,
        fps=args.fps,
        bias_seconds=bias_seconds,
        trigger_seconds=trigger_seconds,
        order=args.order,
        profile=args.profile,
        crf=args.crf,
        loop=args.loop,
        viewing=None if args.viewing is None else _viewing(args.viewing),
        display=None if args.display is None else _display(args.display),
    )


def _display(name: str) -> DisplayProfile:
    from afterimage_video.sequences.displays import command_line_display

    return command_line_display(name)


def _preset(name: str, allow_outside: bool) -> Preset:
    from afterimage_video.sequences.catalogue import find_preset
    from afterimage_video.sequences.presets import load_preset  # only for a preset named

    return load_preset(find_preset(name), allow_outside)


def combined_options(args: argparse.Namespace) -> tuple[SequenceOptions, tuple[str, ...]]:
    """The preset's options (if one is named) overridden by those given, checked together,
    and notes on the preset's keys that the command line left unused.

    Target settings given (--font, --fit, ...) apply to the command line's
    targets or, when it gives none, to the preset's.
    """
    from afterimage_video.cli.options.delivery import check_timecode_format
    from afterimage_video.cli.options.target import sequence_targets
    from afterimage_video.output.export.formats import format_of
    from afterimage_video.sequences.options import (
        SequenceOptions,
        Sources,
        check_sequence,
        displayed_options,
        unused_note,
        unused_preset_quality,
    )

    given = options_from_args(args)
    preset = None if args.preset is None else _preset(args.preset, args.allow_outside_paths)
    base = SequenceOptions() if preset is None else preset.options
    fmt = None if args.output is None else format_of(args.output)
    check_timecode_format(args, fmt)
    unused = unused_preset_quality(base, given, fmt)
    notes = tuple(unused_note(preset.path, base, key, fmt) for key in unused if preset)
    base = replace(base, **dict.fromkeys(unused))
    targets = sequence_targets(args, base.targets)
    options = replace(displayed_options(base, given), targets=targets or None)
    named = {} if preset is None else dict(Sources.of_preset(preset.path, base).named)
    named.update({name: flag for name, flag in FLAGS.items() if getattr(given, name) is not None})
    if given.display is not None and given.viewing is None:  # the display's, not the preset's
        named.pop("viewing", None)
    if "viewing" not in named and "display" in named:
        named["viewing"] = named["display"]
    check_sequence(options, fmt, Sources(named))
    return options, notes


def given_inputs(args: argparse.Namespace) -> tuple[Input, ...]:
    """The files the options name besides the targets (whose files the render finds itself):
    the preset and the files it names, a --rules file, a --display profile."""
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS

    inputs: list[Input] = []
    if args.preset is not None:
        from afterimage_video.sequences.presets import preset_inputs

        inputs += preset_inputs(_preset(args.preset, args.allow_outside_paths))
    for name in [] if args.rules is None else args.rules.split(","):
        if name.strip() not in BUILTIN_RULE_SETS:
            inputs.append(("the --rules file", Path(name.strip())))
    if args.display is not None:
        from afterimage_video.rendering.display import find_display

        inputs.append(("the --display profile", find_display(args.display)))
    return tuple(inputs)
