"""The timeline as animation keys: one key at every segment's start and one at the end.

glTF animations are timed in seconds, as single-precision floats: the key of segment k is
first_frame / fps, the moment the video's frame first_frame goes up, so the scene switches
where the video cuts. Each quad's visibility is 1 from a segment that shows its image to
the next segment's start (STEP interpolation holds a key's value until the next key); the
key at the end holds the last image, as a video's last frame stays up, and makes the
animation as long as the video.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from afterimage_video.output.timing.framerate import fps_number, fps_rational
from afterimage_video.output.timing.timeline import Timeline


@dataclass(frozen=True)
class Keys:
    """The key times in seconds, exactly, and each image's visibility at every key."""

    times: tuple[Fraction, ...]
    visible: dict[str, tuple[int, ...]]  # image -> 0 or 1 at each key


def animation_keys(timeline: Timeline) -> Keys:
    """A key at each segment's first frame and one at the last frame's end."""
    fps = timeline.fps
    starts = [Fraction(segment.first_frame) / fps for segment in timeline.segments]
    times = (*starts, Fraction(timeline.frame_count) / fps)
    shown = [segment.image for segment in timeline.segments]
    shown.append(shown[-1])
    visible = {image: tuple(int(s == image) for s in shown) for image in timeline.images}
    return Keys(times, visible)


def float32_seconds(times: tuple[Fraction, ...]) -> np.ndarray[Any, np.dtype[np.float32]]:
    return np.array([float(t) for t in times], dtype="<f4")


def rounding_note(keys: Keys, fps: Fraction) -> str | None:
    """A note when a key's single-precision time is off by more than a quarter frame: an
    engine may then switch that quad a frame early or late: from about 9 h into a sequence at
    240 fps, 18 h at 120 fps, and at 60 fps or less never within the 24 hours it may last."""
    stored = float32_seconds(keys.times).astype(np.float64)
    errors = [abs(Fraction(float(s)) - t) for s, t in zip(stored, keys.times, strict=True)]
    worst = max(errors)
    if worst * fps <= Fraction(1, 4):
        return None
    return (
        f"the glTF animation's times are single-precision floats: at {float(keys.times[-1]):g} s"
        f" a switch is off by up to {float(worst) * 1000:.2f} ms ({float(worst * fps):.2f}"
        " frames); the root node's extras give every segment's first frame exactly"
    )


def segment_extras(timeline: Timeline, nodes: dict[str, int]) -> dict[str, Any]:
    """The root node's extras: the timeline as the manifest gives it, each segment with its
    start in seconds and the node of its quad, for engines without KHR_node_visibility."""
    fps = timeline.fps
    return {
        "fps": fps_number(fps),
        "fps_rational": fps_rational(fps),
        "frame_count": timeline.frame_count,
        "seconds": float(timeline.seconds),
        "segments": [
            {
                "image": segment.image,
                "kind": segment.kind,
                "node": nodes[segment.image],
                "first_frame": segment.first_frame,
                "frame_count": segment.frame_count,
                "start_seconds": float(Fraction(segment.first_frame) / fps),
                "seconds": float(Fraction(segment.frame_count) / fps),
            }
            for segment in timeline.segments
        ],
    }
