"""The output end of the pipeline: rendered images -> timeline -> video, manifest and stills.

:func:`export` renders, lays the images out on a timeline and hands every
output to :func:`afterimage_video.output.export.atomic.write_all`, so a run writes all of
them or none. The format follows the output's suffix: ``.mp4``, ``.mov``,
``.mkv``, ``.gif``, a numbered PNG sequence, ``.glb`` or ``.gltf`` for a 3D scene
(:mod:`afterimage_video.output.scene`), or ``.json`` for the manifest alone (see
:mod:`afterimage_video.output.export.formats`).

The writers know nothing of grids; this module does, and tells them, as
masks, which pixels are cell centres (whose greys the MP4 keeps within 2/255
and the GIF exactly) and which the crosshair covers.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from afterimage_video.arrays import RGB, Mask
from afterimage_video.errors import InputError, InternalError, OutputError, reworded
from afterimage_video.grid import Geometry
from afterimage_video.output.export.atomic import Writer, check_distinct
from afterimage_video.output.export.clash import Input, Written, refuse_clashes
from afterimage_video.output.export.formats import (
    PNG_SEQUENCE,
    SCENE_FORMATS,
    format_of,
    known_formats,
    size_problem,
)
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.export.request import VideoRequest
from afterimage_video.output.timing.shown import sequence_images
from afterimage_video.output.timing.timeline import Planned, Timeline, Timing, plan
from afterimage_video.output.writers.manifest import json_writer, manifest_path, sequence_manifest
from afterimage_video.output.writers.pngseq import (
    Staged,
    is_frame,
    manifest_of,
    sequence_folder,
    write_staged,
)
from afterimage_video.rendering.images import Crosshair, crosshair_pixels
from afterimage_video.rendering.pipeline import Rendered, RenderSettings, render
from afterimage_video.shapes.target import PatternTarget, TargetSpec, TextTarget, target_files

if TYPE_CHECKING:
    from afterimage_video.output.writers.mp4 import Mp4Video


def _checked_timecode(timecode: str | None, fps: Fraction) -> str | None:
    if timecode is None:
        return None
    from afterimage_video.output.timing.timecode import checked_timecode  # a film's clip only

    return checked_timecode(timecode, fps)


def output_format(output: Path) -> str:
    fmt = format_of(output)
    if fmt is None:
        message = f"{output}: unknown output type {output.suffix!r}; use {known_formats()}"
        raise InputError(message)
    return fmt


def output_manifest(output: Path) -> Path:
    """OUT.mp4 -> OUT.json; frames/frame-%06d.png -> frames.json."""
    return manifest_of(output) if format_of(output) == PNG_SEQUENCE else manifest_path(output)


def _mp4_plays(loop: int | None) -> int:
    if loop == 0:
        message = "an MP4 cannot loop forever by itself: give --loop N to repeat it N times"
        raise InputError(message)
    return 1 if loop is None else loop


def cell_centre_mask(geometry: Geometry) -> Mask:
    """True at the centre pixel of every cell, cut or not, that lies in the image.

    With m >= n the blur leaves that pixel at the cell's own grey (Section 2.2),
    the grey the method depends on; the writers keep it.
    """
    m = geometry.square
    x0, y0 = geometry.origin
    xs = np.arange(geometry.columns) * m + x0 + m // 2
    ys = np.arange(geometry.rows) * m + y0 + m // 2
    mask = np.zeros((geometry.height, geometry.width), dtype=bool)
    inside_x = xs[(xs >= 0) & (xs < geometry.width)]
    inside_y = ys[(ys >= 0) & (ys < geometry.height)]
    mask[np.ix_(inside_y, inside_x)] = True
    return mask


def crosshair_mask(geometry: Geometry, crosshair: Crosshair) -> Mask:
    """True where the crosshair is drawn."""
    return crosshair_pixels(geometry.height, geometry.width, crosshair)


def _outputs_named(
    request: VideoRequest, rendered: Rendered, fmt: str | None
) -> list[tuple[str, Path]]:
    """Every file the request writes, with what it is, to find two that clash."""
    named: list[tuple[str, Path]] = []
    if request.stills is not None:
        named += [(f"still {name}", request.stills / name) for name in rendered.stills()]
    if request.sheet is not None:
        named.append(("sheet", request.sheet))
    if request.preview is not None:
        from afterimage_video.output.writers.previews import preview_name

        count = len(rendered.trigger_images)
        named += [("preview", request.preview / preview_name(k)) for k in range(1, count + 1)]
    if request.preview_video is not None:
        named.append(("preview video", request.preview_video))
    if request.output is not None:
        if fmt != "json":
            named.append((f"{fmt} video", request.output))
        named.append(("manifest", output_manifest(request.output)))
    return named


_FILE_KINDS = {"font": "font", "svg": "SVG drawing", "image": "image", "grid": "ASCII grid"}


def target_inputs(targets: tuple[TargetSpec, ...]) -> list[Input]:
    """The files the targets are read from: their drawings, bitmaps, grids and fonts, and
    the grid font with its table of cells for a word that names no font."""
    inputs: list[Input] = []
    for spec in targets:
        for key, path in target_files(spec):
            kind = _FILE_KINDS[key.removeprefix("symbol ")]
            role = f"the {kind}" + (" of the pattern's symbol" if key.startswith("symbol") else "")
            if kind == "font":
                from afterimage_video.shapes.text.fontfile import split_reference  # FILE.ttc#N

                path = split_reference(path)[0]
            inputs.append((role, path))
    symbols = [spec.symbol for spec in targets if isinstance(spec, PatternTarget)]
    texts = [spec for spec in (*targets, *symbols) if isinstance(spec, TextTarget)]
    if any(spec.font is None for spec in texts):
        from afterimage_video.shapes.text.cellface import table_path
        from afterimage_video.shapes.text.text import grid_font_path

        font = grid_font_path()
        inputs += [("the grid font", font), ("the grid font's table of cells", table_path(font))]
    return inputs


def sequence_inputs(settings: RenderSettings, request: VideoRequest) -> list[Input]:
    """Every file a render of `settings` for `request` reads."""
    inputs = [*target_inputs(settings.targets), *request.inputs]
    card = request.exhibition.card
    if card is not None and card.lower().endswith(".png"):
        inputs.append(("the --card picture", Path(card)))
    return inputs


def written_outputs(request: VideoRequest, triggers: int, fmt: str | None) -> list[Written]:
    """Every output the request writes, or removes (stale stills), known before rendering."""
    written: list[Written] = []
    if request.stills is not None:
        from afterimage_video.output.writers.stills import NUMBERED_STILL

        def still(name: str) -> bool:
            return name == "bias.png" or NUMBERED_STILL.fullmatch(name) is not None

        written.append(Written("--stills", request.stills, still))
    if request.sheet is not None:
        written.append(Written("--sheet", request.sheet))
    if request.preview is not None:
        from afterimage_video.output.writers.previews import preview_name

        names = {preview_name(k) for k in range(1, triggers + 1)}
        written.append(Written("--preview", request.preview, names.__contains__))
    if request.preview_video is not None:
        written.append(Written("--preview-video", request.preview_video))
    output = request.output
    if output is not None:
        if fmt == PNG_SEQUENCE:
            frames = sequence_folder(output)
            written.append(Written("-o", frames, lambda name: is_frame(output, name)))
        elif fmt != "json":
            written.append(Written("-o", output))
        manifest = output_manifest(output)
        called = None if fmt == "json" else f"-o {output}'s manifest {manifest}"
        written.append(Written("-o", manifest, called=called))
    return written


@dataclass(frozen=True)
class _Sequence:
    """The sequence in the output's format: its writer (None for the manifest alone), the
    notes and the keys the format adds to the manifest."""

    writer: Writer | None
    notes: tuple[str, ...]
    manifest: dict[str, Any]
    staged: Staged | None = None  # a PNG sequence, written beside its folder already


def _gif_sequence(
    images: Mapping[str, RGB], timeline: Timeline, settings: RenderSettings, loop: int
) -> _Sequence:
    from afterimage_video.output.writers.gif import fit_images, gif_plan, gif_writer, merge_note

    gif = gif_plan(timeline, loop)
    geometry, crosshair = settings.geometry, settings.crosshair
    exact = cell_centre_mask(geometry) | crosshair_mask(geometry, crosshair)
    if settings.colour is None:
        fitted, merges = fit_images(images, exact)
    else:  # a colour blur holds tens of thousands of colours: fitted all at once
        from afterimage_video.output.writers.gifcolour import fit_colour_images

        fitted, merges = fit_colour_images(images, exact)
    notes = (*gif.notes, *(merge_note(name, merge) for name, merge in merges.items()))
    merged = {name: merge.manifest_entry() for name, merge in merges.items()}
    return _Sequence(gif_writer(fitted, gif), notes, {"loop": loop, "palette_merges": merged})


def _mp4_sequence(
    output: Path,
    images: Mapping[str, RGB],
    timeline: Timeline,
    settings: RenderSettings,
    timing: Timing,
    options: Mp4Options,
) -> _Sequence:
    # Only here: a GIF's or a film's run has no need of the MP4 writer and its H.264 code.
    from afterimage_video.output.writers.mp4 import mp4_writer

    video = _encoded(output, images, timeline, options, _probes(settings))
    manifest: dict[str, Any] = {"plays": timing.plays, "profile": options.profile}
    # The exact profile is lossless (qp 0): a crf there would claim a quality it has not.
    if options.profile != "exact":
        manifest |= {"crf": options.crf, "crf_used": video.crfs}
    return _Sequence(mp4_writer(video), video.notes(), manifest)


def _probes(settings: RenderSettings) -> Mask:
    """The pixels whose greys must survive lossy coding: the cells' centres, not the
    crosshair's."""
    geometry, crosshair = settings.geometry, settings.crosshair
    return cell_centre_mask(geometry) & ~crosshair_mask(geometry, crosshair)


def _sequence(
    settings: RenderSettings,
    request: VideoRequest,
    output: Path,
    rendered: Rendered,
    timing: Timing,
    timeline: Timeline,
) -> _Sequence:
    """The timed sequence in the format `output` names."""
    fmt = output_format(output)
    images = sequence_images(rendered, timeline.images, request.exhibition)
    if fmt == "gif":
        loop = 0 if request.loop is None else request.loop
        return _gif_sequence(images, timeline, settings, loop)
    if fmt in SCENE_FORMATS:
        from afterimage_video.output.scene.writer import scene_sequence

        scene = scene_sequence(fmt, images, timeline, request.viewing, request.xr_distance)
        return _Sequence(scene.writer, scene.notes, {"plays": timing.plays, **scene.manifest})
    if fmt == "mp4" and request.profile != "hevc":
        mp4 = replace(request.mp4, timecode=_checked_timecode(request.timecode, timeline.fps))
        sequence = _mp4_sequence(output, images, timeline, settings, timing, mp4)
        timecode = {} if mp4.timecode is None else {"timecode": mp4.timecode}
        return replace(sequence, manifest=sequence.manifest | timecode)
    # Only here: the film formats' codecs and containers are no part of an MP4 or a GIF.
    from afterimage_video.output.export.delivery import DELIVERY_FORMATS, delivery_sequence

    if fmt in DELIVERY_FORMATS or fmt == "mp4":
        delivered = delivery_sequence(output, fmt, images, timeline, request, _probes(settings))
        keys = {"plays": timing.plays, **delivered.manifest}
        return _Sequence(delivered.writer, delivered.notes, keys, delivered.staged)
    return _Sequence(None, (), {"plays": timing.plays})


def _check_request(request: VideoRequest, geometry: Geometry) -> str | None:
    """The output's format, after the checks that need no rendering (the size among them:
    one its codec cannot take is refused here, before any work); None with no output."""
    wanted = (request.output, request.stills, request.sheet, request.preview, request.preview_video)
    if all(path is None for path in wanted):
        message = "nothing to write: give -o OUT and/or --stills DIR (or --sheet SHEET.png)"
        raise InputError(message)
    fmt = None if request.output is None else output_format(request.output)
    if fmt is not None:
        profile = request.profile or (request.mp4.profile if fmt == "mp4" else None)
        problem = size_problem(fmt, profile, geometry.width, geometry.height)
        if problem is not None:
            raise InputError(problem)
    if request.xr_distance is not None:
        from afterimage_video.output.scene.writer import check_distance_use

        check_distance_use(fmt, request.xr_distance)
    if request.sheet is not None:
        from afterimage_video.output.pictures.sheets import check_sheet_path

        check_sheet_path(request.sheet)
    if request.preview_video is not None:
        from afterimage_video.output.writers.previews import check_preview_video

        check_preview_video(request.preview_video, (geometry.width, geometry.height))
    return fmt


def _preview_outputs(
    request: VideoRequest, rendered: Rendered, planned: Planned
) -> dict[Path, Writer]:
    """preview-K.png and the preview video, where asked for: the video is one play of the
    sequence as the viewer is predicted to see it, card and rest included, frame for frame
    with the video's first play."""
    if request.preview is None and request.preview_video is None:
        return {}
    from afterimage_video.output.writers.previews import (
        first_play,
        on_screen,
        preview_video_writer,
        preview_writers,
        timeline_seconds,
    )
    from afterimage_video.perception.predicted import predicted_previews, predicted_seen

    outputs: dict[Path, Writer] = {}
    timeline = planned.timeline
    if request.preview is not None:
        images = predicted_previews(rendered, timeline_seconds(timeline), viewing=request.viewing)
        outputs.update(preview_writers(request.preview, images))
    if request.preview_video is not None:
        geometry = rendered.settings.geometry
        shown = sequence_images(rendered, timeline.images, request.exhibition)
        screens = on_screen(first_play(timeline, planned.plays), shown)

        def frames() -> Iterator[RGB]:
            return predicted_seen(rendered, screens, float(timeline.fps), viewing=request.viewing)

        size = (geometry.width, geometry.height)
        outputs[request.preview_video] = preview_video_writer(frames, size, timeline.fps)
    return outputs


def _check_h264(request: VideoRequest, fmt: str | None, geometry: Geometry, fps: Fraction) -> None:
    """Refuse, before any work, an H.264 video (the output, the preview video) at a size and
    rate that H.264 is not written at (see h264_level.h264_problem)."""
    h264 = fmt == "mp4" and request.profile != "hevc"
    if not h264 and request.preview_video is None:
        return
    from afterimage_video.output.codec.h264_level import h264_limit, h264_problem

    problem = h264_problem(geometry.width, geometry.height, fps)
    if problem is not None and h264:
        raise InputError(problem)
    limit = h264_limit(geometry.width, geometry.height, fps)
    if limit is not None:
        message = (
            f"--preview-video {request.preview_video}: the preview video is H.264; {limit};"
            " leave out --preview-video, or give a lower --fps or smaller --size"
        )
        raise InputError(message)


def export(settings: RenderSettings, request: VideoRequest) -> tuple[str, ...]:
    """Render and write everything asked for; returns notes for the user.

    The notes tell of letters drawn narrow, durations rounded, colours merged.

    Everything that can fail before writing is done first: checks, rendering
    and encoding (into memory). Only then are folders made and files written.
    """
    fmt = _check_request(request, settings.geometry)
    triggers = len(settings.targets)
    refuse_clashes(written_outputs(request, triggers, fmt), sequence_inputs(settings, request))
    timing = request.timing
    if fmt not in (None, "gif"):
        timing = replace(timing, plays=_mp4_plays(request.loop))
    if fmt is not None and (fmt in ("mov", "mkv") or request.profile == "hevc"):
        from afterimage_video.output.export.delivery import preflight  # only for them

        preflight(fmt, request.profile, settings.geometry.width, settings.geometry.height)
    _check_h264(request, fmt, settings.geometry, timing.fps)
    tell = request.progress or (lambda stage: None)
    tell("drawing the images")
    rendered = render(settings)
    check_distinct(_outputs_named(request, rendered, fmt))
    planned = plan(timing, len(rendered.trigger_images))
    timing = replace(timing, plays=planned.plays)  # a --duration's whole plays
    notes = [*rendered.notes, *planned.notes]
    outputs: dict[Path, Writer] = {}
    if request.stills is not None:
        from afterimage_video.output.writers.stills import still_writers

        outputs.update(still_writers(request.stills, rendered.stills()))
    if request.sheet is not None:
        from afterimage_video.output.pictures.sheets import sheet_writer
        from afterimage_video.output.writers.previews import timeline_seconds
        from afterimage_video.perception.predicted import predicted_previews

        seconds = timeline_seconds(planned.timeline)
        predicted = predicted_previews(rendered, seconds, viewing=request.viewing)
        outputs[request.sheet] = sheet_writer(rendered, request.sheet_crop, predicted)
    outputs.update(_preview_outputs(request, rendered, planned))
    if request.output is not None:
        tell(f"encoding {request.output.name}")
        sequence = _sequence(settings, request, request.output, rendered, timing, planned.timeline)
        notes.extend(sequence.notes)
        if sequence.writer is not None:
            outputs[request.output] = sequence.writer
        extra = {"order": timing.order, "format": fmt, **sequence.manifest, **request.extra}
        document = sequence_manifest(rendered, planned.timeline, extra)
        outputs[output_manifest(request.output)] = json_writer(document)
    tell("writing the files")
    write_staged(outputs, sequence.staged if request.output is not None else None)
    if request.stills is not None:
        from afterimage_video.output.writers.stills import remove_stale_stills

        stale = remove_stale_stills(request.stills, outputs.keys())
        notes.extend(() if stale is None else (stale,))
    return tuple(notes)


def _encoded(
    output: Path, images: Mapping[str, RGB], timeline: Timeline, options: Mp4Options, probes: Mask
) -> Mp4Video:
    """The sequence coded for `output`; an encoder failure names the output it was for."""
    from afterimage_video.output.writers.mp4 import encode_video

    try:
        return encode_video(images, timeline, options, probes)
    except (OutputError, InternalError) as error:  # a fault of ffmpeg's names the output too
        raise reworded(error, f"{output}: {error}") from None
