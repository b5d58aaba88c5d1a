"""The exclusivity audit: does a target show in the bias alone, the trigger alone, or only in
the predicted afterimage, as the method means it to (Section 1.4)?

Score. A viewer sees a shape where the image's light and dark areas follow it.
Both the target pattern and the image are low-passed over half a square (the
scale at which adjacent squares of similar shades group together, Section
2.4.2, and finer than the shape's strokes of 2 squares, Section 3.1), and the
score is the magnitude of their correlation: 1 where the image is the shape or
its negative, near 0 where the image is independent of it. The scores of the
paper's own stimuli anchor the threshold: its experiment's "light" (f3) and
"hello" (f6) were never recognised under normal viewing (Section 3.3), while
f1's bias is the shape's negative and f2's trigger shows it (Section 2.4.1).

OCR. For a word, tesseract also tries to read it in each image: as shown and
inverted (a dark word on light and a light one on dark), at full size and
shrunk to 1/2 and 1/4 (which also blurs away the squares' pattern), each
stretched to the full grey range. An image in which it reads the word is
recognisable whatever its score.

A target is exclusive when its predicted afterimage is recognisable and neither
its bias nor its trigger is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from afterimage_video.arrays import Grey, Intensities
from afterimage_video.grid import Geometry
from afterimage_video.perception.model import ModelParams, low_pass
from afterimage_video.perception.ocr import read_texts, same_word, tesseract_path
from afterimage_video.perception.previews import Percepts, Seconds, percepts
from afterimage_video.rendering.images import cells_to_pixels
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.rendering.viewing import Viewing
from afterimage_video.shapes.target import TextTarget

# Between the paper's exclusive stimuli (at most about 0.7 in their bias and trigger)
# and its leaking ones (f1's bias and f2's trigger, 0.95 and more); tests/perception
# checks the anchors over many seeds.
RECOGNISABLE_SCORE = 0.85
OCR_SCALES = (1, 2, 4)  # full size, then shrunk by 2 and by 4
IMAGES = ("bias", "trigger", "afterimage")


@dataclass(frozen=True)
class ImageVerdict:
    score: float
    ocr: str | None  # the text read (the closest to the word of all tries), None if not tried
    recognisable: bool


@dataclass(frozen=True)
class TargetVerdict:
    target: str  # the target as the command line named it: text 'hello', svg ...
    bias: ImageVerdict
    trigger: ImageVerdict
    afterimage: ImageVerdict

    @property
    def leaking(self) -> tuple[str, ...]:
        """The images other than the afterimage in which the target is recognisable."""
        return tuple(name for name in ("bias", "trigger") if getattr(self, name).recognisable)

    @property
    def exclusive(self) -> bool:
        return self.afterimage.recognisable and not self.leaking


@dataclass(frozen=True)
class Audit:
    targets: tuple[TargetVerdict, ...]
    ocr: str  # "used", or why it was skipped

    @property
    def exclusive(self) -> bool:
        return all(target.exclusive for target in self.targets)


def block_means(image: Intensities, size: int) -> Intensities:
    """The image's means over size x size blocks (a ragged edge dropped): a cheaper image of
    what a low-pass wider than the blocks keeps."""
    height, width = (image.shape[0] // size) * size, (image.shape[1] // size) * size
    kept = image[:height, :width]
    # Sums of strided slices: whole rows at a time, five times faster than a mean over
    # the axes of a blocked view.
    columns = kept[:, 0::size].astype(np.float64)
    for offset in range(1, size):
        columns += kept[:, offset::size]
    sums = columns[0::size].copy()
    for offset in range(1, size):
        sums += columns[offset::size]
    means: Intensities = sums / (size * size)
    return means


def shape_score(target: Intensities, image: Intensities, square: int) -> float:
    """|correlation| of the target's pattern and the image, both low-passed over half a square.

    Computed at 5 samples a square (block means), which the low-pass leaves unchanged to
    well within the score's precision, at a 25th of the cost.
    """
    return correlation(sampled(target, square), sampled(image, square))


def sampled(image: Intensities, square: int) -> Intensities:
    """The image as shape_score compares it: block means, low-passed over half a square (a
    target's once for its three images)."""
    block = max(square // 5, 1)
    return low_pass(block_means(image, block), square / 2 / block)


def correlation(a: Intensities, b: Intensities) -> float:
    """|correlation| of two sampled images; 0 where one is even."""
    a = a - a.mean()
    b = b - b.mean()
    norm = float(np.sqrt((a * a).sum() * (b * b).sum()))
    if norm < 1e-12:  # an even image (f1's trigger) shows no shape at all
        return 0.0
    return abs(float((a * b).sum()) / norm)


def _word_box(ranks: np.ndarray[Any, Any], geometry: Geometry) -> tuple[slice, slice]:
    """The pixels of the cells that are not the background (the commonest level), and two
    cells around them: where the word is, for OCR."""
    values, counts = np.unique(ranks, return_counts=True)
    rows, columns = np.nonzero(ranks != values[np.argmax(counts)])
    if rows.size == 0:
        return slice(0, 0), slice(0, 0)
    m, (x0, y0) = geometry.square, geometry.origin
    top, bottom = max((rows.min() - 2) * m + y0, 0), max((rows.max() + 3) * m + y0, 0)
    left, right = max((columns.min() - 2) * m + x0, 0), max((columns.max() + 3) * m + x0, 0)
    return slice(int(top), int(bottom)), slice(int(left), int(right))


def ocr_variants(image: Intensities, box: tuple[slice, slice], square: int) -> list[Grey]:
    """The image's word box, as shown and inverted, at each scale, stretched to 0..255."""
    section = image[box]
    variants = []
    for shown in (section, 1 - section):
        for scale in OCR_SCALES:
            # A blur of a tenth of a square at full size (softening the blur's steps),
            # more when shrinking, so that the shrunk image is not aliased.
            small = low_pass(shown, max(square / 10, scale / 2))[::scale, ::scale]
            low, high = float(small.min()), float(small.max())
            stretched = (small - low) / (high - low) if high - low > 1e-9 else small * 0
            variants.append(np.floor(stretched * 255 + 0.5).astype(np.uint8))
    return variants


def _best_read(reads: Sequence[str], word: str) -> str:
    """The word if any try read it; else the longest text read ("" if none)."""
    return next((read for read in reads if same_word(read, word)), max(reads, key=len, default=""))


def audit_rendered(
    rendered: Rendered,
    seconds: Seconds,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
    ocr: bool = True,
    at_hand: Percepts | None = None,
) -> Audit:
    """Every target's bias, trigger and predicted afterimage (at its trigger's onset); `at_hand`,
    the render's percepts at this timing if they were computed already (previews.percepts)."""
    square = rendered.settings.geometry.square
    eye = at_hand or percepts(rendered, seconds, params, viewing)
    images = [
        {"bias": eye.shown.bias, "trigger": trigger, "afterimage": afterimage}
        for trigger, afterimage in zip(eye.shown.triggers, eye.onsets, strict=True)
    ]
    geometry = rendered.settings.geometry
    patterns = [
        sampled(cells_to_pixels(t.astype(np.uint8), geometry).astype(np.float64), square)
        for t in rendered.targets
    ]
    tesseract = tesseract_path() if ocr else None
    words = [
        spec.word if isinstance(spec, TextTarget) else None for spec in rendered.settings.targets
    ]
    reads = _ocr_reads(rendered, images, words, tesseract)
    verdicts = []
    for index, spec in enumerate(rendered.settings.targets):
        per_image = {}
        for name in IMAGES:
            score = correlation(patterns[index], sampled(images[index][name], square))
            read = reads.get((index, name))
            word = words[index]
            seen = score >= RECOGNISABLE_SCORE or (
                read is not None and word is not None and same_word(read, word)
            )
            per_image[name] = ImageVerdict(score, read, seen)
        verdicts.append(TargetVerdict(spec.label, **per_image))
    if not ocr:
        note = "skipped (--no-ocr)"
    elif tesseract is None:
        note = "skipped: tesseract not found (Debian: apt-get install tesseract-ocr)"
    else:
        note = "used" if any(words) else "not needed (no words)"
    return Audit(tuple(verdicts), note)


def _ocr_reads(
    rendered: Rendered,
    images: Sequence[dict[str, Intensities]],
    words: Sequence[str | None],
    tesseract: str | None,
) -> dict[tuple[int, str], str]:
    """What OCR read of each word's images, all in one tesseract run."""
    if tesseract is None:
        return {}
    square = rendered.settings.geometry.square
    pages: list[Grey] = []
    owners: list[tuple[int, str]] = []
    for index, word in enumerate(words):
        if word is None:
            continue
        box = _word_box(rendered.targets[index], rendered.settings.geometry)
        for name in IMAGES:
            variants = ocr_variants(images[index][name], box, square)
            pages += variants
            owners += [(index, name)] * len(variants)
    return best_reads(pages, owners, words, tesseract)


Owner = TypeVar("Owner", bound=tuple[Any, ...])


def best_reads(
    pages: Sequence[Grey], owners: Sequence[Owner], words: Sequence[str | None], tesseract: str
) -> dict[Owner, str]:
    """Tesseract's best read of each owner's pages (an owner: a tuple whose first item is the
    index of the target whose word its pages should read), all pages read in one run."""
    grouped: dict[Owner, list[str]] = {}
    for owner, text in zip(owners, read_texts(pages, tesseract), strict=True):
        grouped.setdefault(owner, []).append(text)
    return {owner: _best_read(found, words[owner[0]] or "") for owner, found in grouped.items()}


def _verdict_text(verdict: TargetVerdict) -> str:
    if verdict.exclusive:
        return "exclusive to the afterimage"
    if verdict.leaking:
        return "LEAKS: recognisable in the " + " and the ".join(verdict.leaking)
    return "NOT SHOWN: the predicted afterimage does not show it either"


def audit_text(audit: Audit, rules_name: str) -> str:
    lines = []
    for verdict in audit.targets:
        lines.append(f"{verdict.target} ({rules_name}): {_verdict_text(verdict)}")
        for name in IMAGES:
            image: ImageVerdict = getattr(verdict, name)
            read = "-" if image.ocr is None else repr(image.ocr)
            seen = "recognisable" if image.recognisable else "not recognisable"
            lines.append(f"  {name:<11} score {image.score:.2f}  OCR {read:<14} {seen}")
    lines.append(
        f"recognisable: a score of {RECOGNISABLE_SCORE} or more, or OCR reading the word;"
        f" OCR {audit.ocr}"
    )
    return "\n".join(lines)


def score_document(score: float, ocr: str | None, recognisable: bool) -> dict[str, Any]:
    """An image's (or a view's) score, reading and verdict, as `audit --json` gives them."""
    return {"score": round(score, 4), "ocr": ocr, "recognisable": recognisable}


def verdicts_document(audit: Any, image: Callable[[Any, str], dict[str, Any]]) -> dict[str, Any]:
    """The document of `audit --json`, grey or colour: the verdict, each target's with
    `image(verdict, name)` for each of its images, the threshold and what OCR did."""
    return {
        "exclusive": audit.exclusive,
        "targets": [
            {
                "target": verdict.target,
                "exclusive": verdict.exclusive,
                "leaking": list(verdict.leaking),
                **{name: image(verdict, name) for name in IMAGES},
            }
            for verdict in audit.targets
        ],
        "threshold": RECOGNISABLE_SCORE,
        "ocr": audit.ocr,
    }


def audit_document(audit: Audit) -> dict[str, Any]:
    """The JSON of `audit --json`."""

    def image(verdict: TargetVerdict, name: str) -> dict[str, Any]:
        seen: ImageVerdict = getattr(verdict, name)
        return score_document(seen.score, seen.ocr, seen.recognisable)

    return verdicts_document(audit, image)


def audit_warnings(audit: Audit) -> tuple[str, ...]:
    """One line for each target that is not exclusive, for `render --audit`, and one for
    OCR skipped (the scores alone then decided)."""
    return verdict_warnings(audit, _verdict_text)


def verdict_warnings(audit: Any, verdict_text: Callable[[Any], str]) -> tuple[str, ...]:
    """audit_warnings for a grey or a colour audit, each verdict said by `verdict_text`."""
    warnings = tuple(
        f"{verdict.target}: {verdict_text(verdict)}"
        for verdict in audit.targets
        if not verdict.exclusive
    )
    if audit.ocr.startswith("skipped"):
        warnings += (f"OCR {audit.ocr}; the scores alone decided",)
    return warnings
