"""How the browser profiles check a coded picture: the probes' largest deviation, how far it
may go (a grey's, a colour's), and the crfs tried until it is within that."""

from __future__ import annotations

from typing import Any

import numpy as np

from afterimage_video.arrays import RGB
from afterimage_video.output.codec.yuv import decoded_rgb_at
from afterimage_video.output.export.mp4_options import LOWEST_BROWSER_CRF

CRF_STEP = 2.0  # how far each retry lowers the crf when a probe decodes too far off
MAX_GREY_ERROR = 2.0  # /255, at every probe pixel after decoding (browser profile)
# A colour's Y'CbCr codes alone stray up to 1.4/255 from it (a grey's: none), and coding adds
# to that through the matrix: a colour image's probes are held to 3/255 in each channel.
MAX_COLOUR_ERROR = 3.0


def crf_steps(asked: float, lowest: float = LOWEST_BROWSER_CRF) -> tuple[float, ...]:
    """The crf asked for, then lower ones down to the browser profile's lowest."""
    steps = [asked]
    while steps[-1] - CRF_STEP > lowest:
        steps.append(steps[-1] - CRF_STEP)
    if steps[-1] > lowest:
        steps.append(lowest)
    return tuple(steps)


def probe_error(
    frame: bytes, size: tuple[int, int], image: RGB, ys: Any, xs: Any, layout: str = "420"
) -> float:
    """How far, in 1/255, a decoded frame of `size` strays from the image at the probes, in
    the channel that strays most (a colour's every channel, as a grey's)."""
    if len(ys) == 0:
        return 0.0
    decoded = decoded_rgb_at(frame, size, ys, xs, layout)
    return float(np.abs(decoded - image[ys, xs]).max())


def allowed_error(image: RGB, ys: Any, xs: Any) -> float:
    """How far a probe may decode from its value: MAX_GREY_ERROR where every probe is a grey,
    MAX_COLOUR_ERROR where any is a colour (see there)."""
    probed = image[ys, xs]
    grey = bool((probed[:, 0] == probed[:, 1]).all() and (probed[:, 1] == probed[:, 2]).all())
    return MAX_GREY_ERROR if grey else MAX_COLOUR_ERROR


def lowered_crf_note(name: str, used: float, asked: float, allowed: float) -> str:
    """The note for an image coded at a lower crf than asked, so as to keep its probes."""
    kept = "grey" if allowed == MAX_GREY_ERROR else "colour in each channel"
    return (
        f"{name}: coded at crf {used:g} instead of {asked:g}, so that every cell"
        f" centre decodes within {allowed:g}/255 of its {kept}"
    )
