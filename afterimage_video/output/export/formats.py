"""Which format an output path names, which profiles each format takes, and at which sizes.

The extension chooses the container (.mp4, .mov, .mkv, .gif; .json for the
manifest alone; .glb and .gltf for a glTF scene, see output/scene/); a file name with
an ffmpeg-style frame number (``%06d``, ``%d``) and .png is a numbered PNG sequence.
``--profile`` chooses the codec within the container, and a profile that the container
cannot hold is refused with the container that can. Of the sizes the tool takes (16 to
8192 px a side, :mod:`afterimage_video.limits`), every profile codes every one but those
:func:`size_problem` names; those are refused before any work.
"""

from __future__ import annotations

import re
from pathlib import Path

FORMATS = {".mp4": "mp4", ".mov": "mov", ".mkv": "mkv", ".gif": "gif", ".json": "json"}
FORMATS |= {".glb": "glb", ".gltf": "gltf"}  # the timeline as a 3D scene
SCENE_FORMATS = ("glb", "gltf")
PNG_SEQUENCE = "png-sequence"
# The profiles of each format, the default first.
PROFILES = {
    "mp4": ("browser", "exact", "hevc", "browser-444"),
    "mov": ("prores", "prores-4444", "dnxhr"),
    "mkv": ("archive",),
}
ALL_PROFILES = tuple(profile for profiles in PROFILES.values() for profile in profiles)
HOME = {profile: fmt for fmt, profiles in PROFILES.items() for profile in profiles}
CRF_PROFILES = ("browser", "hevc", "browser-444")  # the lossy codecs that take a quality
TIMECODE_FORMATS = ("mov", "mp4")
FRAME_NUMBER = re.compile(r"%0?(\d*)d")


def frame_pattern(path: Path) -> bool:
    """Whether the file name holds one frame-number field (frame-%06d.png)."""
    return len(FRAME_NUMBER.findall(path.name)) == 1 and "%" not in FRAME_NUMBER.sub("", path.name)


def format_of(path: Path) -> str | None:
    """The format `path` names, or None if it names none."""
    if path.suffix.lower() == ".png" and frame_pattern(path):
        return PNG_SEQUENCE
    return FORMATS.get(path.suffix.lower())


def known_formats() -> str:
    return ", ".join(FORMATS) + ", or a numbered PNG sequence (frames/frame-%06d.png)"


def default_profile(fmt: str) -> str | None:
    profiles = PROFILES.get(fmt)
    return profiles[0] if profiles else None


def profile_problem(profile: str, fmt: str) -> str | None:
    """Why `profile` cannot be written as `fmt`; None if it can."""
    if profile not in HOME:
        return f"profile {profile!r} is not one of {', '.join(ALL_PROFILES)}"
    home = HOME[profile]
    if home == fmt:
        return None
    if fmt in ("gif", PNG_SEQUENCE, *SCENE_FORMATS):
        what = {"gif": "a GIF", PNG_SEQUENCE: "a PNG sequence"}.get(fmt, "a glTF scene")
        return f"a profile is for video files; this writes {what}, exact by itself"
    if fmt == "json":
        return None  # the manifest alone: the profile is only recorded
    return f"profile {profile!r} is written as .{home}, not .{fmt}; use -o NAME.{home}"


# The sizes a profile's codec cannot take: chroma at half the columns (4:2:2) or half the
# columns and rows (4:2:0) needs them even; DNxHR's smallest picture is 256 x 120.
HALF_COLUMNS = ("prores", "dnxhr")
HALF_COLUMNS_AND_ROWS = ("browser", "hevc")
LEAST_SIZE = {"dnxhr": (256, 120)}


def size_problem(fmt: str, profile: str | None, width: int, height: int) -> str | None:
    """Why `fmt` with `profile` (None: the format's default) cannot code `width` x `height`
    px; None if it can. The one place for the codecs' sizes: the writers ask it too."""
    chosen = profile or default_profile(fmt)
    size = f"size {width}x{height}"
    if chosen == "browser" and (width % 2 or height % 2):
        return (
            f"{size}: the browser MP4 profile needs an even width and height (its chroma has"
            " half the resolution); use an even size or --profile exact"
        )
    if chosen == "hevc" and (width % 2 or height % 2):
        return f"{size}: the hevc profile (4:2:0) needs an even width and height"
    if chosen in HALF_COLUMNS and width % 2:
        return (
            f"{size}: the {chosen} profile has 4:2:2 chroma (half the columns), so it needs an"
            " even width; use an even width or --profile prores-4444"
        )
    least_width, least_height = LEAST_SIZE.get(chosen or "", (1, 1))
    if width < least_width or height < least_height:
        return (
            f"{size}: the {chosen} profile codes pictures of at least"
            f" {least_width}x{least_height} px; give a larger --size or another profile"
        )
    return None
