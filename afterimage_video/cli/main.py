"""The command line: parses arguments, builds settings, calls the pipeline and writers.

Any :class:`AfterimageError` ends the run with exit status 2 and one
``afterimage-video: error: ...`` line, nothing written at the outputs; an
:class:`InternalError` (ffmpeg crashed) likewise, with status 1 and
``afterimage-video: internal error: ...``.
"""

from __future__ import annotations

import argparse
import errno
import os
import signal
import sys
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from afterimage_video.cli.pages import PAGE_COMMANDS, add_page_commands, run_page_command
from afterimage_video.cli.progress import progress_on
from afterimage_video.cli.render_args import (
    add_allow_outside,
    add_render_options,
    combined_options,
    given_inputs,
)
from afterimage_video.cli.stopping import stop_line, stop_status
from afterimage_video.cli.terminal import StdoutError, say, stdout_problem, tell
from afterimage_video.errors import AfterimageError, InputError, InternalError
from afterimage_video.printable import printable, shortened_quotes
from afterimage_video.program import PROG, package_version

# Only what every command needs is imported here; each command imports its own modules
# when it runs (a render numpy and its shapes' readers, `rules list` none of them), so
# that --help, --version and the listings start in a blink.
if TYPE_CHECKING:
    pass


class Parser(argparse.ArgumentParser):
    """argparse, but the usage is one line pointing to the help (that of `render` fills
    16), and the error, last as in argparse, starts with the program's name, subcommand
    or not. The message quotes the arguments given, which may hold control characters: they
    are escaped, as in every other line the tool prints."""

    def error(self, message: str) -> NoReturn:
        shown = shortened_quotes(printable(message))
        self.exit(2, f"usage: {self.prog} ... (see {self.prog} --help)\n{PROG}: error: {shown}\n")


class VersionAction(argparse.Action):
    """--version, with the version looked up only when asked for (the package metadata takes
    longer to read than the rest of the parser takes to build)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, help="show the version and exit")

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: str | Sequence[Any] | None,
        option_string: str | None = None,
    ) -> None:
        say(f"{PROG} {package_version()}")  # on stdout, as argparse's own version action
        parser.exit()


def build_parser(command: str | None = None) -> Parser:
    """The parser; given the `command` a run names, it holds that command alone (the run then
    need not build the others, nor import what their options bring in). A word that names no
    command (or none: the program's own --help) gets every command for the help and the error
    that list them, render, audit and the page commands without their many options; with
    `command` None every command takes all its options."""
    parser = Parser(prog=PROG, description="Videos whose shapes are seen only in the afterimage.")
    parser.add_argument("--version", action=VersionAction)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    named = COMMANDS.get(command or "")
    if named is not None:
        named(commands, True)
        return parser
    for add in dict.fromkeys(COMMANDS.values()):
        add(commands, command is None)
    return parser


def _add_render(commands: Any, with_options: bool) -> None:
    render = commands.add_parser("render", help="make the bias and trigger images")
    if with_options:
        from afterimage_video.cli.xr_command import add_xr_distance

        add_render_options(render)
        add_xr_distance(render.add_argument)


def _add_rules(commands: Any, with_options: bool) -> None:
    rules = commands.add_parser("rules", help="the rule sets and their properties")
    rules_commands = rules.add_subparsers(dest="rules_command", required=True, parser_class=Parser)
    _add_rules_commands(rules_commands)
    from afterimage_video.cli.calibrate import add_rules_construct

    add_rules_construct(rules_commands)


def _add_audit(commands: Any, with_options: bool) -> None:
    audit = commands.add_parser(
        "audit", help="is each target seen only in the afterimage? (takes what render takes)"
    )
    if with_options:  # audit takes what render takes
        from afterimage_video.cli.perception_commands import add_audit_options

        add_render_options(audit)
        add_audit_options(audit.add_argument)


def _add_model(commands: Any, with_options: bool) -> None:
    model = commands.add_parser("model", help="the afterimage model fitted to the rule sets")
    model_commands = model.add_subparsers(dest="model_command", required=True, parser_class=Parser)
    from afterimage_video.cli.calibrate import add_model_fit
    from afterimage_video.cli.perception_commands import add_model_commands

    add_model_commands(model_commands)
    add_model_fit(model_commands)


def _add_displays(commands: Any, with_options: bool) -> None:
    from afterimage_video.cli.displays import add_displays

    add_displays(
        commands.add_parser("displays", help="display profiles (render --display)"), Parser
    )


def _add_calibrate(commands: Any, with_options: bool) -> None:
    from afterimage_video.cli.calibrate import add_calibrate

    add_calibrate(
        commands.add_parser(
            "calibrate", help="one page that tunes a rule set's greys for a display"
        )
    )


def _add_presets_command(commands: Any, with_options: bool) -> None:
    _add_presets(commands.add_parser("presets", help="the paper's sequences, and exporting them"))


def _add_playlist(commands: Any, with_options: bool) -> None:
    from afterimage_video.cli.playlist_command import add_playlist_command

    add_playlist_command(commands)


def _add_xr(commands: Any, with_options: bool) -> None:
    from afterimage_video.cli.xr_command import add_xr_command

    add_xr_command(commands, with_options)


def _add_chart(commands: Any, with_options: bool) -> None:
    from afterimage_video.cli.chart_command import add_chart_command

    add_chart_command(commands)


# Each command's name and what adds it (with its many options or not: see build_parser), in
# the order the help lists them.
COMMANDS: dict[str, Callable[[Any, bool], None]] = {
    "render": _add_render,
    "rules": _add_rules,
    "presets": _add_presets_command,
    "playlist": _add_playlist,
    "chart": _add_chart,
    "audit": _add_audit,
    "model": _add_model,
    "displays": _add_displays,
    "calibrate": _add_calibrate,
    **dict.fromkeys(PAGE_COMMANDS, add_page_commands),
    "xr": _add_xr,
}


def _add_rules_commands(rules_commands: Any) -> None:
    show = rules_commands.add_parser("show", help="one rule set's pairs and properties")
    show.add_argument("name", metavar="NAME|FILE", help="f1..f6 or a rule-set .toml file")
    show.add_argument("--json", action="store_true", help="print JSON")
    rules_commands.add_parser("list", help="the built-in rule sets")
    diagram = rules_commands.add_parser("diagram", help="draw a rule set like Figures 4-10")
    diagram.add_argument("name", metavar="NAME|FILE", help="f1..f6 or a rule-set .toml file")
    diagram.add_argument(
        "-o",
        "--output",
        type=Path,
        action="append",
        required=True,
        metavar="OUT.png|OUT.svg",
        help="diagram file; repeat for both formats",
    )


def _add_presets(presets: argparse.ArgumentParser) -> None:
    commands = presets.add_subparsers(dest="presets_command", required=True, parser_class=Parser)
    listing = commands.add_parser("list", help="the presets, one line each")
    listing.add_argument(
        "--dir", type=Path, help="a folder of presets (default: the packaged ones)"
    )
    exporting = commands.add_parser(
        "export",
        help="render presets into a folder (clip + manifest), skipping up-to-date ones",
        description="Render each preset into OUT/NAME.mp4 (or .gif, as the preset says) and its"
        " manifest OUT/NAME.json, NAME being the preset's file name. A preset whose manifest"
        " records the same inputs and code is up to date and skipped. Each failing preset is"
        " reported on its own line and the others are exported.",
    )
    exporting.add_argument(
        "presets",
        nargs="*",
        metavar="PRESET",
        help="a preset file, or the name of a packaged preset (presets list shows them);"
        " default: every packaged preset",
    )
    exporting.add_argument(
        "--out",
        type=Path,
        default=Path("videos"),
        metavar="OUT",
        help="the folder to write into, made if missing (default: videos)",
    )
    exporting.add_argument(
        "--jobs",
        type=int,
        default=os.cpu_count() or 1,
        metavar="N",
        help="how many presets to render at once, each in its own process (default: the"
        f" number of processors, {os.cpu_count() or 1})",
    )
    exporting.add_argument(
        "--force",
        action="store_true",
        help="render every preset, even those whose output is up to date",
    )
    add_allow_outside(exporting.add_argument)


def run_presets(args: argparse.Namespace) -> int:
    from afterimage_video.sequences.catalogue import (
        find_preset,
        packaged_presets_dir,
        preset_files,
        preset_title,
    )

    if args.presets_command == "list":
        directory = args.dir or packaged_presets_dir()
        paths = preset_files(directory)
        width = max((len(path.stem) for path in paths), default=0)
        for path in paths:
            say(f"{path.stem:<{width}}  {preset_title(path)}")
        return 0
    if args.jobs < 1:
        message = f"--jobs {args.jobs}: give at least 1"
        raise InputError(message)
    from afterimage_video.output.atomic import check_output_folder
    from afterimage_video.sequences.batch import (
        check_output_names,
        distinct_presets,
        export_presets,
    )

    named = [find_preset(name) for name in args.presets]
    paths = distinct_presets(named or preset_files(packaged_presets_dir()))
    check_output_names(paths, args.out)
    check_output_folder(args.out)
    outcomes = export_presets(
        paths, args.out, args.jobs, args.force, _progress, args.allow_outside_paths
    )
    failed = [outcome for outcome in outcomes if outcome.status == "failed"]
    for outcome in failed:
        tell(f"{PROG}: error: {outcome.name}: {outcome.detail}")
    # Bad input is exit status 2, as everywhere; an unexpected exception is a bug: 1.
    if any(outcome.is_bug for outcome in failed):
        return 1
    return 2 if failed else 0


def _progress(line: str) -> None:
    tell(line, keep_newlines=True)  # a bug's traceback comes in one piece


def _flush_stdout() -> None:
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        raise
    except OSError as error:
        raise StdoutError(stdout_problem(error)) from None


NOTHING_TO_DO = (
    "nothing to do: give a target (--text WORD, --svg FILE, --image FILE, --grid FILE,"
    " --pattern SPEC, or a PRESET) and an output (-o OUT.mp4|OUT.gif|OUT.json, --stills DIR"
    " or --sheet SHEET.png); e.g. render --text hello -o hello.mp4"
)


def run_render(args: argparse.Namespace) -> None:
    from afterimage_video.cli.delivery_options import with_delivery
    from afterimage_video.output.export import export
    from afterimage_video.rendering.viewing import viewing_note
    from afterimage_video.sequences.options import geometry_of, render_settings, video_request

    wanted = (args.output, args.stills, args.sheet, args.preview, args.preview_video)
    no_output = all(path is None for path in wanted)
    if no_output and args.preset is None and not args.targets:
        raise InputError(NOTHING_TO_DO)
    if no_output:
        message = "nothing to write: give -o OUT and/or --stills DIR (or --sheet SHEET.png)"
        raise InputError(message)
    crop = _sheet_crop(args)
    options, unused = combined_options(args)
    request = replace(
        video_request(options, args.output, args.stills),
        sheet=args.sheet,
        sheet_crop=crop,
        preview=args.preview,
        preview_video=args.preview_video,
        viewing=options.viewing,
        inputs=given_inputs(args),
    )
    request = replace(with_delivery(request, args), xr_distance=args.xr_distance)
    settings = replace(render_settings(options), ignore_naive_model=args.ignore_naive_model)
    with progress_on(sys.stderr) as progress:
        notes = (*unused, *export(settings, replace(request, progress=progress)))
    if options.viewing is not None:
        notes = (viewing_note(options.viewing, geometry_of(options)), *notes)
    if options.display is not None:
        from afterimage_video.sequences.displays import display_note

        notes = (display_note(options.rules, options.display), *notes)
    for note in notes:
        tell(f"{PROG}: note: {note}")
    if args.audit:
        from afterimage_video.cli.perception_commands import render_audit_warnings

        for warning in render_audit_warnings(options, args.ignore_naive_model):
            tell(f"{PROG}: warning: audit: {warning}")


def _sheet_crop(args: argparse.Namespace) -> tuple[int, int] | None:
    if args.sheet_crop is None:
        return None
    if args.sheet is None:
        message = "--sheet-crop needs --sheet SHEET.png"
        raise InputError(message)
    from afterimage_video.grid import parse_size

    return parse_size(args.sheet_crop, "--sheet-crop")


def run_rules(args: argparse.Namespace) -> None:
    from afterimage_video.rules.report import list_text, report_document, report_text
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, resolve_rule_set

    if args.rules_command == "list":
        say(list_text(BUILTIN_RULE_SETS.values()))
        return
    if args.rules_command == "construct":
        from afterimage_video.cli.calibrate import run_rules_construct

        say(run_rules_construct(args))
        return
    if args.rules_command == "diagram" and args.name not in BUILTIN_RULE_SETS:
        from afterimage_video.output.clash import Written, refuse_clashes

        written = [Written("-o", path) for path in args.output]
        refuse_clashes(written, [("the rule-set file", Path(args.name))])
    rules = resolve_rule_set(args.name)
    if args.rules_command == "diagram":
        from afterimage_video.output.atomic import write_all
        from afterimage_video.rules.diagrams import diagram_writer

        write_all({path: diagram_writer(rules, path) for path in args.output})
        return
    if args.json:
        from afterimage_video.output.manifest import to_json

        say(to_json(report_document(rules)))
    else:
        say(report_text(rules))
    from afterimage_video.rules.naive_model import check

    found = check(rules)
    if not found.consistent:
        first = found.contradictions[0].message
        warning = f"rule set {rules.name!r} contradicts the naive model: {first}"
        tell(f"{PROG}: warning: {warning}")


def main(argv: Sequence[str] | None = None) -> int:
    words = sys.argv[1:] if argv is None else argv
    # The first word that is no option names the command (the program's own options take
    # no value); only a render needs the render options, and the modules they bring in.
    command = next((word for word in words if not word.startswith("-")), "")
    parser = build_parser(command)
    args = parser.parse_args(argv)
    status = 0
    try:
        if args.command == "render":
            run_render(args)
        elif args.command == "presets":
            status = run_presets(args)
        elif args.command in ("playlist", "chart"):
            from afterimage_video.cli.chart_command import run_chart
            from afterimage_video.cli.playlist_command import run_playlist

            notes = run_playlist(args) if args.command == "playlist" else run_chart(args)
            for note in notes:
                tell(f"{PROG}: note: {note}")
        elif args.command == "model":
            from afterimage_video.cli.calibrate import run_model_fit
            from afterimage_video.cli.perception_commands import run_model

            if args.model_command == "fit":
                say(run_model_fit(args))
            else:
                run_model(args)
        elif args.command == "audit":
            from afterimage_video.cli.perception_commands import run_audit

            status = run_audit(args, combined_options(args)[0])
        elif args.command == "displays":
            from afterimage_video.cli.displays import run_displays

            say(run_displays(args))
        elif args.command == "calibrate":
            from afterimage_video.cli.calibrate import run_calibrate

            for note in run_calibrate(args):
                tell(f"{PROG}: note: {note}")
        elif args.command in PAGE_COMMANDS:
            status = run_page_command(args)
        elif args.command == "xr":
            from afterimage_video.cli.xr_command import run_xr

            run_xr(args)
        else:
            run_rules(args)
        _flush_stdout()  # here, so that a closed pipe or a full disk is met inside the try
    except BrokenPipeError:
        return _reader_gone()
    except AfterimageError as error:
        if isinstance(error, StdoutError):
            _stdout_to_null()
        tell(f"{PROG}: error: {error}")
        raise SystemExit(2) from None
    except InternalError as error:  # not the input's doing: a fault to report, status 1
        tell(f"{PROG}: internal error: {error}")
        raise SystemExit(1) from None
    except OSError as error:
        if error.errno != errno.ENAMETOOLONG:
            raise
        # A name given (or written in a preset) longer than the system takes: looking it up
        # fails wherever it is first looked at, before the check that would name its key.
        name = shortened_quotes(repr(str(error.filename)))
        tell(f"{PROG}: error: {name}: file name too long for this system; give a shorter one")
        raise SystemExit(2) from None
    except KeyboardInterrupt as error:  # Ctrl-C, SIGTERM, SIGHUP: the writers have cleaned up
        tell(f"{PROG}: {stop_line(error)}")
        return stop_status(error)
    return status


def _reader_gone() -> int:
    """The reader of stdout left (as `| head` does): stop quietly, as other tools do.

    Stdout is pointed at the null device so that Python's own flush at exit does not
    fail a second time on the closed pipe.
    """
    _stdout_to_null()
    return 128 + signal.SIGPIPE


def _stdout_to_null() -> None:
    """Point stdout at the null device, so that Python's own flush at exit, of what is still
    buffered, does not fail a second time on a stream that cannot be written."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
