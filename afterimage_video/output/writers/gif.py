"""Animated GIF: one frame per segment, exact colours, durations in 10 ms steps.

Each frame is coded by Pillow already in palette mode, with a palette made of
exactly the colours the image holds (its greys, the crosshair's black and
green), so nothing is quantised or dithered and decoded pixels equal the
stills. GIF stores frame delays in 10 ms steps; a segment whose duration is not
a whole number of them is rounded to the nearest step and a note says so.
A GIF image block holds at most 256 colours, and splitting a frame into two
blocks breaks its timing (browsers show a 0 ms block for 100 ms). A blurred
trigger image can need more: black blurred against white gives every grey
from 0 to 255, and the crosshair adds its green. Such an image is fitted by
:func:`fit_palette`: the colours of the pixels that must stay exact (cell
centres, crosshair) are kept, and the least-used other greys are merged into a
kept neighbour 1/255 away until 256 remain; a note and the manifest say so.
Two segments in a row that show the very same picture (two targets that
happen to give one trigger image) become one frame of their summed duration;
the manifest still lists both segments.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from afterimage_video.arrays import RGB, Mask
from afterimage_video.errors import InputError, InternalError, OutputError
from afterimage_video.output.timing.timeline import Timeline

if TYPE_CHECKING:
    from PIL import Image


MAX_COLOURS = 256
MAX_CENTISECONDS = 0xFFFF  # a 16-bit field


@dataclass(frozen=True)
class GifFrame:
    """One segment as a GIF frame: its image and how long it shows."""

    image: str
    centiseconds: int


@dataclass(frozen=True)
class ColourMerge:
    """What fitting an image to a GIF palette changed: colours merged, pixels moved."""

    merged: tuple[tuple[tuple[int, int, int], tuple[int, int, int]], ...]  # (from, into)
    pixels: int
    largest_change: int  # in 1/255, the largest channel difference of a moved pixel

    def manifest_entry(self) -> dict[str, Any]:
        return {
            "pixels": self.pixels,
            "largest_change": self.largest_change,
            "merged": [{"from": list(a), "into": list(b)} for a, b in self.merged],
        }


@dataclass(frozen=True)
class GifPlan:
    """The frames, the loop and the notes on rounding their delays."""

    frames: tuple[GifFrame, ...]
    loop: int  # plays: 0 forever, N the whole sequence N times
    notes: tuple[str, ...]


def check_loop(loop: int) -> None:
    if isinstance(loop, bool) or not isinstance(loop, int) or loop < 0:
        message = f"loop {loop!r} must be 0 (forever) or the number of times to play"
        raise InputError(message)


def gif_plan(timeline: Timeline, loop: int = 0) -> GifPlan:
    """Frame delays in centiseconds, rounded half up, with a note for each rounding."""
    check_loop(loop)
    frames = []
    notes = []
    for segment in timeline.segments:
        exact = Fraction(segment.frame_count * 100, timeline.fps)
        centiseconds = int(exact + Fraction(1, 2))
        if centiseconds > MAX_CENTISECONDS:
            message = (
                f"{segment.image}: {float(exact) / 100:g} s is longer than a GIF frame can"
                f" last ({MAX_CENTISECONDS / 100:g} s); use MP4 or a shorter duration"
            )
            raise InputError(message)
        centiseconds = max(1, centiseconds)
        if exact != centiseconds:
            notes.append(
                f"{segment.image}: {float(exact) * 10:g} ms shown for {centiseconds * 10} ms;"
                " GIF stores durations in 10 ms steps"
            )
        frames.append(GifFrame(segment.image, centiseconds))
    return GifPlan(tuple(frames), loop, tuple(notes))


def _packed(image: RGB) -> np.ndarray[Any, Any]:
    """Each pixel's colour as one number 0xRRGGBB."""
    packed: np.ndarray[Any, Any] = (
        (image[..., 0].astype(np.uint32) << 16)
        | (image[..., 1].astype(np.uint32) << 8)
        | image[..., 2].astype(np.uint32)
    )
    return packed


def _rgb(colour: int) -> tuple[int, int, int]:
    return (colour >> 16) & 255, (colour >> 8) & 255, colour & 255


def _distance(a: int, b: int) -> int:
    return max(abs(x - y) for x, y in zip(_rgb(a), _rgb(b), strict=True))


def _unpacked(packed: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """Numbers 0xRRGGBB back to colours: one more axis, of red, green and blue."""
    return np.stack([(packed >> 16) & 255, (packed >> 8) & 255, packed & 255], axis=-1)


def _exact_colours(packed: np.ndarray[Any, Any], exact: Mask) -> set[int]:
    """The colours of the pixels that must stay exact; refused if a GIF frame cannot hold them."""
    kept = set(np.unique(packed[exact]).tolist())
    if len(kept) > MAX_COLOURS:
        message = (
            f"{len(kept)} colours must stay exact (cell centres and crosshair), more than a"
            f" GIF frame's {MAX_COLOURS}; write MP4 instead"
        )
        raise OutputError(message)
    return kept


def _merge_least_used(
    colours: np.ndarray[Any, Any], counts: np.ndarray[Any, Any], kept: set[int]
) -> dict[int, int]:
    """Which colour merges into which, least-used first, until MAX_COLOURS remain.

    A colour merged into is added to `kept`: a pixel moved once is not moved again.
    """
    remaining = set(colours.tolist())
    candidates = sorted(
        (int(count), int(colour)) for colour, count in zip(colours, counts, strict=True)
    )
    mapping: dict[int, int] = {}
    for _, colour in candidates:
        if len(remaining) <= MAX_COLOURS:
            break
        if colour in kept:
            continue
        remaining.discard(colour)
        into = min(remaining, key=lambda other: (_distance(colour, other), other))
        mapping[colour] = into
        kept.add(into)
    if len(remaining) > MAX_COLOURS:  # every colour left is needed exactly
        message = (
            f"the image needs {len(remaining)} exact colours, more than a GIF frame's"
            f" {MAX_COLOURS}; write MP4 instead"
        )
        raise OutputError(message)
    return mapping


def _recoloured(
    image: RGB, packed: np.ndarray[Any, Any], mapping: dict[int, int]
) -> tuple[RGB, int]:
    """The image with every pixel of a merged colour in the colour it merged into; how many
    pixels changed."""
    lookup_from = np.array(sorted(mapping), dtype=np.uint32)
    lookup_to = np.array([mapping[c] for c in sorted(mapping)], dtype=np.uint32)
    position = np.searchsorted(lookup_from, packed)
    position = np.minimum(position, len(lookup_from) - 1)
    moved = lookup_from[position] == packed
    fitted = image.copy()
    fitted[moved] = _unpacked(lookup_to[position[moved]])
    return fitted, int(moved.sum())


def fit_palette(image: RGB, exact: Mask) -> tuple[RGB, ColourMerge]:
    """The image with at most 256 colours, the colours of the `exact` pixels untouched.

    While there are too many, the least-used colour that no exact pixel holds
    is merged into its nearest remaining colour (a blur grey into the grey
    1/255 away), which is kept from then on so that no pixel moves twice.
    An image that already fits is returned as it is.
    """
    if paletted(image) is not None:
        return image, ColourMerge((), 0, 0)
    return _merged(image, exact)


def _merged(image: RGB, exact: Mask) -> tuple[RGB, ColourMerge]:
    """The image with its least-used free colours merged until MAX_COLOURS remain."""
    packed = _packed(image)
    colours, counts = np.unique(packed, return_counts=True)
    mapping = _merge_least_used(colours, counts, _exact_colours(packed, exact))
    fitted, pixels = _recoloured(image, packed, mapping)
    merge = ColourMerge(
        merged=tuple((_rgb(a), _rgb(b)) for a, b in sorted(mapping.items())),
        pixels=pixels,
        largest_change=max(_distance(a, b) for a, b in mapping.items()),
    )
    return fitted, merge


def fit_images(
    images: Mapping[str, RGB], exact: Mask
) -> tuple[dict[str, Paletted], dict[str, ColourMerge]]:
    """Every image as a GIF frame, fitted to a palette where it has too many colours; the
    merges made, by image (none if all fit)."""
    frames: dict[str, Paletted] = {}
    merges: dict[str, ColourMerge] = {}
    for name, image in images.items():
        frame = paletted(image)
        if frame is None:
            fitted, merges[name] = _merged(image, exact)
            frame = paletted(fitted)
        if frame is None:  # cannot happen: fitting leaves at most MAX_COLOURS
            # fit_palette keeps MAX_COLOURS at most, whatever the image: a fault of its own
            raise InternalError(f"{name}: fitting left more than {MAX_COLOURS} colours")
        frames[name] = frame
    return frames, merges


def merge_note(image: str, merge: ColourMerge) -> str:
    count = len(merge.merged)
    colours = "colour" if count == 1 else "colours"
    return (
        f"{image}: a GIF frame holds at most {MAX_COLOURS} colours; merged {count} blur"
        f" {colours} into a neighbour, changing {merge.pixels} pixels by at most"
        f" {merge.largest_change}/255 (cell centres and crosshair exact);"
        " --profile exact MP4 or --blur 1 gives exact pixels"
    )


Box = tuple[int, int, int, int]  # left, top, right, bottom


@dataclass(frozen=True)
class Paletted:
    """An image as a GIF frame stores it: its colours as 0xRRGGBB, rising (at most 256),
    and each pixel's index among them."""

    colours: np.ndarray[Any, np.dtype[np.uint32]]
    indices: np.ndarray[Any, np.dtype[np.uint8]]

    def pillow_image(self, box: Box | None = None) -> Image.Image:
        """A palette-mode image of these indices (those in `box`, if given) and colours."""
        from PIL import Image

        indices = self.indices
        if box is not None:
            left, top, right, bottom = box
            indices = indices[top:bottom, left:right]
        height, width = indices.shape
        image = Image.frombytes("P", (width, height), np.ascontiguousarray(indices).tobytes())
        image.putpalette(_unpacked(self.colours).astype(np.uint8).tobytes())
        return image


def _non_grey(image: RGB) -> Mask:
    """True where a pixel's red, green and blue are not all one, found by comparing each of
    the image's bytes (R G B R G B ...) with the next: two passes over contiguous bytes, where
    comparing the channels' strided views takes twice as long."""
    flat = np.ascontiguousarray(image).reshape(-1)
    step = flat[1:] != flat[:-1]
    others: Mask = step[0::3] | step[1::3]
    return others.reshape(image.shape[:2])


def paletted(image: RGB) -> Paletted | None:
    """The image's colours and each pixel's index among them; None if it has more colours
    than a GIF frame holds.

    The images are greys but for the crosshair's few pixels, so a grey is counted
    and looked up by its one byte, and only the other pixels by their colour.
    """
    from PIL import Image

    red = np.ascontiguousarray(image[..., 0])
    others = _non_grey(image)
    other_rows = np.flatnonzero(others.any(axis=1))  # few: searched row by row
    other_colours = image[other_rows][others[other_rows]]
    other_pixels = _packed(other_colours)
    # Pillow counts a byte's values in one pass, where numpy's bincount widens each first;
    # the other pixels' reds are no greys.
    grey_counts = np.array(Image.fromarray(red).histogram(), dtype=np.int64)
    np.subtract.at(grey_counts, other_colours[:, 0], 1)
    greys = np.flatnonzero(grey_counts).astype(np.uint32) * 0x10101  # 0xGGGGGG = G * 0x010101
    colours = np.union1d(greys, other_pixels).astype(np.uint32)
    if len(colours) > MAX_COLOURS:
        return None
    index_of_grey = np.zeros(256, dtype=np.uint8)
    index_of_grey[greys // 0x10101] = np.searchsorted(colours, greys)
    indices = np.take(index_of_grey, red)
    if len(other_pixels):
        rows = indices[other_rows]
        rows[others[other_rows]] = np.searchsorted(colours, other_pixels)
        indices[other_rows] = rows
    return Paletted(colours, indices)


def palette_frame(image: RGB) -> Paletted:
    """The image as a GIF frame, its palette exactly its colours; refused if it has too many."""
    frame = paletted(image)
    if frame is None:
        count = len(np.unique(_packed(image)))
        message = (
            f"the image holds {count} colours, more than a GIF frame's {MAX_COLOURS};"
            " write MP4 instead, or use fewer blur levels"
        )
        raise OutputError(message)
    return frame


def _whole(frame: Paletted) -> Box:
    height, width = frame.indices.shape
    return 0, 0, width, height


def changed_box(before: Paletted, after: Paletted) -> Box | None:
    """The smallest box holding every pixel that `after` shows in another colour than
    `before`; None if there is none.

    When the image's edges change on all four sides the box is the whole image,
    known from those few pixels alone (as it is from a bias image to its trigger).
    """

    def changed(rows: Any, columns: Any) -> Any:
        was = before.colours[before.indices[rows, columns]]
        return was != after.colours[after.indices[rows, columns]]

    everywhere = slice(None)
    edges = [changed(0, everywhere), changed(-1, everywhere)]
    edges += [changed(everywhere, 0), changed(everywhere, -1)]
    if all(edge.any() for edge in edges):
        return _whole(after)
    every = changed(everywhere, everywhere)
    rows = np.flatnonzero(every.any(axis=1))
    if rows.size == 0:
        return None
    columns = np.flatnonzero(every.any(axis=0))
    return int(columns[0]), int(rows[0]), int(columns[-1]) + 1, int(rows[-1]) + 1


def shown_frames(frames: Mapping[str, Paletted], plan: GifPlan) -> list[tuple[GifFrame, Box]]:
    """The frames as the file stores them, each with the box of its image it holds. Each
    after the first holds only the box that changed (it stays in place over the picture
    before); two in a row that show the very same picture become one of their summed
    duration, where that fits the 16-bit field."""
    shown: list[tuple[GifFrame, Box]] = []
    for frame in plan.frames:
        current = frames[frame.image]
        if not shown:
            shown.append((frame, _whole(current)))
            continue
        last, last_box = shown[-1]
        box = changed_box(frames[last.image], current)
        total = last.centiseconds + frame.centiseconds
        if box is None and total <= MAX_CENTISECONDS:
            shown[-1] = (replace(last, centiseconds=total), last_box)
            continue
        shown.append((frame, box or _whole(current)))
    return shown


def _loop_extension(loop: int) -> bytes:
    """The NETSCAPE2.0 block: GIF's count is repeats after the first play, 0 forever; a GIF
    without the block plays once."""
    if loop == 1:
        return b""
    repeats = 0 if loop == 0 else loop - 1
    return b"!\xff\x0bNETSCAPE2.0\x03\x01" + struct.pack("<H", repeats) + b"\x00"


def gif_bytes(frames: Mapping[str, Paletted], plan: GifPlan) -> Iterator[bytes]:
    """The GIF file, block by block.

    Each frame carries its own colour table and delay and stays in place under
    the next (disposal 1). Pillow codes each frame's pixels (LZW); the file
    around them is written here, since Pillow's animated writer compares every
    pair of frames in full to find what changed, a third of the writing time,
    where :func:`changed_box` mostly needs to look at the edges alone.
    """
    from PIL import GifImagePlugin

    height, width = frames[plan.frames[0].image].indices.shape
    # No global colour table: every frame has its own.
    yield b"GIF89a" + struct.pack("<HHBBB", width, height, 0, 0, 0)
    yield _loop_extension(plan.loop)
    for frame, box in shown_frames(frames, plan):
        left, top = box[:2]
        picture = frames[frame.image].pillow_image(box)
        yield from GifImagePlugin.getdata(
            picture,
            offset=(left, top),
            duration=frame.centiseconds * 10,
            disposal=1,
            include_color_table=True,
        )
    yield b";"


def write_gif(path: Path, frames: Mapping[str, Paletted], plan: GifPlan) -> None:
    with path.open("wb") as file:
        for block in gif_bytes(frames, plan):
            file.write(block)


def gif_writer(frames: Mapping[str, Paletted], plan: GifPlan) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        write_gif(path, frames, plan)

    return write
