"""A sequence's options (targets, rule set, seed, sizes, timing, format) and how they merge.

The command line and a preset each give a :class:`SequenceOptions`; :func:`overlay`
lets the command line's values win, :func:`check_sequence` checks the merged whole
(naming where each value came from), and :func:`render_settings` and
:func:`video_request` hand it to the rendering and the writers.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from afterimage_video import limits
from afterimage_video.errors import InputError
from afterimage_video.grid import Geometry, size_problem, square_problem
from afterimage_video.limits import seconds_text, total_text
from afterimage_video.output.export.formats import (
    CRF_PROFILES,
    SCENE_FORMATS,
    default_profile,
    profile_problem,
)
from afterimage_video.output.export.mp4_options import DEFAULT_CRF, Mp4Options
from afterimage_video.output.export.mp4_options import PROFILES as MP4_PROFILES
from afterimage_video.output.export.request import VideoRequest
from afterimage_video.output.timing.framerate import fps_shown
from afterimage_video.output.timing.timeline import (
    DEFAULT_FPS,
    Timing,
    bias_duration,
    trigger_count_problem,
    trigger_durations,
)
from afterimage_video.rendering.pipeline import DEFAULT_SEED, RenderSettings
from afterimage_video.rendering.viewing import (
    PAPER_SIZE,
    PAPER_SQUARE,
    DisplayGeometry,
    Viewing,
    display_geometry,
    viewing_entry,
    viewing_note,
)
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, RuleSet
from afterimage_video.shapes.target import TargetSpec

if TYPE_CHECKING:  # a display profile's module loads only for --display
    from afterimage_video.rendering.display import DisplayProfile

_T = TypeVar("_T")
DEFAULT_SQUARE = PAPER_SQUARE
DEFAULT_SIZE = PAPER_SIZE
FORMATS = ("mp4", "mov", "mkv", "gif")


@dataclass(frozen=True)
class SequenceOptions:
    """Everything a preset or the command line can set; None means not set here."""

    targets: tuple[TargetSpec, ...] | None = None
    rules: RuleSet | None = None
    seed: int | None = None
    size: tuple[int, int] | None = None
    square: int | None = None
    blur: int | None = None
    fps: Fraction | None = None
    bias_seconds: Fraction | None = None
    trigger_seconds: tuple[Fraction, ...] | None = None
    order: str | None = None
    format: str | None = None
    profile: str | None = None
    crf: float | None = None
    loop: int | None = None
    viewing: Viewing | None = None  # scales the defaults of size, square, blur and crosshair
    display: DisplayProfile | None = None  # its viewing, unless given, and its tuned rule sets
    # Colour (sequences/colour.py): the basis, a rule set per channel, the target colours.
    channels: str | None = None
    channel_rules: tuple[RuleSet, RuleSet, RuleSet] | None = None
    text_colour: str | None = None
    background_colour: str | None = None


def with_display(options: SequenceOptions) -> SequenceOptions:
    """The options as shown on their display (sequences/displays.py): its viewing where none
    is given, and its tuned version of the rule set in effect."""
    display = options.display
    if display is None:
        return options
    from afterimage_video.channels import DEFAULT_BASIS
    from afterimage_video.sequences.colour import colour_on
    from afterimage_video.sequences.displays import display_channel_rules, display_rules

    colour = colour_on(
        options.channels, options.channel_rules, options.text_colour, options.background_colour
    )
    on_primaries = colour and (options.channels or DEFAULT_BASIS) == "rgb"  # lms: the cones
    channel_rules = display_channel_rules(
        options.channel_rules, display, options.rules, on_primaries
    )
    return replace(
        options,
        viewing=options.viewing or display.viewing,
        rules=display_rules(options.rules, display),
        channel_rules=channel_rules,
    )


def displayed_options(
    base: SequenceOptions, given: SequenceOptions | None = None
) -> SequenceOptions:
    """The options a sequence is rendered with: `given`'s (the command line's) over `base`'s
    (a preset's), shown on their display. A display given over the base sets the viewing in
    place of the base's. The one resolution of a display that render, the playlist, the
    batch export, the pages and the Python API share, so that a preset renders alike in all."""
    given = given or SequenceOptions()
    if given.display is not None:
        base = replace(base, viewing=None)
    return with_display(overlay(base, given))


def display_notes(options: SequenceOptions) -> tuple[str, ...]:
    """The lines render prints about displayed options: their display and its rule sets, and
    what their viewing makes of the paper's lengths."""
    notes: list[str] = []
    if options.display is not None:
        from afterimage_video.sequences.displays import display_note

        notes.append(display_note(options.rules, options.display, options.channel_rules))
    if options.viewing is not None:
        notes.append(viewing_note(options.viewing, geometry_of(options)))
    return tuple(notes)


def overlay(base: SequenceOptions, top: SequenceOptions) -> SequenceOptions:
    """`top`'s values where it has them, `base`'s elsewhere."""
    chosen = {
        f.name: getattr(top, f.name) if getattr(top, f.name) is not None else getattr(base, f.name)
        for f in fields(SequenceOptions)
    }
    return SequenceOptions(**chosen)


@dataclass(frozen=True)
class Sources:
    """Where each option's value came from, to name it in a message: an option or a key."""

    # field name -> "--seed" or "x.toml: key 'seed'"; a field not here has its default
    named: Mapping[str, str] = field(default_factory=dict)

    def __call__(self, name: str) -> str:
        return self.named.get(name, f"the default {name.replace('_', ' ')}")

    @staticmethod
    def of_preset(path: Path, options: SequenceOptions) -> Sources:
        given = [f.name for f in fields(SequenceOptions) if getattr(options, f.name) is not None]
        return Sources({name: f"{path}: key {name!r}" for name in given})

    def given(self, *names: str) -> str:
        """The sources of those of `names` that were given, e.g. '--loop, x.toml: key 'fps''."""
        return ", ".join(self.named[name] for name in names if name in self.named)


def check_sequence(options: SequenceOptions, fmt: str | None, sources: Sources) -> None:
    """Bounds that tie several values together, naming where each came from.

    Each value alone is checked where it is read (limits.py); here the square
    within the image, the blur within the square, the trigger durations for the
    number of targets, every duration at least one frame (and within a GIF
    frame's longest delay), the plays for the format (`fmt`: "mp4", "gif",
    "json", or None when no sequence is written) and the whole output within
    24 hours. A value that the viewing scales, and that is not given, is named by
    where the viewing came from.
    """
    geometry = geometry_of(options)
    if options.viewing is not None:
        where = _viewing_source(sources("viewing"), options.viewing)
        scaled = {name: where for name in ("size", "square", "blur")}
        sources = Sources({**scaled, **sources.named, "viewing": where})
    width, height = geometry.size
    square, blur = geometry.square, geometry.blur
    if geometry.size_scaled and options.viewing is not None:
        problem = size_problem(width, height)
        if problem is not None:
            paper = "x".join(map(str, PAPER_SIZE))
            message = (
                f"{sources('viewing')}: the paper's {paper} px image scaled by"
                f" {float(options.viewing.scale):.3g} would be {problem};"
                " give the size (--size WxH, or the key size)"
            )
            raise InputError(message)
    problem = square_problem(square, width, height)
    if problem is not None:
        message = f"{sources('square')}: {problem} ({sources('size')})"
        raise InputError(message)
    if blur > square:
        message = (
            f"{sources('blur')}: blur {blur} is larger than square {square} ({sources('square')}):"
            " Section 2.2 needs m >= n, or the cell centres lose their grey;"
            f" give a blur of at most {square}"
        )
        raise InputError(message)
    if options.targets and fmt is not None:
        _check_timing(options, len(options.targets), fmt, sources)
    if fmt is not None:
        _check_quality(options, fmt, sources)


def _check_quality(options: SequenceOptions, fmt: str, sources: Sources) -> None:
    """A crf or profile that the output would not use is refused: silently ignored, it
    would promise a quality that the file does not have."""
    if fmt == "gif" and options.profile is not None:
        message = (
            f"{sources('profile')}: a profile is for MP4 output; this writes a GIF, exact by itself"
        )
        raise InputError(message)
    if fmt == "gif" and options.crf is not None:
        message = f"{sources('crf')}: crf is for MP4 output; this writes a GIF, exact by itself"
        raise InputError(message)
    if fmt in SCENE_FORMATS and options.crf is not None:
        message = (
            f"{sources('crf')}: crf is for MP4 output; this writes a glTF scene, whose textures"
            " are the stills' own PNGs"
        )
        raise InputError(message)
    if fmt not in ("gif", "json") and options.profile is not None:
        problem = profile_problem(options.profile, fmt)
        if problem is not None:
            raise InputError(f"{sources('profile')}: {problem}")
    profile = options.profile or default_profile(fmt)
    if options.crf is not None and profile not in (*CRF_PROFILES, "exact", None):
        message = (
            f"{sources('crf')}: crf is for the browser and hevc profiles; {profile}"
            " has a fixed quality"
        )
        raise InputError(message)
    if options.profile == "exact" and options.crf is not None:
        message = (
            f"{sources('crf')}: crf is for the browser profile; the exact profile"
            f" ({sources('profile')}) is lossless, its decoded pixels equal to the stills"
        )
        raise InputError(message)


def unused_preset_quality(
    preset: SequenceOptions, given: SequenceOptions, fmt: str | None
) -> tuple[str, ...]:
    """The preset's crf and profile keys that the command line's choices leave unused.

    A preset made for MP4 keeps its quality keys when rendered with -o x.gif, or
    with --profile exact: the command line chose the output, and cannot unset a
    key, so those keys give way (with a note) instead of refusing the preset.
    A crf or profile given on the command line is still refused where unused,
    and so is a preset that contradicts itself (format = "gif" with crf).
    """
    keys: list[str] = []
    if fmt == "gif":
        keys += [key for key in ("profile", "crf") if getattr(given, key) is None]
    elif given.profile == "exact" and given.crf is None:
        keys.append("crf")
    return tuple(key for key in keys if getattr(preset, key) is not None)


def unused_note(path: Path, preset: SequenceOptions, key: str, fmt: str | None) -> str:
    """Why a preset's key is left out: the output is a GIF, or the profile is exact."""
    value = getattr(preset, key)
    if fmt == "gif":
        why = "is for MP4 output and is not used: -o writes a GIF, exact by itself"
    else:
        why = "is for the browser profile and is not used: --profile exact is lossless"
    return f"{path}: key {key!r} ({value!r}) {why}"


def _viewing_source(named: str, viewing: Viewing) -> str:
    """'--viewing 220@50', or "x.toml: key 'viewing' ('220@50')": where, and what it was."""
    if named.startswith("--"):
        return f"{named} {viewing.text}"
    return f"{named} ({viewing.text!r})"


def _longest_gif_frame() -> Fraction:
    from afterimage_video.output.writers.gif import MAX_CENTISECONDS  # only a GIF needs its module

    return Fraction(MAX_CENTISECONDS, 100)


def _check_timing(options: SequenceOptions, triggers: int, fmt: str, sources: Sources) -> None:
    given = options.trigger_seconds
    if given is not None:
        problem = trigger_count_problem(len(given), triggers)
        if problem is not None:
            shown = ",".join(seconds_text(s) for s in given)
            message = f"{sources('trigger_seconds')}: trigger durations {shown}: {problem}"
            raise InputError(message)
    bias = bias_duration(options.bias_seconds, triggers)
    durations = trigger_durations(given, triggers)
    fps = _default(options.fps, DEFAULT_FPS)
    longest_gif_frame = _longest_gif_frame() if fmt == "gif" else None
    for key, seconds in [("bias_seconds", bias), *(("trigger_seconds", t) for t in durations)]:
        if seconds * fps < 1:
            message = (
                f"{sources(key)}: {seconds_text(seconds)} s is less than one frame"
                f" at {fps_shown(fps)} fps"
                f" ({sources('fps')}); make it at least {seconds_text(Fraction(1, fps))} s"
            )
            raise InputError(message)
        if longest_gif_frame is not None and seconds > longest_gif_frame:
            message = (
                f"{sources(key)}: {seconds_text(seconds)} s is longer than a GIF frame can last"
                f" ({float(longest_gif_frame):g} s); write MP4 or give a shorter duration"
            )
            raise InputError(message)
    plays = 1
    if fmt != "gif":
        if options.loop == 0:
            what = "a glTF scene's animation" if fmt in SCENE_FORMATS else "an MP4"
            message = (
                f"{sources('loop')}: {what} cannot loop forever by itself: give the number"
                f" of times to play it, 1..{limits.MAX_PLAYS} (0, forever, is for GIF)"
            )
            raise InputError(message)
        plays = 1 if options.loop is None else options.loop
    once = bias + sum(durations, Fraction(0))
    if once * plays > limits.MAX_TOTAL_SECONDS:
        named = sources.given("bias_seconds", "trigger_seconds", "loop")
        played = f"{plays} plays of {seconds_text(once)} s" if plays > 1 else "the sequence"
        message = (
            f"{named or 'the durations'}: {played} would last {total_text(once * plays)};"
            f" an output lasts {limits.MAX_TOTAL_TEXT} at most: give fewer plays or shorter"
            " durations"
        )
        raise InputError(message)


def _default(value: _T | None, default: _T) -> _T:
    return default if value is None else value


def geometry_of(options: SequenceOptions) -> DisplayGeometry:
    """The image size, square, blur and crosshair: those given, the rest the paper's (scaled
    for the viewing, if one is given)."""
    return display_geometry(options.viewing, options.size, options.square, options.blur)


def render_settings(options: SequenceOptions) -> RenderSettings:
    if not options.targets:
        message = (
            "no target given: use --text WORD, --svg FILE, --image FILE, --grid FILE or"
            " --pattern SPEC (two or more make a multi-trigger sequence)"
        )
        raise InputError(message)
    geometry = geometry_of(options)
    width, height = geometry.size
    from afterimage_video.sequences.colour import channel_settings

    colour, colours = channel_settings(
        options.channels,
        options.rules,
        options.channel_rules,
        options.text_colour,
        options.background_colour,
        BUILTIN_RULE_SETS["f6"],
    )
    return RenderSettings(
        colour=colour,
        target_colours=colours,
        targets=options.targets,
        rules=options.rules or BUILTIN_RULE_SETS["f6"],
        seed=DEFAULT_SEED if options.seed is None else options.seed,
        geometry=Geometry(width, height, geometry.square),
        blur=geometry.blur,
        crosshair=geometry.crosshair,
    )


def video_request(
    options: SequenceOptions, output: Path | None, stills: Path | None
) -> VideoRequest:
    timing = Timing(
        fps=_default(options.fps, DEFAULT_FPS),
        bias_seconds=options.bias_seconds,
        trigger_seconds=options.trigger_seconds,
        order=options.order or "afterimage",
    )
    mp4 = Mp4Options(
        profile=options.profile if options.profile in MP4_PROFILES else "browser",
        crf=DEFAULT_CRF if options.crf is None else options.crf,
    )
    extra: dict[str, Any] = {}
    if options.viewing is not None:
        extra["viewing"] = viewing_entry(options.viewing, geometry_of(options))
    if options.display is not None:
        extra["display"] = options.display.name
    return VideoRequest(
        output=output,
        stills=stills,
        timing=timing,
        mp4=mp4,
        loop=options.loop,
        extra=extra,
        profile=options.profile,
    )
