"""A sequence for scripts and notebooks: its images as numpy arrays, its audit, its outputs.

>>> import afterimage_video as av
>>> seq = av.sequence(text="hello", rules="f6", seed=1)
>>> seq.bias.shape, len(seq.triggers)
((600, 800, 3), 1)

A :class:`Sequence` holds a preset's keys (``seq.settings``) and is read by the preset
reader, so that everything the command line checks is checked, with its messages; it
renders when first asked for an image, once. Its outputs are render's: ``seq.save(...)``
writes what ``render PRESET -o ...`` writes from the preset ``seq.save("x.toml")`` writes.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from afterimage_video.api.cache import RenderCache, weight_of
from afterimage_video.api.document import DEFAULT_TITLE, parsed, preset_toml, sequence_document
from afterimage_video.api.outputs import (
    Progress,
    check_distance_use,
    contact_sheet_image,
    player_page,
    png_bytes,
    sequence_seconds,
    sequence_timeline,
    write_player,
    write_sequence,
    write_text,
    write_xr,
    xr_distance_of,
)
from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.rendering.pipeline import Rendered, RenderSettings, render
from afterimage_video.sequences.options import (
    SequenceOptions,
    display_notes,
    displayed_options,
    render_settings,
)
from afterimage_video.sequences.presets import Preset, preset_from_document

if TYPE_CHECKING:
    from afterimage_video.perception.audit import Audit
    from afterimage_video.perception.colour import ColourAudit
    from afterimage_video.perception.previews import Percepts, Seconds

# What names a sequence made in Python in messages, as a preset's file name would.
CALLED = "sequence()"
PRESET_SUFFIX = ".toml"
PLAYER_SUFFIXES = (".html", ".htm")


@dataclass(frozen=True)
class PlayerView:
    """The player page, shown inside a notebook (Jupyter calls _repr_html_)."""

    page: str
    height: int

    def _repr_html_(self) -> str:
        # srcdoc keeps the page self-contained: nothing is fetched, as when opened from disk.
        return (
            f'<iframe srcdoc="{html.escape(self.page, quote=True)}" style="width:100%;'
            f'height:{self.height}px;border:0" allow="fullscreen"></iframe>'
        )


class Sequence:
    """A bias image and one trigger image per target, timed, with what the method predicts."""

    def __init__(
        self,
        settings: Mapping[str, Any],
        base: Path | None = None,
        called: str = CALLED,
        allow_outside: bool = True,
        cache: RenderCache | None = None,
    ) -> None:
        """`settings`: a preset's keys; its file names are taken relative to `base` (the
        current folder when None), as a preset's are to its folder. `called` names the
        sequence in messages; `cache` keeps renders for other sequences to reuse."""
        self.cache = cache
        self.settings: dict[str, Any] = parsed({"title": DEFAULT_TITLE, **settings})
        self._path = (base or Path()) / called
        self._allow_outside = allow_outside
        self.preset: Preset = preset_from_document(self.settings, self._path, allow_outside)

    @cached_property
    def options(self) -> SequenceOptions:
        """The options it renders with: the preset's, shown on its display (its viewing and
        tuned rule sets), resolved by the function render uses."""
        return displayed_options(self.preset.options)

    @property
    def title(self) -> str:
        return self.preset.title

    @cached_property
    def render_settings(self) -> RenderSettings:
        return render_settings(self.options)

    @cached_property
    def rendered(self) -> Rendered:
        settings = self.render_settings
        if self.cache is None:
            return render(settings)
        weight = weight_of(settings.geometry.width, settings.geometry.height)
        found = self.cache.rendered.get(settings, lambda: render(settings), weight)
        return cast(Rendered, found)

    def replace(self, **changes: Any) -> Sequence:
        """The same sequence with some keys changed (None removes a key)."""
        settings = {**self.settings, **changes}
        kept = {key: value for key, value in settings.items() if value is not None}
        return Sequence(kept, self._path.parent, self._path.name, self._allow_outside, self.cache)

    # The images, 8-bit RGB arrays of shape (height, width, 3).
    @property
    def bias(self) -> RGB:
        return self.rendered.bias_image

    @property
    def triggers(self) -> tuple[RGB, ...]:
        return self.rendered.trigger_images

    @property
    def targets(self) -> tuple[RGB, ...]:
        """Each target as the paper's figures show it: rank r of |A| as grey (r-1)/(|A|-1);
        in colour, each channel's rank so in its own primary (the reachable colours)."""
        return self.rendered.target_images

    @property
    def colour(self) -> bool:
        """Whether the sequence is in colour (channels, text_colour, background_colour, or
        one rule set a channel: docs/colour.md)."""
        return self.render_settings.colour is not None

    @cached_property
    def percepts(self) -> Percepts:
        """The grey model's percepts, which previews and the audit share (a grey sequence's;
        in colour, previews and audit() compute theirs channel by channel)."""
        from afterimage_video.perception.previews import percepts

        if self.colour:
            message = "percepts: the grey model's; in colour, use previews and audit()"
            raise InputError(message)

        seconds, viewing = self.seconds, self.options.viewing

        def compute() -> Percepts:
            return percepts(self.rendered, seconds, viewing=viewing)

        if self.cache is None:
            return compute()
        geometry = self.render_settings.geometry
        weight = weight_of(geometry.width, geometry.height)
        found = self.cache.percepts.get((self.render_settings, seconds, viewing), compute, weight)
        return cast("Percepts", found)

    @property
    def previews(self) -> tuple[RGB, ...]:
        """The predicted afterimage at each trigger's onset (render --preview)."""
        if self.colour:
            return self._colour_previews
        return self.percepts.previews

    @cached_property
    def _colour_previews(self) -> tuple[RGB, ...]:
        from afterimage_video.perception.colour import colour_previews

        return colour_previews(self.rendered, self.seconds, viewing=self.options.viewing)

    @property
    def notes(self) -> tuple[str, ...]:
        """What render says of it: the display and its rule sets, the viewing, and the render's
        own notes (letters drawn narrow, ...)."""
        return (*display_notes(self.options), *self.rendered.notes)

    @property
    def seconds(self) -> Seconds:
        """The bias's and each trigger's seconds, at which the afterimage is predicted."""
        return sequence_seconds(self.options, len(self.triggers))

    @property
    def frame_count(self) -> int:
        """The frames of the video at its frame rate (one play)."""
        return sequence_timeline(self.options, len(self.triggers)).frame_count

    def audit(self, ocr: bool = True) -> Audit | ColourAudit:
        """Is each target seen only in the afterimage? (the `audit` command; ocr=False: the
        scores alone, without tesseract). In colour a ColourAudit: every channel, luminance
        and the two opponent chroma signals."""
        from afterimage_video.perception.audit import audit_rendered

        if self.colour:
            from afterimage_video.perception.colour import audit_colour

            return audit_colour(self.rendered, self.seconds, viewing=self.options.viewing, ocr=ocr)
        return audit_rendered(
            self.rendered,
            self.seconds,
            viewing=self.options.viewing,
            ocr=ocr,
            at_hand=self.percepts,
        )

    # Outputs, each written all or nothing, as render writes them.
    def save(
        self,
        path: str | Path,
        progress: Progress | None = None,
        xr_distance: float | str | None = None,
    ) -> tuple[str, ...]:
        """The video (.mp4, .mov, .mkv, .gif, ...; with its manifest .json), the glTF scene
        (.glb, .gltf; its quads `xr_distance` metres away, render's --xr-distance, 1 m when
        None), the player page (.html) or the preset (.toml), by the suffix; returns
        render's notes."""
        target = Path(path)
        suffix = target.suffix.lower()
        distance = None if xr_distance is None else xr_distance_of(xr_distance)
        if suffix in (PRESET_SUFFIX, *PLAYER_SUFFIXES):
            check_distance_use(suffix.removeprefix("."), distance)
        if suffix == PRESET_SUFFIX:
            write_text(target, self.preset_text(target.parent))
            return ()
        if suffix in PLAYER_SUFFIXES:
            self.player(target)
            return self.notes
        notes = write_sequence(self.render_settings, self.options, target, None, progress, distance)
        return (*display_notes(self.options), *notes)

    def save_stills(self, folder: str | Path) -> tuple[str, ...]:
        """bias.png, trigger-K.png and target-K.png into `folder` (render --stills); returns
        render's notes."""
        notes = write_sequence(self.render_settings, self.options, None, Path(folder))
        return (*display_notes(self.options), *notes)

    def player(self, path: str | Path) -> None:
        """The player page (the player command): the sequence at 1:1 device pixels."""
        write_player(Path(path), self.rendered, self.options, self.title)

    def xr(self, path: str | Path, xr_distance: float | str | None = None) -> tuple[str, ...]:
        """The WebXR page (the xr command): head-locked in a headset, its quads `xr_distance`
        metres away (--xr-distance; 1 m when None) at the visual angle of the viewing; the
        player in a plain browser. Returns render's notes."""
        distance = None if xr_distance is None else xr_distance_of(xr_distance)
        write_xr(Path(path), self.rendered, self.options, self.title, distance)
        return self.notes

    def preset_text(self, folder: Path | None = None) -> str:
        """The preset file of this sequence; its file names relative to `folder` where they
        lie in it (render then reads them as this sequence does)."""
        return preset_toml(relocated(self.settings, self._path.parent, folder or Path()))

    def contact_sheet(self) -> RGB:
        """The sheet of `render --sheet`: bias, triggers, targets and predicted afterimages."""
        return contact_sheet_image(self.rendered, self.previews)

    def show(self, height: int = 640) -> PlayerView:
        """The player page inside a notebook's output (Space or a click plays it)."""
        if self.options.loop == 0:
            raise InputError("loop = 0 (forever) is for GIF; the player plays 1..65536 times")
        return PlayerView(player_page(self.rendered, self.options, self.title), height)

    def _repr_png_(self) -> bytes:
        return png_bytes(self.contact_sheet())

    def _repr_html_(self) -> str:
        data = base64.b64encode(self._repr_png_()).decode("ascii")
        caption = html.escape(self.title)
        return (
            f'<figure><img alt="{caption}" src="data:image/png;base64,{data}"'
            f' style="max-width:100%"><figcaption>{caption}</figcaption></figure>'
        )

    def __repr__(self) -> str:
        return f"Sequence({self.settings!r})"


FILE_KEYS = ("font", "svg", "image", "grid", "symbol")


def relocated(document: Mapping[str, Any], base: Path, folder: Path) -> dict[str, Any]:
    """The document with its file names (relative to `base`) made relative to `folder`, or
    absolute where a file lies outside it."""

    def moved(name: str) -> str:
        file, _, number = name.partition("#")  # FILE.ttc#N keeps its N
        absolute = (base / file).absolute()
        try:
            shown = absolute.relative_to(folder.absolute()).as_posix()
        except ValueError:
            shown = str(absolute)
        return shown + ("#" + number if number else "")

    def entry(table: Mapping[str, Any]) -> dict[str, Any]:
        out = dict(table)
        for key in FILE_KEYS:
            if isinstance(out.get(key), str) and (key != "symbol" or "pattern" in out):
                out[key] = moved(out[key])
            elif isinstance(out.get(key), Mapping):
                out[key] = entry(out[key])
        return out

    out = dict(document)
    if isinstance(out.get("targets"), list):
        out["targets"] = [entry(t) if isinstance(t, Mapping) else t for t in out["targets"]]
    for key in ("rules", "display"):
        value = out.get(key)
        if isinstance(value, str) and value.lower().endswith(PRESET_SUFFIX):
            out[key] = moved(value)
    return out


def sequence(**settings: Any) -> Sequence:
    """A sequence from a preset's keys as keyword arguments, e.g.
    sequence(text="hello", rules="f6", seed=1). Targets: text=, svg=, image=, grid=,
    pattern= (a value or a list; each one target) or targets=[{...}] as a preset's tables;
    font= and letter_height= for the words; the other preset keys as they are."""
    return Sequence(sequence_document(settings))


def load_sequence(path: str | Path, allow_outside: bool = False) -> Sequence:
    """The sequence of a preset file (or a packaged preset's name), as render reads it."""
    from afterimage_video.sequences.catalogue import find_preset, read_document

    found = find_preset(str(path))
    return Sequence(read_document(found), found.parent, found.name, allow_outside)
