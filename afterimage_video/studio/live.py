"""What the studio's page shows for its settings: every image, the audit, the rule set's
diagram (in colour each channel's), or the command line's message for what is wrong and the
input it is about.

An update renders through :class:`afterimage_video.api.sequence.Sequence` with a
shared :class:`~afterimage_video.api.cache.RenderCache`: a change that leaves the
render settings as they were (the timing, the title) renders no image, and an image
that comes out the same as before keeps its address (its content's hash), which the
browser has already loaded. Images are PNGs compressed lightly (a third of the time of
the stills' compression; the pixels are the same).
"""

from __future__ import annotations

import base64
import hashlib
import json
import re
import threading
import time
from collections.abc import Collection, Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from PIL import Image

from afterimage_video.api.cache import Kept, RenderCache
from afterimage_video.api.sequence import Sequence
from afterimage_video.arrays import RGB
from afterimage_video.errors import AfterimageError, InputError
from afterimage_video.studio.png import png_bytes
from afterimage_video.studio.workspace import FILES, Workspace

if TYPE_CHECKING:
    from afterimage_video.perception.audit import Audit
    from afterimage_video.perception.colour import ColourAudit
    from afterimage_video.rules.colour import ChannelRules
    from afterimage_video.rules.ruleset import RuleSet

CALLED = "studio"
# A file name the studio made: files/STEM-HASH.SUFFIX, a font's #N after it.
_STORED = re.compile(rf"{FILES}/[A-Za-z0-9_-]+-[0-9a-f]{{12}}\.[a-z0-9]+(#[0-9]{{1,4}})?")
_TARGET = re.compile(r"targets\[(\d+)\]")
_KEY = re.compile(r"key '(\w+)'")
_FILE_KEYS = ("font", "svg", "image", "grid", "symbol")
IMAGES_KEPT = 64
DISPLAY_WIDTH = 1920  # wider images are shown shrunk (studio_png)


@dataclass(frozen=True)
class Problem:
    """A message for the user and the input it is about: a preset key, target-K or general."""

    message: str
    field: str


def shown_scale(width: int) -> int:
    """By how much the page's images are shrunk: 1 up to DISPLAY_WIDTH px wide, else the
    least whole factor that brings them to it (the page shows them smaller still)."""
    return -(-width // DISPLAY_WIDTH)


def studio_png(image: RGB) -> bytes:
    """The image as the page shows it: a PNG, made quickly (studio/png.py); an image wider
    than DISPLAY_WIDTH shrunk by a whole factor (box means), a quarter of the bytes at 4K.
    Play and the exports show and write every pixel."""
    scale = shown_scale(image.shape[1])
    if scale > 1:
        image = np.asarray(Image.fromarray(image, mode="RGB").reduce(scale))
    return png_bytes(image)


def _file_names(settings: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(field, name) for every file a studio's settings name."""
    found: list[tuple[str, str]] = []
    targets = settings.get("targets")
    for index, entry in enumerate(targets if isinstance(targets, list) else [], 1):
        tables = [entry] if isinstance(entry, Mapping) else []
        if isinstance(entry, Mapping) and isinstance(entry.get("symbol"), Mapping):
            tables.append(entry["symbol"])
        for table in tables:
            for key in _FILE_KEYS:
                value = table.get(key)
                if isinstance(value, str) and (key != "symbol" or "pattern" in table):
                    found.append((f"target-{index}", value))
    for key in ("rules", "display"):  # f1..f6 and the shipped profiles go by their names
        value = settings.get(key)
        if isinstance(value, str) and ("/" in value or value.lower().endswith(".toml")):
            found.append((key, value))
    return found


def check_names(settings: Mapping[str, Any]) -> None:
    """Every file the settings name is one the studio stored (the page never names a path
    of its own choosing)."""
    for field, name in _file_names(settings):
        if not _STORED.fullmatch(name):
            message = f"{name!r}: name a file uploaded to the studio ({FILES}/...)"
            raise FieldError(message, field)


class FieldError(InputError):
    """A problem with one input of the page, named by its field."""

    def __init__(self, message: str, field: str) -> None:
        super().__init__(message)
        self.field = field


def problem_of(error: AfterimageError, settings: Mapping[str, Any], path: Path) -> Problem:
    """The message as the command line says it (without the studio's own path) and the input
    it is about: a target named by its table or its label, else the key it names."""
    message = str(error).replace(f"{path}: ", "").replace(str(path), CALLED)
    if isinstance(error, FieldError):
        return Problem(message, error.field)
    found = _TARGET.search(message)
    if found is not None:
        return Problem(message, f"target-{found.group(1)}")
    targets = settings.get("targets")
    for index, entry in enumerate(targets if isinstance(targets, list) else [], 1):
        word = entry.get("text") if isinstance(entry, Mapping) else None
        if isinstance(word, str) and f"text {word!r}" in message:
            return Problem(message, f"target-{index}")
    key = _KEY.search(message)
    if key is not None:
        return Problem(message, key.group(1))
    return Problem(message, "general")


def audit_json(audit: Audit | ColourAudit) -> dict[str, Any]:
    """`audit --json`'s document, grey or colour (a colour image's score and reading are its
    strongest view's, named by "view")."""
    from afterimage_video.perception.predicted import audit_outputs

    document: dict[str, Any] = audit_outputs(audit, "")["document"]
    return document


def channel_groups(colour: ChannelRules) -> list[tuple[RuleSet, str]]:
    """Each distinct rule set of a colour rule set, first channel first, with the names of
    the channels that have it: [(f6, "red and blue"), (f2, "green")]."""
    channels: dict[RuleSet, list[str]] = {}
    for rules, name in zip(colour.rules, colour.channel_names, strict=True):
        channels.setdefault(rules, []).append(name)
    return [(rules, _joined(names)) for rules, names in channels.items()]


def _joined(names: list[str]) -> str:
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def digest_of(url: str) -> str:
    return url.removeprefix("/img/").removesuffix(".png")


def _fingerprint(settings: Mapping[str, Any]) -> str:
    return json.dumps(settings, sort_keys=True, default=str)


class Live:
    """The page's view of a sequence, kept between updates."""

    def __init__(self, space: Workspace, cache: RenderCache | None = None) -> None:
        self.space = space
        self.cache = cache or RenderCache()
        self.pngs: Kept[bytes] = Kept(IMAGES_KEPT)
        self.by_digest: dict[str, bytes] = {}
        self.latest = ""  # the settings of the latest update, as _fingerprint gives them
        self.pool = ThreadPoolExecutor(2, thread_name_prefix="studio-png")
        self._lock = threading.Lock()  # by_digest is shared by the pool's threads

    @property
    def path(self) -> Path:
        return self.space.out / CALLED

    def sequence(self, settings: Mapping[str, Any]) -> Sequence:
        """The sequence of the page's settings, its files named as the studio stored them."""
        check_names(settings)
        return Sequence(settings, self.space.out, CALLED, allow_outside=False, cache=self.cache)

    def image_url(self, image: RGB, key: object) -> str:
        """The address of an image: its PNG's hash, the PNG kept to be fetched."""
        return self.address(self.pngs.get(key, lambda: studio_png(image)))

    def address(self, png: bytes) -> str:
        digest = hashlib.sha256(png).hexdigest()[:24]
        with self._lock:
            if digest not in self.by_digest:
                if len(self.by_digest) >= IMAGES_KEPT * 4:  # the page has the older ones
                    self.by_digest.pop(next(iter(self.by_digest)))
                self.by_digest[digest] = png
        return f"/img/{digest}.png"

    def diagram_url(self, rules: RuleSet) -> str:
        from afterimage_video.rules.diagrams import diagram, scene_png

        drawn = self.pngs.get(
            ("diagram", rules), lambda: studio_png(scene_png(diagram(rules), 1.0))
        )
        return self.address(drawn)

    def diagrams(self, seq: Sequence) -> list[dict[str, str]]:
        """The rule sets' diagrams: in grey the one; in colour one a distinct rule set,
        captioned by the channels that have it ("red and blue")."""
        colour = seq.render_settings.colour
        if colour is None:
            return [{"url": self.diagram_url(seq.render_settings.rules), "caption": ""}]
        return [
            {"url": self.diagram_url(rules), "caption": caption}
            for rules, caption in channel_groups(colour)
        ]

    def images(self, seq: Sequence) -> dict[str, Future[str]]:
        """Every image's address, to come. The PNGs are compressed in a pool of two threads
        (zlib lets go of Python's lock): the bias, triggers and targets while the percepts
        are computed here, the previews while the audit is: on two cores that halves an
        update."""
        key = seq.render_settings
        named = {"bias": seq.bias}
        named |= {f"trigger-{k}": image for k, image in enumerate(seq.triggers, 1)}
        urls = {
            name: self.pool.submit(self.image_url, image, (key, name))
            for name, image in named.items()
        }
        # A target's image does not depend on the seed: a new seed leaves it as it was. In
        # colour it is drawn in the target colours, each channel's level its rule set's.
        drawn = (key.targets, key.rules, key.geometry, key.colour, key.target_colours)
        for k, image in enumerate(seq.targets, 1):
            urls[f"target-{k}"] = self.pool.submit(self.image_url, image, (drawn, f"target-{k}"))
        seen = (key, seq.seconds, seq.options.viewing)  # what the percepts depend on
        for k, image in enumerate(seq.previews, 1):
            urls[f"preview-{k}"] = self.pool.submit(self.image_url, image, (*seen, f"preview-{k}"))
        return urls

    def inline(self, urls: Mapping[str, str], have: Collection[str]) -> dict[str, str]:
        """The images the page does not have yet, as data URIs: they come with the update
        itself, not in a request each (on a busy machine every request waits its turn)."""
        with self._lock:
            pngs = {name: self.by_digest.get(digest_of(url)) for name, url in urls.items()}
        return {
            name: "data:image/png;base64," + base64.b64encode(png).decode("ascii")
            for name, png in pngs.items()
            if png is not None and urls[name] not in have
        }

    def update(self, settings: Mapping[str, Any], have: Collection[str] = ()) -> dict[str, Any]:
        """The page's next view: images (those it does not `have` inline too), audit (scores;
        OCR follows) and notes, or the problem."""
        self.latest = _fingerprint(settings)
        started, cpu = time.perf_counter(), time.process_time()
        try:
            seq = self.sequence(settings)
            coming = self.images(seq)
            audit = audit_json(seq.audit(ocr=False)) | {"ocr": "reading (tesseract)..."}
            images = {name: future.result() for name, future in coming.items()}
        except AfterimageError as error:
            problem = problem_of(error, settings, self.path)
            return {"ok": False, "error": {"message": problem.message, "field": problem.field}}
        return {
            "ok": True,
            "images": images,
            "inline": self.inline(images, have),
            "diagrams": self.diagrams(seq),
            "audit": audit,
            "notes": list(seq.notes),
            "frames": seq.frame_count,
            "rules": seq.render_settings.rules.name,
            "size": [seq.bias.shape[1], seq.bias.shape[0]],
            "shown_scale": shown_scale(seq.bias.shape[1]),
            "server_ms": round(1000 * (time.perf_counter() - started), 1),
            # The processor time it took (all threads): what a busy machine does not stretch.
            "server_cpu_ms": round(1000 * (time.process_time() - cpu), 1),
        }

    def audit(self, settings: Mapping[str, Any]) -> dict[str, Any]:
        """The audit with OCR (tesseract reads each image: slower, so asked for after)."""
        if _fingerprint(settings) != self.latest:  # the page has moved on: spare the cores
            return {"ok": True, "stale": True}
        try:
            return {"ok": True, "audit": audit_json(self.sequence(settings).audit())}
        except AfterimageError as error:
            problem = problem_of(error, settings, self.path)
            return {"ok": False, "error": {"message": problem.message, "field": problem.field}}

    def player_page(self, settings: Mapping[str, Any]) -> str:
        """The player page of the settings, as `player PRESET` writes it."""
        seq = self.sequence(settings)
        return seq.show().page
