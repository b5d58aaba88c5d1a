"""Reading words back with tesseract OCR: many images, one tesseract run.

Tesseract is a program, not a library here (Debian's `tesseract-ocr`); where it
is missing the audit says that OCR was skipped. Its model loads once per run,
so all images go into one run through a list file, one page each; the pages'
texts come back separated by form feeds.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

from PIL import Image

from afterimage_video.arrays import Grey

# One line of text (--psm 7): a word across the grid, as the paper's stimuli are.
PAGE_SEGMENTATION = "7"


def tesseract_path() -> str | None:
    return shutil.which("tesseract")


def read_texts(images: Sequence[Grey], tesseract: str) -> tuple[str, ...]:
    """The text tesseract reads in each 8-bit grey image, stripped ("" where none)."""
    if not images:
        return ()
    with tempfile.TemporaryDirectory(prefix="afterimage-ocr-") as folder:
        paths = []
        for index, image in enumerate(images):
            path = Path(folder) / f"page-{index}.png"
            Image.fromarray(image, mode="L").save(path)
            paths.append(str(path))
        listing = Path(folder) / "pages.txt"
        listing.write_text("\n".join(paths) + "\n", encoding="utf-8")
        command = [tesseract, str(listing), "stdout", "--psm", PAGE_SEGMENTATION]
        # One thread: the machine's cores belong to the renders running beside it.
        environment = {**os.environ, "OMP_THREAD_LIMIT": "1"}
        result = subprocess.run(command, capture_output=True, text=True, env=environment)
    if result.returncode != 0:
        return ("",) * len(images)
    pages = [page.strip() for page in result.stdout.split("\f")]
    return tuple((pages + [""] * len(images))[: len(images)])


def same_word(read: str, word: str) -> bool:
    """Whether OCR read the word: its letters and digits, case aside."""

    def letters(text: str) -> str:
        return "".join(char for char in text if char.isalnum()).casefold()

    return bool(letters(word)) and letters(read) == letters(word)
