"""The calibration commands: `model fit`, `rules construct` (and `calibrate`, the page)."""

from __future__ import annotations

import argparse
import json
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

from afterimage_video.cli.commands.pages import text_writer
from afterimage_video.cli.terminal import tell_notes
from afterimage_video.errors import InputError

if TYPE_CHECKING:  # imported when a command runs, as main.py does
    from afterimage_video.output.export.clash import Input
    from afterimage_video.web.calibration import CalibrationTiming


def add_model_fit(model_commands: Any) -> None:
    fit = model_commands.add_parser(
        "fit", help="the model's gain for a display, from the calibration page's answers"
    )
    fit.add_argument("results", type=Path, metavar="RESULTS.json", help="the page's answers file")
    fit.add_argument(
        "-o", "--output", type=Path, metavar="PROFILE.toml", help="the display profile, fitted"
    )
    fit.add_argument("--json", action="store_true", help="print JSON")


def run_model_fit(args: argparse.Namespace) -> str:
    """The fit, written to -o if given; returns what to print."""
    # Imported here, as every command imports its own modules (cli/main.py).
    from afterimage_video.output.export.atomic import write_all
    from afterimage_video.output.export.clash import Written, refuse_clashes
    from afterimage_video.perception.construct import fitted_profile, read_calibration
    from afterimage_video.rendering.display import profile_toml

    if args.output is not None:
        refuse_clashes([Written("-o", args.output)], [("the results", args.results)])
    calibration = read_calibration(args.results)
    profile, fit = fitted_profile(calibration)
    if args.output is not None:
        write_all({args.output: text_writer(profile_toml(profile))})
    if args.json:
        document = {
            "display": profile.name,
            "tunes": fit.tunes,
            "k": fit.k,
            "paper_k": fit.paper_k,
            "gain_ratio": fit.ratio,
            "residual": fit.residual,
            "determined": fit.determined,
        }
        return json.dumps(document, indent=2)
    return (
        f"display {profile.name} (gamma {profile.gamma:g}), {fit.tunes} tuned on it:"
        f" k = {fit.k:.3f} (the paper's {fit.tunes}: {fit.paper_k:.3f}), gain ratio"
        f" {fit.ratio:.3f}, residual {fit.residual:.4f}"
    )


def add_rules_construct(rules_commands: Any) -> None:
    construct = rules_commands.add_parser(
        "construct", help="build a rule set's intensities for a display from its fitted model"
    )
    construct.add_argument("name", choices=("f2", "f3", "f4", "f5", "f6"), metavar="f2..f6")
    construct.add_argument(
        "--display",
        required=True,
        metavar="PROFILE.toml|NAME",
        help="the display profile (model fit writes one; displays list shows the shipped ones)",
    )
    construct.add_argument(
        "-o", "--output", type=Path, required=True, metavar="OUT.toml", help="the rule-set file"
    )


def run_rules_construct(args: argparse.Namespace) -> str:
    """The rule set built and written to -o; returns what to print."""
    from afterimage_video.output.export.atomic import write_all
    from afterimage_video.output.export.clash import Written, refuse_clashes
    from afterimage_video.perception.construct import construct
    from afterimage_video.rendering.display import rule_set_toml
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
    from afterimage_video.sequences.displays import command_line_display

    refuse_clashes([Written("-o", args.output)], display_inputs(args.display))
    profile = command_line_display(args.display)
    rules = construct(args.name, profile)
    write_all({args.output: text_writer(rule_set_toml(rules))})
    paper = BUILTIN_RULE_SETS[args.name]
    moved = ", ".join(
        f"({new.bias:g}, {new.trigger:g}) -> a{new.rank} (paper: {old.bias:g}, {old.trigger:g})"
        for new, old in zip(rules.pairs, paper.pairs, strict=True)
        if new != old
    )
    return (
        f"{rules.name}: {moved or 'the paper pairs, unchanged'}\n"
        f"  the properties of {args.name}: rules show {args.output}"
    )


TUNABLE = ("f2", "f3", "f4", "f5", "f6")


def add_calibrate(calibrate: argparse.ArgumentParser) -> None:
    add = calibrate.add_argument
    add("--rules", choices=TUNABLE, default="f6", metavar="f2..f6", help="rule set (default f6)")
    add(
        "--viewing",
        metavar="DPI[@CM]",
        help="the display the trials are drawn for (default the --display's, else 98@60)",
    )
    add(
        "--display",
        metavar="PROFILE.toml|NAME",
        help="a display profile: its viewing, and its model's predictions as the first trials",
    )
    add("--seed", type=int, default=0, help="seed of the trials' random pair choice (default 0)")
    add(
        "--channels",
        choices=("rgb", "lms"),
        help="tune the rule set once per primary (rgb), its greys in that primary alone",
    )
    add("--bias-seconds", metavar="S", help="bias of each trial (default 20 s, the paper's)")
    add("--trigger-seconds", metavar="S", help="trigger of each trial (default 5 s)")
    add("--rest-seconds", metavar="S", help="rest between trials, to let it fade (default 10 s)")
    add(
        "--sweep",
        action="store_true",
        help="instead of the page, labelled clips over a range of each tuned value (-o DIR)",
    )
    add("--sweep-step", type=float, default=0.04, metavar="D", help="between values (0.04)")
    add("--sweep-count", type=int, default=7, metavar="N", help="values a parameter (7)")
    add("--card-seconds", metavar="S", help="the card naming the value before a clip (4 s)")
    add(
        "-o",
        "--output",
        type=Path,
        required=True,
        metavar="OUT.html|DIR",
        help="the page; with --sweep, the folder of clips",
    )


def run_calibrate(args: argparse.Namespace) -> int:
    tell_notes(write_calibration(args))
    return 0


def write_calibration(args: argparse.Namespace) -> tuple[str, ...]:
    """Write the calibration page (or with --sweep its clips); returns notes for stderr."""
    from afterimage_video.cli.commands.pages import page_output
    from afterimage_video.output.export.atomic import write_all
    from afterimage_video.output.export.clash import Written, refuse_clashes
    from afterimage_video.perception.construct import predicted_values
    from afterimage_video.rendering.display import find_display, load_display
    from afterimage_video.rendering.viewing import display_geometry, parse_viewing
    from afterimage_video.rules.tuning import construction
    from afterimage_video.sequences.displays import command_line_display
    from afterimage_video.web.calibration import CalibrationRequest, calibration_page

    inputs = display_inputs(args.display)
    given = None if args.display is None else command_line_display(args.display)
    profile = given or load_display(find_display("paper-laptop"))
    viewing = profile.viewing
    if args.viewing is not None:
        parsed = parse_viewing(args.viewing)
        if isinstance(parsed, str):
            message = f"--viewing {parsed}"
            raise InputError(message)
        viewing = parsed
    starts = predicted_values(args.rules, profile)
    channels = _channels(args)
    if args.sweep:
        refuse_clashes([Written("-o", args.output, _swept)], inputs)
        return run_sweep(args, display_geometry(viewing), starts)
    output = page_output(args.output)
    refuse_clashes([Written("-o", output)], inputs)
    request = CalibrationRequest(
        construction=construction(args.rules),
        geometry=display_geometry(viewing),
        viewing=viewing,
        timing=calibration_timing(args),
        seed=args.seed,
        starts=starts,
        channels=channels,
    )
    write_all({output: text_writer(calibration_page(request))})
    return (f"calibration page for {args.rules} at --viewing {viewing.text}: {output}",)


def _channels(args: argparse.Namespace) -> tuple[str, ...] | None:
    """The primaries a --channels page tunes; lms and the sweep are refused, saying why."""
    if args.channels is None:
        return None
    if args.channels == "lms":
        message = (
            "calibrate --channels lms: the page tunes the display's primaries (rgb); a cone"
            " channel's trial would need every blended pixel taken through the cone matrix"
        )
        raise InputError(message)
    if args.sweep:
        message = "calibrate --channels with --sweep: the sweep's clips are grey; drop one"
        raise InputError(message)
    from afterimage_video.channels import CHANNEL_NAMES

    return CHANNEL_NAMES["rgb"]


def display_inputs(name: str | None) -> list[Input]:
    """The --display profile's file, where one is named (a shipped one's too)."""
    if name is None:
        return []
    from afterimage_video.rendering.display import find_display

    try:
        return [("the --display profile", find_display(name))]
    except InputError:  # no such profile: reading it says so, naming --display
        return []


def _swept(name: str) -> bool:
    """Whether a sweep writes a file of this name into its folder: its clips and index."""
    return name == "sweep.json" or name.lower().endswith(".mp4")


def run_sweep(
    args: argparse.Namespace, geometry: Any, starts: tuple[float, ...]
) -> tuple[str, ...]:
    """`calibrate --sweep`: the clips and their index, written all or none."""
    from afterimage_video.output.export.atomic import check_output_folder, write_all
    from afterimage_video.output.timing.timeline import parse_seconds
    from afterimage_video.rules.tuning import construction
    from afterimage_video.sequences.sweep import SweepRequest, sweep_outputs

    if not 1 <= args.sweep_count <= 41:
        message = f"--sweep-count {args.sweep_count}: give 1..41 values a parameter"
        raise InputError(message)
    if not 0.001 <= args.sweep_step <= 0.5:
        message = f"--sweep-step {args.sweep_step:g}: give a step from 0.001 to 0.5"
        raise InputError(message)
    check_output_folder(args.output)
    timing = calibration_timing(args)
    card = (
        Fraction(4)
        if args.card_seconds is None
        else parse_seconds(args.card_seconds, "--card-seconds")
    )
    request = SweepRequest(
        construction=construction(args.rules),
        geometry=geometry,
        starts=starts,
        step=args.sweep_step,
        count=args.sweep_count,
        bias_seconds=timing.bias_seconds,
        trigger_seconds=timing.trigger_seconds,
        seed=args.seed,
        card_seconds=card,
    )
    outputs = sweep_outputs(request, args.output)
    write_all(outputs)
    return (f"{len(outputs) - 1} clips and their index sweep.json in {args.output}",)


def calibration_timing(args: argparse.Namespace) -> CalibrationTiming:
    """The trials' seconds: those given (--bias-seconds, ...), the paper's otherwise."""
    from afterimage_video.output.timing.timeline import parse_seconds
    from afterimage_video.web.calibration import CalibrationTiming

    default = CalibrationTiming()
    seconds = {}
    for key, flag in (
        ("bias_seconds", "--bias-seconds"),
        ("trigger_seconds", "--trigger-seconds"),
        ("rest_seconds", "--rest-seconds"),
    ):
        text = getattr(args, key)
        seconds[key] = getattr(default, key) if text is None else parse_seconds(text, flag)
    return CalibrationTiming(**seconds)
