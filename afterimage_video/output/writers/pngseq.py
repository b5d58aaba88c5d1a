"""A numbered PNG sequence (frames/frame-%06d.png) that editors import as a clip.

Every distinct image is written once; every other frame that shows it is a
hard link to that file, so the disk use and the time follow the distinct
images, not the duration. Where the file system has no hard links (or an
inode has as many as it can take), the frame is a copy instead. File number
N is the manifest's frame N, counted from 0.

The sequence has a folder of its own: it is written into a hidden folder
beside it and moved into place only when complete, after the run's other
outputs; an earlier sequence there (only its frames) is replaced whole, so a
failed run leaves the earlier one as it was.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError, OutputError
from afterimage_video.output.export.atomic import Writer, write_all
from afterimage_video.output.export.formats import FRAME_NUMBER
from afterimage_video.output.timing.timeline import Timeline

NO_LINKS = {errno.EPERM, errno.EXDEV, errno.EMLINK, errno.ENOTSUP, errno.EOPNOTSUPP}


def frame_name(pattern: Path, number: int) -> str:
    """'frame-%06d.png', 12 -> 'frame-000012.png'."""
    return FRAME_NUMBER.sub(lambda match: f"{number:0{match.group(1) or 1}d}", pattern.name)


def sequence_folder(pattern: Path) -> Path:
    """The folder the frames go in; it must be named, so that it holds the frames alone."""
    folder = pattern.parent
    if folder in (Path(), Path(".")) or not pattern.parent.name:
        message = (
            f"{pattern}: a PNG sequence needs a folder of its own; give -o FOLDER/{pattern.name}"
        )
        raise InputError(message)
    return folder


def manifest_of(pattern: Path) -> Path:
    """frames/frame-%06d.png -> frames.json, beside the folder."""
    return sequence_folder(pattern).with_suffix(".json")


def is_frame(pattern: Path, name: str) -> bool:
    """Whether `name` is one of the pattern's frames (any number of digits)."""
    field = FRAME_NUMBER.search(pattern.name)
    if field is None:
        return False
    prefix, suffix = pattern.name[: field.start()], pattern.name[field.end() :]
    number = name[len(prefix) : len(name) - len(suffix)] if len(name) > len(prefix + suffix) else ""
    return name.startswith(prefix) and name.endswith(suffix) and number.isdigit()


def check_folder(pattern: Path) -> None:
    """Refuse a folder that holds anything but an earlier sequence of the same pattern."""
    folder = sequence_folder(pattern)
    if folder.exists() and not folder.is_dir():
        message = f"{folder}: is a file; a PNG sequence needs a folder"
        raise InputError(message)
    if folder.is_dir():
        others = sorted(p.name for p in folder.iterdir() if not is_frame(pattern, p.name))
        if others:
            message = (
                f"{folder}: holds {others[0]!r}, which is no frame of {pattern.name};"
                " a PNG sequence replaces its folder whole: give an empty or new folder"
            )
            raise InputError(message)


@dataclass(frozen=True)
class Staged:
    """A sequence written into its hidden folder, waiting to be moved into place."""

    pattern: Path
    staging: Path
    frames: int

    def commit(self) -> None:
        folder = sequence_folder(self.pattern)
        old = folder.with_name(f".{folder.name}.old-{os.getpid()}")
        if folder.exists():
            os.replace(folder, old)
        os.replace(self.staging, folder)
        shutil.rmtree(old, ignore_errors=True)

    def discard(self) -> None:
        shutil.rmtree(self.staging, ignore_errors=True)


def _link_or_copy(source: Path, target: Path) -> bool:
    """Link `target` to `source`; copy where no link can be made. True if linked."""
    try:
        os.link(source, target)
    except OSError as error:
        if error.errno not in NO_LINKS:
            raise
        shutil.copyfile(source, target)
        return False
    return True


def stage(pattern: Path, images: Mapping[str, RGB], timeline: Timeline) -> Staged:
    """Write every frame into a hidden folder beside the sequence's; distinct images once."""
    from PIL import Image  # only here: a render to any other format loads no Pillow

    folder = sequence_folder(pattern)
    check_folder(pattern)
    folder.parent.mkdir(parents=True, exist_ok=True)
    staging = folder.with_name(f".{folder.name}.partial-{os.getpid()}")
    shutil.rmtree(staging, ignore_errors=True)
    try:
        staging.mkdir()
        sources: dict[str, Path] = {}
        for segment in timeline.segments:
            for number in range(segment.first_frame, segment.first_frame + segment.frame_count):
                target = staging / frame_name(pattern, number)
                source = sources.get(segment.image)
                if source is None:
                    Image.fromarray(images[segment.image], "RGB").save(target, format="PNG")
                    sources[segment.image] = target
                elif not _link_or_copy(source, target):
                    sources[segment.image] = target  # a copy: later frames link to it
    except OSError as error:
        shutil.rmtree(staging, ignore_errors=True)
        message = f"{folder}: cannot write the PNG sequence: {error.strerror or error}"
        raise OutputError(message) from None
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return Staged(pattern, staging, timeline.frame_count)


def discard_quietly(staged: Staged | None) -> None:
    if staged is not None:
        with contextlib.suppress(OSError):
            staged.discard()


def write_staged(outputs: Mapping[Path, Writer], staged: Staged | None) -> None:
    """The run's other outputs all or nothing, then the staged sequence moved into place."""
    try:
        write_all(outputs)
    except BaseException:
        discard_quietly(staged)
        raise
    if staged is not None:
        try:
            staged.commit()
        except OSError as error:
            discard_quietly(staged)
            folder = sequence_folder(staged.pattern)
            message = f"{folder}: cannot move the PNG sequence into place: {error.strerror}"
            raise OutputError(message) from None
