"""The choices an MP4 is made with, apart from the code that makes it: every render's
request carries them, and a GIF's or a film's has no need of the MP4 writer."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from afterimage_video.errors import InputError

# browser-444: the browser profile's H.264 with full-resolution chroma (High 4:4:4), for colour
# renders whose squares are too small for 4:2:0 to keep their centres' colours.
PROFILES = ("browser", "exact", "browser-444")
PRESETS = (
    "ultrafast",
    "superfast",
    "veryfast",
    "faster",
    "fast",
    "medium",
    "slow",
    "slower",
    "veryslow",
    "placebo",
)
DEFAULT_CRF = 18.0
# x264 codes crf below 1 losslessly, which needs High 4:4:4 Predictive, a profile browsers
# do not play: 1 is the lowest crf of the browser profile (its greys are then within 2/255).
LOWEST_BROWSER_CRF = 1.0


@dataclass(frozen=True)
class Mp4Options:
    """The MP4 profile, its crf and x264 preset, the keyframe interval, a start timecode."""

    profile: str = "browser"
    crf: float = DEFAULT_CRF
    preset: str = "medium"
    keyframe_seconds: Fraction = Fraction(2)
    timecode: str | None = None  # a start timecode track, HH:MM:SS:FF

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            message = f"MP4 profile {self.profile!r} is not one of {', '.join(PROFILES)}"
            raise InputError(message)
        if not 0 <= self.crf <= 51:
            message = f"crf {self.crf:g} is outside 0..51"
            raise InputError(message)
        if self.profile == "browser" and self.crf < LOWEST_BROWSER_CRF:
            message = (
                f"crf {self.crf:g}: the browser profile's lowest is {LOWEST_BROWSER_CRF:g}"
                " (below it x264 codes losslessly, which browsers cannot play);"
                " use --profile exact for lossless video"
            )
            raise InputError(message)
        if self.preset not in PRESETS:
            message = f"x264 preset {self.preset!r} is not one of {', '.join(PRESETS)}"
            raise InputError(message)
        if self.keyframe_seconds <= 0:
            message = f"keyframe interval {float(self.keyframe_seconds):g} s must be more than 0"
            raise InputError(message)
