"""Image pairs to timed segments: which image is on screen from which frame, for how many.

Durations are exact fractions of a second. Segment k starts on frame
round(cumulative seconds x fps), halves rounded up, so cuts never drift however
long the sequence; a duration that is not a whole number of frames is reported
in the notes (the CLI prints them on stderr).

Timing follows the paper: a single trigger is shown for 5 s after 20 s of bias
(Section 3.2); several triggers get 30 s of bias, 1.5 s for each trigger but the
last and 5 s for the last (Section 2.4.4). Normal viewing, the experiment's
control (Section 3.1), shows the trigger image(s) first and then the bias.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from afterimage_video import limits
from afterimage_video.errors import InputError
from afterimage_video.limits import (
    MAX_PLAYS,
    MAX_TOTAL_SECONDS,
    MAX_TOTAL_TEXT,
    seconds_text,
    total_text,
)
from afterimage_video.output.timing.framerate import fps_problem, fps_shown
from afterimage_video.output.timing.shown import BIAS, CARD, REST, shown_image, trigger_name

DEFAULT_FPS = Fraction(30)
ORDERS = ("afterimage", "normal")

SINGLE_BIAS_SECONDS = Fraction(20)
SINGLE_TRIGGER_SECONDS = Fraction(5)
MULTI_BIAS_SECONDS = Fraction(30)
MULTI_FIRST_TRIGGER_SECONDS = Fraction(3, 2)
MULTI_LAST_TRIGGER_SECONDS = Fraction(5)


@dataclass(frozen=True)
class Segment:
    """One image held on screen, by its name: "bias", "trigger-K" (K from 1), "rest", "card"
    (see :mod:`afterimage_video.output.timing.shown`)."""

    image: str
    first_frame: int
    frame_count: int

    @property
    def kind(self) -> str:
        """'bias', 'trigger', 'rest' or 'card': what the segment is for (a playlist's
        images are named item-N/bias ...)."""
        return shown_image(self.image).kind


@dataclass(frozen=True)
class Timeline:
    """The sequence at a frame rate: its segments in order, each starting where one ends."""

    fps: Fraction
    segments: tuple[Segment, ...]

    @property
    def frame_count(self) -> int:
        last = self.segments[-1]
        return last.first_frame + last.frame_count

    @property
    def seconds(self) -> Fraction:
        return Fraction(self.frame_count, self.fps)

    @property
    def images(self) -> tuple[str, ...]:
        """The distinct images shown, in order of first appearance."""
        return tuple(dict.fromkeys(segment.image for segment in self.segments))


@dataclass(frozen=True)
class Timing:
    """How long each image is shown; None means the paper's duration for the sequence."""

    fps: Fraction = DEFAULT_FPS
    bias_seconds: Fraction | None = None
    trigger_seconds: tuple[Fraction, ...] | None = None
    order: str = "afterimage"
    plays: int = 1  # the whole sequence this many times in a row
    # An exhibition loop: a card before every play, a rest after every play (the last
    # included, so that a player looping the file keeps it), and whole plays until
    # `duration` is reached (instead of `plays`).
    card_seconds: Fraction | None = None
    rest_seconds: Fraction | None = None
    duration: Fraction | None = None

    def __post_init__(self) -> None:
        check_fps(self.fps)
        object.__setattr__(self, "fps", Fraction(self.fps))  # 30 given as an int: the same rate
        if self.order not in ORDERS:
            message = f"order {self.order!r} is not one of {', '.join(ORDERS)}"
            raise InputError(message)
        if limits.PLAYS.problem(self.plays) is not None or self.plays == 0:
            message = f"the sequence must play 1..{MAX_PLAYS} times, not {self.plays!r}"
            raise InputError(message)
        durations = [self.bias_seconds, *(self.trigger_seconds or ())]
        durations += [self.card_seconds, self.rest_seconds]
        for seconds in durations:
            problem = None if seconds is None else limits.seconds_problem(seconds)
            if seconds is not None and problem is not None:
                message = f"duration {seconds_text(seconds)} s {problem}"
                raise InputError(message)
        if self.trigger_seconds is not None and not self.trigger_seconds:
            message = "trigger durations: give at least one number of seconds"
            raise InputError(message)


@dataclass(frozen=True)
class Planned:
    """A timing laid out on frames: the timeline, notes on rounding, and its plays."""

    timeline: Timeline
    notes: tuple[str, ...]  # things the user should know: rounding to whole frames
    plays: int = 1  # how many times the sequence plays (a duration asks for whole plays)


def check_fps(fps: Fraction) -> None:
    problem = fps_problem(Fraction(fps)) if isinstance(fps, int | Fraction) else "is not a number"
    if problem is not None:
        message = f"frame rate {fps!r} {problem}"
        raise InputError(message)


def parse_seconds(text: str, what: str = "duration") -> Fraction:
    """'1.5' -> 3/2 exactly: decimal text, not binary floating point; within the bounds."""
    value = limits.parse_seconds(text)
    if isinstance(value, str):
        message = f"{what} {text!r} {value}"
        raise InputError(message)
    return value


def parse_seconds_list(text: str, what: str = "trigger duration") -> tuple[Fraction, ...]:
    """'1.5,5' -> (3/2, 5)."""
    return tuple(parse_seconds(part, what) for part in text.split(","))


def trigger_count_problem(given: int, triggers: int) -> str | None:
    """Why `given` trigger durations cannot time `triggers` trigger images; None if they can."""
    if given == triggers or given == 1 or (given == 2 and triggers > 2):
        return None
    values = "1 value" if given == 1 else f"{given} values"
    images = "1 trigger image" if triggers == 1 else f"{triggers} trigger images"
    if triggers == 1:
        right = "give one value"
    elif triggers == 2:
        right = "give one value (both alike) or two (one each)"
    else:
        right = f"give 1 (all alike), {triggers} (one each) or 2 (the first ones, the last)"
    return f"{values} for {images}; {right}"


def trigger_durations(given: Sequence[Fraction] | None, triggers: int) -> tuple[Fraction, ...]:
    """One duration per trigger.

    Given one value, every trigger gets it; given two for three or more
    triggers, the first applies to all but the last (the paper's "first
    trigger(s) 1.5 s, last 5 s"); otherwise one value per trigger.
    """
    if given is None:
        if triggers == 1:
            return (SINGLE_TRIGGER_SECONDS,)
        return (MULTI_FIRST_TRIGGER_SECONDS,) * (triggers - 1) + (MULTI_LAST_TRIGGER_SECONDS,)
    if len(given) == triggers:
        return tuple(given)
    if len(given) == 1:
        return tuple(given) * triggers
    if len(given) == 2 and triggers > 2:
        return (given[0],) * (triggers - 1) + (given[1],)
    shown = ",".join(seconds_text(s) for s in given)
    message = f"trigger durations {shown}: {trigger_count_problem(len(given), triggers)}"
    raise InputError(message)


def bias_duration(given: Fraction | None, triggers: int) -> Fraction:
    if given is not None:
        return given
    return SINGLE_BIAS_SECONDS if triggers == 1 else MULTI_BIAS_SECONDS


def shown_order(
    bias: Fraction, triggers: Sequence[Fraction], order: str
) -> list[tuple[str, Fraction]]:
    named = [(trigger_name(k), seconds) for k, seconds in enumerate(triggers, 1)]
    if order == "normal":
        return [*named, (BIAS, bias)]
    return [(BIAS, bias), *named]


def frame_at(seconds: Fraction, fps: Fraction) -> int:
    """The frame on which an event at `seconds` falls: round half up, exactly."""
    return math.floor(seconds * fps + Fraction(1, 2))


def cut_segments(shown: Sequence[tuple[str, Fraction]], fps: Fraction) -> tuple[Segment, ...]:
    """Each (image, seconds) in turn as a segment: segment k starts on the frame of S_k, the
    seconds of the segments before it (:func:`frame_at`), and ends where the next starts, so
    the cuts never drift however long the sequence. A segment shorter than half a frame
    comes out with no frames: the caller refuses it in its own words."""
    segments: list[Segment] = []
    elapsed = Fraction(0)
    for image, seconds in shown:
        first = frame_at(elapsed, fps)
        elapsed += seconds
        segments.append(Segment(image, first, frame_at(elapsed, fps) - first))
    return tuple(segments)


def played(timing: Timing, triggers: int) -> tuple[list[tuple[str, Fraction]], int]:
    """One play of a sequence with one bias image and `triggers` trigger images, as
    (image, seconds) in the order shown (the card, the sequence, the rest), and how many
    times it plays; in seconds, for a video's timeline and the browser player alike."""
    if triggers < 1:
        message = "a sequence needs at least one trigger image"
        raise InputError(message)
    bias = bias_duration(timing.bias_seconds, triggers)
    durations = trigger_durations(timing.trigger_seconds, triggers)
    play = shown_order(bias, durations, timing.order)
    if timing.card_seconds is not None:
        play = [(CARD, timing.card_seconds), *play]
    if timing.rest_seconds is not None:
        play = [*play, (REST, timing.rest_seconds)]
    plays = timing.plays
    one_play = sum((seconds for _, seconds in play), Fraction(0))
    if timing.duration is not None:
        plays = max(1, math.ceil(timing.duration / one_play))  # whole plays, reaching it
    total = one_play * plays
    if total > MAX_TOTAL_SECONDS:
        message = f"the sequence lasts {total_text(total)}; {MAX_TOTAL_TEXT} at most"
        raise InputError(message)
    return play, plays


def plan(timing: Timing, triggers: int) -> Planned:
    """The timeline of a sequence with one bias image and `triggers` trigger images."""
    play, plays = played(timing, triggers)
    shown = play * plays
    segments = cut_segments(shown, timing.fps)
    for (image, seconds), segment in zip(shown, segments, strict=True):
        if segment.frame_count < 1:
            message = (
                f"{image}: {seconds_text(seconds)} s is less than one frame at"
                f" {fps_shown(timing.fps)} fps;"
                f" make it at least {seconds_text(1 / timing.fps)} s"
            )
            raise InputError(message)
    first_play = zip(play, segments[: len(play)], strict=True)
    notes = tuple(
        uneven_note(seconds, segment, timing.fps)
        for (_, seconds), segment in first_play
        if (seconds * timing.fps).denominator != 1
    )
    return Planned(Timeline(timing.fps, segments), notes, plays)


def uneven_note(seconds: Fraction, segment: Segment, fps: Fraction) -> str:
    """What becomes of a duration that is not a whole number of frames."""
    return (
        f"{segment.image}: {seconds_text(seconds)} s is {float(seconds * fps):g} frames at"
        f" {fps_shown(fps)} fps, not a whole number; it starts on frame {segment.first_frame}"
        f" and lasts {segment.frame_count} frames"
        f" ({float(Fraction(segment.frame_count, fps)):g} s)"
    )


def total_seconds(bias: Fraction, triggers: Sequence[Fraction], plays: int) -> Fraction:
    """How long a whole output lasts: its plays of the bias and every trigger."""
    return (bias + sum(triggers, Fraction(0))) * plays
