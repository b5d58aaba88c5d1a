"""`afterimage-video chart -o chart.mov`: a test chart for a playback chain, in any format."""

from __future__ import annotations

import argparse
from pathlib import Path

from afterimage_video.cli.terminal import tell_notes

TAGS = "BT.709 primaries and matrix, sRGB transfer (IEC 61966-2-1)"
MOV_TAGS = "BT.709 primaries, matrix and transfer"  # QuickTime and ProRes have no sRGB code
CODECS = {
    "browser": "H.264 High 4:2:0 8-bit, limited range",
    "exact": "H.264 lossless RGB",
    "browser-444": "H.264 High 4:4:4 8-bit, limited range",
    "hevc": "H.265 Main 4:2:0 8-bit, limited range, hvc1",
    "prores": "ProRes 422 HQ 10-bit, limited range",
    "prores-4444": "ProRes 4444 10-bit, limited range",
    "dnxhr": "DNxHR HQX 10-bit 4:2:2, limited range",
    "archive": "FFV1 v3 RGB, full range",
}


def add_chart(chart: argparse.ArgumentParser) -> None:
    from afterimage_video.cli.options.delivery import PROFILE_HELP
    from afterimage_video.output.export.formats import ALL_PROFILES

    add = chart.add_argument
    add("-o", "--output", type=Path, required=True, metavar="OUT", help="OUT.png or any video")
    add("--size", default="1920x1080", metavar="WxH", help="the chart's size (1920x1080)")
    add("--fps", default="30", metavar="F", help="a video's frame rate (30; 23.976 ...)")
    add("--seconds", default="10", metavar="S", help="how long a video shows it (10 s)")
    add("--profile", choices=ALL_PROFILES, help=PROFILE_HELP)


def describe(output: Path, fmt: str, profile: str | None, size: tuple[int, int], fps: str) -> str:
    from afterimage_video.output.export.formats import default_profile

    width, height = size
    if fmt == "png":
        return (
            f"afterimage-video test chart | {output.name}: PNG 8-bit RGB, sRGB | {width}x{height}"
        )
    chosen = profile or default_profile(fmt) or ""
    codec = CODECS.get(chosen, "PNG 8-bit RGB frames")
    return (
        f"afterimage-video test chart | {output.name}: {chosen or fmt}, {codec};"
        f" {MOV_TAGS if fmt == 'mov' else TAGS}"
        f" | {width}x{height} @ {fps} fps"
    )


def run_chart(args: argparse.Namespace) -> int:
    tell_notes(write_chart(args))
    return 0


def write_chart(args: argparse.Namespace) -> tuple[str, ...]:
    """The chart written to -o (and a video's manifest); returns the notes for stderr."""
    from afterimage_video.errors import InputError
    from afterimage_video.grid import parse_size, size_problem
    from afterimage_video.output.export.atomic import write_all
    from afterimage_video.output.export.delivery import any_format_sequence
    from afterimage_video.output.export.export import output_manifest
    from afterimage_video.output.export.formats import format_of, profile_problem
    from afterimage_video.output.export.formats import size_problem as codec_size_problem
    from afterimage_video.output.export.request import VideoRequest
    from afterimage_video.output.pictures.chart import LEAST_SIZE, chart_image
    from afterimage_video.output.timing.framerate import fps_text, parse_fps
    from afterimage_video.output.timing.shown import CHART
    from afterimage_video.output.timing.timeline import Segment, Timeline, frame_at, parse_seconds
    from afterimage_video.output.writers.pngseq import write_staged
    from afterimage_video.rendering.images import Crosshair

    width, height = parse_size(args.size, "--size")
    problem = size_problem(width, height)
    if problem is not None or width < LEAST_SIZE[0] or height < LEAST_SIZE[1]:
        least = "x".join(map(str, LEAST_SIZE))
        message = f"--size {args.size}: a chart is at least {least} px (and at most 8192 a side)"
        raise InputError(message)
    output: Path = args.output
    fmt = "png" if output.suffix.lower() == ".png" and "%" not in output.name else format_of(output)
    if fmt in (None, "gif", "json", "glb", "gltf"):
        message = f"{output}: a chart is written as .png, .mp4, .mov, .mkv or a PNG sequence"
        raise InputError(message)
    if args.profile is not None:
        problem = profile_problem(args.profile, fmt)
        if problem is not None:
            raise InputError(f"--profile: {problem}")
    problem = None if fmt == "png" else codec_size_problem(fmt, args.profile, width, height)
    if problem is not None:
        raise InputError(problem)
    fps = parse_fps(args.fps)
    if isinstance(fps, str):
        raise InputError(f"--fps: {fps}")
    text = describe(output, fmt, args.profile, (width, height), fps_text(fps))
    image = chart_image(width, height, text, Crosshair())
    if fmt == "png":
        from PIL import Image

        write_all({output: lambda path: Image.fromarray(image, "RGB").save(path, format="PNG")})
        return ()
    frames = frame_at(parse_seconds(args.seconds, "--seconds"), fps)
    if frames < 1:
        raise InputError(f"--seconds {args.seconds}: less than one frame at {fps_text(fps)} fps")
    timeline = Timeline(fps, (Segment(CHART, 0, frames),))
    request = VideoRequest(output=output, profile=args.profile)
    delivered = any_format_sequence(output, fmt, {CHART: image}, timeline, request)
    from afterimage_video.output.writers.manifest import json_writer, timeline_entries

    document = {"chart": text, "format": fmt, **delivered.manifest, **timeline_entries(timeline)}
    outputs = {output_manifest(output): json_writer(document)}
    if delivered.writer is not None:
        outputs[output] = delivered.writer
    write_staged(outputs, delivered.staged)
    return delivered.notes
