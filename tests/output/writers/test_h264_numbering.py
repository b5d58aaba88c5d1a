"""idr_pic_id rewritten in an IDR slice's header: the picture data stays bit for bit, and
Debian's ffmpeg decodes the renumbered slice to the same picture (CABAC and CAVLC)."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from conformance.bitstream import ffmpeg_exe

from afterimage_video.output.codec import h264, nal
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.writers import mp4


def decoded(stream: bytes) -> bytes:
    command = [ffmpeg_exe(), "-v", "error", "-f", "h264", "-i", "-", "-f", "rawvideo", "-"]
    return subprocess.run(command, input=stream, capture_output=True, check=True).stdout


@pytest.mark.parametrize(
    "options",
    [Mp4Options(), Mp4Options(preset="ultrafast"), Mp4Options(profile="exact")],
    ids=["cabac", "cavlc", "exact"],
)
def test_an_idr_renumbered_keeps_its_picture(options: Mp4Options) -> None:
    rng = np.random.default_rng(7)
    image = rng.integers(0, 256, (48, 64, 3), dtype=np.uint8)  # noisy: a long slice
    still = mp4.encode_still(image, 30, options).stream
    picture = h264.picture_facts(still.pps)
    assert picture.cabac == (options.preset != "ultrafast")
    assert h264.slice_idr_pic_id(still.idr, still.facts, picture) == 0
    for number in (1, 2, 300):
        renumbered = h264.with_idr_pic_id(still.idr, number, still.facts, picture)
        assert h264.slice_idr_pic_id(renumbered, still.facts, picture) == number
        assert h264.with_idr_pic_id(renumbered, 0, still.facts, picture) == still.idr
        header = nal.annex_b([still.sps, still.pps])
        assert decoded(header + nal.annex_b([renumbered])) == decoded(
            header + nal.annex_b([still.idr])
        )
