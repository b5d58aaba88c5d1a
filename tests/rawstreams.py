"""Raw H.264 and HEVC streams (Annex B) read by software nobody here wrote: the slice header
fields, with the bit each starts at, as Debian's ffmpeg traces them (-bsf:v trace_headers),
and the frames that ffmpeg, OpenH264 (through GStreamer) and libde265 decode from them.

The positions are counted in the RBSP, from the NAL header's first bit, as the package's
own slice parsers count them; nothing here reads a stream with the package's code.
"""

from __future__ import annotations

import re
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from conformance.bitstream import ffmpeg_exe
from conformance.decoders import Frames, frames_of, tool

FIELD = re.compile(r"^(\d+)\s+(\S+)\s+([01]+)\s+=\s+(-?\d+)\s*$")
PREFIX = re.compile(r"^\[trace_headers @ 0x[0-9a-f]+\] ")


@dataclass(frozen=True)
class Field:
    """One syntax element: the bit it starts at, its bits as written, its value."""

    position: int
    bits: str
    value: int


@dataclass
class Header:
    """One NAL unit's header as traced: its heading ("Slice Header", ...) and fields."""

    heading: str
    fields: dict[str, Field] = field(default_factory=dict)

    def __getitem__(self, name: str) -> int:
        return self.fields[name].value


def traced_headers(stream: bytes, codec: str) -> list[Header]:
    """Every NAL unit header ffmpeg's trace_headers reads in `stream` ("h264" or "hevc")."""
    command = [ffmpeg_exe(), "-hide_banner", "-nostats", "-f", codec, "-i", "-"]
    command += ["-map", "0:v", "-c", "copy", "-bsf:v", "trace_headers", "-f", "null", "-"]
    log = subprocess.run(command, input=stream, capture_output=True, check=True).stderr
    headers: list[Header] = []
    for line in log.decode("utf-8", "replace").splitlines():
        if not PREFIX.match(line):
            continue
        text = PREFIX.sub("", line).strip()
        match = FIELD.match(text)
        if match and headers:
            position, name, bits, value = match.groups()
            headers[-1].fields[name] = Field(int(position), bits, int(value))
        elif text and not text[0].isdigit() and not text.startswith("Packet:"):
            headers.append(Header(text))
    return headers


def slice_headers(stream: bytes, codec: str) -> list[Header]:
    headings = {"h264": "Slice Header", "hevc": "Slice Segment Header"}
    return [h for h in traced_headers(stream, codec) if h.heading == headings[codec]]


def ffmpeg_decoded(stream: bytes, codec: str, width: int, height: int) -> Frames:
    """Every frame Debian's ffmpeg decodes, as I420; any error in the stream fails it."""
    command = [ffmpeg_exe(), "-v", "error", "-err_detect", "explode", "-f", codec, "-i", "-"]
    command += ["-fps_mode", "passthrough", "-f", "rawvideo", "-pix_fmt", "yuv420p", "-"]
    done = subprocess.run(command, input=stream, capture_output=True, check=True)
    assert done.stderr == b"", done.stderr.decode("utf-8", "replace")
    return frames_of(done.stdout, width, height)


def openh264_decoded(stream: bytes, width: int, height: int) -> Frames:
    """Every frame OpenH264 (Cisco's decoder, through GStreamer) decodes, as I420."""
    with tempfile.TemporaryDirectory() as folder:
        source, out = Path(folder) / "video.h264", Path(folder) / "frames.yuv"
        source.write_bytes(stream)
        pipeline = [f"filesrc location={source}", "h264parse", "openh264dec"]
        pipeline += ["video/x-raw,format=I420", f"filesink location={out}"]
        command = [tool("gst-launch-1.0", "gstreamer1.0-tools"), "-q"]
        subprocess.run([*command, *" ! ".join(pipeline).split()], check=True)
        return frames_of(out.read_bytes(), width, height)


def libde265_decoded(stream: bytes, width: int, height: int) -> Frames:
    """Every frame libde265's dec265 decodes, as I420; a warning it prints fails it."""
    with tempfile.TemporaryDirectory() as folder:
        source, out = Path(folder) / "video.hevc", Path(folder) / "frames.yuv"
        source.write_bytes(stream)
        dec265 = tool("libde265-dec265", "libde265-examples")
        done = subprocess.run(
            [dec265, "-q", "-t", "0", "-o", str(out), str(source)], capture_output=True, check=True
        )
        assert b"WARNING" not in done.stdout + done.stderr, done.stderr.decode()
        return frames_of(out.read_bytes(), width, height)
