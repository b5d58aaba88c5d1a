"""Start timecodes: HH:MM:SS:FF, and HH:MM:SS;FF (drop-frame) where the rate allows it.

A timecode counts frames at the rate's nominal whole number (24 at 23.976,
30 at 29.97). Drop-frame timecode skips frame numbers 0 and 1 (0..3 at 59.94,
0..7 at 119.88) at the start of every minute except each tenth, so that it
keeps to the clock at 30000/1001 and its multiples; it exists only there
(SMPTE 12M), and those skipped numbers are no timecode at all.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

from afterimage_video.errors import InputError
from afterimage_video.output.timing.framerate import drop_frame_problem, fps_shown

TIMECODE = re.compile(r"(\d{2}):(\d{2}):(\d{2})([:;])(\d{2,3})")


@dataclass(frozen=True)
class Timecode:
    text: str
    drop_frame: bool
    frame: int  # the frame number it names, counted from 00:00:00:00


def nominal_rate(fps: Fraction) -> int:
    """The whole number of frame labels a second: 24 at 24000/1001, 30 at 29.97."""
    return math.ceil(fps)


def parse_timecode(text: str, fps: Fraction) -> Timecode:
    match = TIMECODE.fullmatch(text.strip())
    if match is None:
        message = f"--timecode {text!r}: give HH:MM:SS:FF, or HH:MM:SS;FF for drop-frame"
        raise InputError(message)
    hours, minutes, seconds, separator, frames = match.groups()
    h, m, s, f = int(hours), int(minutes), int(seconds), int(frames)
    drop = separator == ";"
    rate = nominal_rate(fps)
    if h > 23 or m > 59 or s > 59 or f >= rate:
        message = (
            f"--timecode {text}: hours 0..23, minutes and seconds 0..59, frames"
            f" 0..{rate - 1} at {fps_shown(fps)} fps"
        )
        raise InputError(message)
    if drop:
        problem = drop_frame_problem(fps)
        if problem is not None:
            raise InputError(f"--timecode {text}: {problem}")
        dropped = 2 * rate // 30
        if s == 0 and f < dropped and m % 10 != 0:
            message = (
                f"--timecode {text}: drop-frame timecode skips frames 00..{dropped - 1:02d}"
                " at the start of every minute but each tenth; that label does not exist"
            )
            raise InputError(message)
        minutes_total = 60 * h + m
        skipped = dropped * (minutes_total - minutes_total // 10)
        frame = ((h * 60 + m) * 60 + s) * rate + f - skipped
    else:
        frame = ((h * 60 + m) * 60 + s) * rate + f
    return Timecode(match.group(0), drop, frame)


def checked_timecode(text: str | None, fps: Fraction) -> str | None:
    """The timecode as it will be written, checked against the rate; None stays None."""
    return None if text is None else parse_timecode(text, fps).text
