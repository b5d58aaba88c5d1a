"""The browser pages' commands: `player` and `experiment`.

`player` takes what `render` takes, but writes one HTML page instead of a
video: render's parser is reused, and the options that only a video file uses
(its frame rate, profile, crf; stills and sheets) are hidden and refused.
`experiment DESIGN.toml|paper -o study.html` writes the experiment page of a
design; `experiment analyse RESULTS...` analyses the results it downloads.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from afterimage_video.cli.terminal import say, tell_notes
from afterimage_video.errors import InputError
from afterimage_video.program import PROG

# Like every command, these import what they need only when they run (numpy, the pages).
if TYPE_CHECKING:
    from afterimage_video.output.pictures.exhibition import Exhibition
    from afterimage_video.output.timing.timeline import Timing
    from afterimage_video.rendering.pipeline import Rendered
    from afterimage_video.rendering.viewing import Viewing
    from afterimage_video.sequences.playlist import Playlist

PAGE_SUFFIXES = (".html", ".htm")

# render's options that a page has no use for: the page counts display frames itself.
_VIDEO_ONLY = {
    "fps": "--fps",
    "profile": "--profile",
    "crf": "--crf",
    "stills": "--stills",
    "sheet": "--sheet",
    "sheet_crop": "--sheet-crop",
    "timecode": "--timecode",
}


def add_experiment(experiment: argparse.ArgumentParser) -> None:
    experiment.description = (
        "experiment paper|DESIGN.toml -o study.html: the session page;"
        " experiment analyse RESULTS...: the paper's measure and tests on the results."
    )
    _add_experiment_options(experiment)


def add_player(player: argparse.ArgumentParser) -> None:
    """`player` takes what render takes, less the options only a video file uses."""
    from afterimage_video.cli.options.render import add_render_options

    add_render_options(player)
    add_playlist_option(player)
    hide_video_options(player)


def add_playlist_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--playlist",
        type=Path,
        metavar="SHOW.toml",
        help="the playlist's sequences (playlist command) instead of a preset or targets",
    )


def hide_video_options(parser: argparse.ArgumentParser) -> None:
    """A page's parser built by render's: the options only a video file uses are hidden (and
    refused when given), -o names the page."""
    for action in parser._actions:
        if action.dest in _VIDEO_ONLY:
            action.help = argparse.SUPPRESS
        elif action.dest == "output":
            action.metavar = "OUT.html"
            action.help = "the page: images, timing and script in one file"
        elif action.dest == "loop":
            action.help = "times to play the sequence, 1..65536 (default 1)"


def _add_experiment_options(parser: argparse.ArgumentParser) -> None:
    add = parser.add_argument
    add("design", metavar="paper|DESIGN.toml|analyse", help="the paper's design, or a file")
    add("results", nargs="*", metavar="RESULTS", help="analyse: results files (.csv, .json)")
    add(
        "-o",
        "--output",
        type=Path,
        metavar="OUT.html|DIR",
        help="the session page; with --jspsych, the study folder",
    )
    add(
        "--jspsych",
        action="store_true",
        help="write the session as a jsPsych study folder (-o DIR) instead of one page",
    )
    from afterimage_video.cli.commands.jspsych import add_refresh_samples

    add_refresh_samples(add)
    add("--bias-seconds", metavar="S", help="the bias's duration, both conditions (dry runs)")
    add("--trigger-seconds", metavar="S[,S...]", help="the triggers' durations, both conditions")
    add("--json", action="store_true", help="analyse: print JSON")
    add(
        "--block",
        default="experiment",
        help="analyse: the block whose trials count (default experiment, the paper's)",
    )
    add(
        "--allow-outside-paths",
        action="store_true",
        help="let a design's presets name files outside their folders",
    )


def run_page_command(args: argparse.Namespace) -> int:
    if args.command == "player":
        run_player(args)
    elif args.design == "analyse":
        run_analyse(args)
    else:
        run_experiment(args)
    return 0


def run_experiment(args: argparse.Namespace) -> None:
    from afterimage_video.cli.options.render import timing_args
    from afterimage_video.output.export.atomic import write_all
    from afterimage_video.output.export.clash import Written, refuse_clashes
    from afterimage_video.web.design import load_design, paper_design_path
    from afterimage_video.web.experiment import Overrides, design_inputs, experiment_html

    if args.results or args.json:
        given = "--json" if args.json else args.results[0]
        message = f"{given}: results are for 'experiment analyse RESULTS...'"
        raise InputError(message)
    path = paper_design_path() if args.design == "paper" else Path(args.design)
    if args.jspsych:
        from afterimage_video.cli.commands.jspsych import run_experiment_study

        run_experiment_study(args, path)
        return
    if args.refresh_samples is not None:
        message = "--refresh-samples is for --jspsych; the page measures the refresh once"
        raise InputError(message)
    output = page_output(args.output)
    bias_seconds, trigger_seconds = timing_args(args)
    overrides = Overrides(bias_seconds=bias_seconds, trigger_seconds=trigger_seconds)
    design = load_design(path)
    refuse_clashes([Written("-o", output)], design_inputs(design, args.allow_outside_paths))
    html = experiment_html(design, overrides, args.allow_outside_paths)
    write_all({output: text_writer(html)})


def run_analyse(args: argparse.Namespace) -> None:
    from afterimage_video.web.analysis import analyse, analysis_document, analysis_table, read_rows

    if not args.results:
        message = "experiment analyse: give the results files (.csv or .json) to analyse"
        raise InputError(message)
    if args.output is not None or args.jspsych:
        given = "-o" if args.output is not None else "--jspsych"
        message = f"experiment analyse prints its analysis; {given} is for the session"
        raise InputError(message)
    rows = [row for path in args.results for row in read_rows(Path(path))]
    analysis = analyse(rows, args.block)
    if args.json:
        from afterimage_video.output.writers.manifest import to_json

        say(to_json(analysis_document(analysis)))
    else:
        say(analysis_table(analysis))


def page_output(output: Path | None) -> Path:
    if output is None or output.suffix.lower() not in PAGE_SUFFIXES:
        given = "no -o" if output is None else f"-o {output}"
        message = f"{given}: give the page to write, -o OUT.html"
        raise InputError(message)
    return output


def text_writer(text: str) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_text(text, encoding="utf-8")

    return write


def _refuse_video_options(args: argparse.Namespace) -> None:
    for dest, flag in _VIDEO_ONLY.items():
        if getattr(args, dest) is not None:
            message = (
                f"{flag} is for video files; the player shows the still images themselves and"
                " counts their durations in the display's own frames"
            )
            raise InputError(message)


@dataclass(frozen=True)
class PlayerSequence:
    """A page's sequence: rendered, timed (rests, cards and --duration as the video has
    them), titled, with the viewing it is shown at and the notes for the user."""

    rendered: Rendered
    timing: Timing
    title: str
    exhibition: Exhibition
    viewing: Viewing | None
    notes: tuple[str, ...]


def player_sequence(args: argparse.Namespace, output: Path) -> PlayerSequence:
    """The sequence a page command's options describe (the player's, the xr page's)."""
    from afterimage_video.cli.options.delivery import with_delivery
    from afterimage_video.cli.options.render import combined_options, given_inputs
    from afterimage_video.output.export.clash import Written, refuse_clashes
    from afterimage_video.output.export.export import sequence_inputs
    from afterimage_video.rendering.pipeline import render
    from afterimage_video.sequences.catalogue import find_preset, preset_title
    from afterimage_video.sequences.options import display_notes, render_settings, video_request

    _refuse_video_options(args)
    options, notes = combined_options(args)
    if options.loop == 0:
        message = "--loop 0 (forever) is for GIF; give the number of plays, 1..65536"
        raise InputError(message)
    request = with_delivery(video_request(options, None, None), args)
    request = replace(request, inputs=given_inputs(args))
    timing = replace(request.timing, plays=options.loop or 1)
    settings = replace(render_settings(options), ignore_naive_model=args.ignore_naive_model)
    refuse_clashes([Written("-o", output)], sequence_inputs(settings, request))
    rendered = render(settings)
    title = PROG if args.preset is None else preset_title(find_preset(args.preset))
    notes = (*display_notes(options), *notes, *rendered.notes)
    return PlayerSequence(rendered, timing, title, request.exhibition, options.viewing, notes)


def run_player(args: argparse.Namespace) -> None:
    from afterimage_video.output.export.atomic import write_all
    from afterimage_video.sequences.playlist import playlist_notes
    from afterimage_video.web.player import player_html, playlist_html

    output = page_output(args.output)
    if args.playlist is not None:
        playlist = playlist_of(args, output)
        write_all({output: text_writer(playlist_html(playlist))})
        tell_notes(playlist_notes(playlist))
        return
    sequence = player_sequence(args, output)
    html = player_html(sequence.rendered, sequence.timing, sequence.title, sequence.exhibition)
    write_all({output: text_writer(html)})
    tell_notes(sequence.notes)


# Besides these, every option a page takes is a render option, which the playlist's
# presets set themselves.
_PLAYLIST_OWN = {"command", "output", "playlist", "allow_outside_paths", "xr_distance"}


def playlist_of(args: argparse.Namespace, output: Path) -> Playlist:
    """The playlist of a page command's --playlist, alone: a render option beside it is
    refused, as is a page that would replace one of the files it reads."""
    from afterimage_video.output.export.clash import Written, refuse_clashes
    from afterimage_video.sequences.playlist import load_playlist, playlist_inputs

    _refuse_video_options(args)
    given = [
        name
        for name, value in vars(args).items()
        if name not in _PLAYLIST_OWN and value not in (None, False, [])
    ]
    if given:
        flags = {"preset": "PRESET", "targets": "targets (--text, --svg, ...)"}
        flag = flags.get(given[0], "--" + given[0].replace("_", "-"))
        message = (
            f"--playlist with {flag}: a playlist's presets set their sequences; give either"
            " the playlist or a preset and options"
        )
        raise InputError(message)
    playlist = load_playlist(args.playlist)
    refuse_clashes([Written("-o", output)], playlist_inputs(playlist))
    return playlist
