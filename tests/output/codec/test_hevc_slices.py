"""The HEVC syntax rewritten for a still (output/codec/hevc.py), read by decoders nobody here wrote:
slice_pic_order_cnt_lsb rewritten in x265's P slice for every copy, and the conformance
window written into x265's SPS. Debian's ffmpeg traces the fields with the bit each starts
at (trace_headers); libde265 and ffmpeg decode every copy to the picture it repeats. A bit
flipped in a copy's header or data is caught by the same checks.
"""

from __future__ import annotations

import subprocess
from collections.abc import Sequence
from fractions import Fraction

import numpy as np
import pytest
from rawstreams import Header, ffmpeg_decoded, libde265_decoded, slice_headers, traced_headers

from afterimage_video.output.codec import hevc, nal
from afterimage_video.output.writers.hevc import coded_size, encode_still

FPS = Fraction(30)


def x265_still(width: int, height: int, seed: int = 3) -> hevc.HevcStill:
    rng = np.random.default_rng(seed)
    image = rng.integers(0, 256, (height, width, 3), dtype=np.uint8)
    return encode_still(image, FPS, 18.0).still


@pytest.fixture(scope="module")
def still() -> hevc.HevcStill:
    return x265_still(64, 48)


def copies_problems(stream: bytes, frames: int, width: int, height: int) -> list[str]:
    """What libde265 and ffmpeg find wrong with a picture and its copies: a frame count
    other than `frames`, a copy that is not the picture, a decoding error."""
    problems = []
    decoders = {
        "ffmpeg": lambda: ffmpeg_decoded(stream, "hevc", width, height),
        "libde265": lambda: libde265_decoded(stream, width, height),
    }
    for name, decode in decoders.items():
        try:
            decoded = decode()
        except (subprocess.CalledProcessError, AssertionError) as error:
            problems.append(f"{name}: {str(error)[:200]}")
            continue
        if len(decoded) != frames:
            problems.append(f"{name}: {len(decoded)} frames, not {frames}")
        elif not (decoded == decoded[0]).all():
            changed = [k for k in range(frames) if not (decoded[k] == decoded[0]).all()]
            problems.append(f"{name}: frames {changed[:5]} are not the picture")
    return problems


def traced_sps(still: hevc.HevcStill) -> Header:
    stream = nal.annex_b([*still.parameter_sets, still.idr])
    return next(h for h in traced_headers(stream, "hevc") if h.heading == "Sequence Parameter Set")


def poc_problems(headers: Sequence[Header], bits: int) -> list[str]:
    """The IDR first, then each copy's POC lsb one more than the last, modulo 2**bits."""
    found = [header.fields.get("slice_pic_order_cnt_lsb") for header in headers]
    wanted = [None] + [number % (1 << bits) for number in range(1, len(headers))]
    values = [None if field is None else field.value for field in found]
    return [] if values == wanted else [f"POC lsb {values[:8]}..., not {wanted[:8]}..."]


def test_every_copy_counts_its_poc_up_and_wraps_and_decodes_to_the_picture(
    still: hevc.HevcStill,
) -> None:
    frames = (1 << still.poc_bits) + 44  # past MaxPicOrderCntLsb: the lsb wraps round
    stream = nal.annex_b(still.parameter_sets) + still.chunk(frames)
    headers = slice_headers(stream, "hevc")
    assert len(headers) == frames
    assert poc_problems(headers, still.poc_bits) == []
    assert copies_problems(stream, frames, 64, 48) == []
    alone = ffmpeg_decoded(nal.annex_b([*still.parameter_sets, still.idr]), "hevc", 64, 48)
    assert (libde265_decoded(stream, 64, 48)[0] == alone[0]).all()


def test_the_poc_lies_where_the_parser_finds_it(still: hevc.HevcStill) -> None:
    sps = traced_sps(still)
    assert still.poc_bits == sps["log2_max_pic_order_cnt_lsb_minus4"] + 4
    copy = hevc.with_poc(still.repeat, 77, still.poc_bits)
    stream = nal.annex_b([*still.parameter_sets, still.idr, copy])
    header = slice_headers(stream, "hevc")[1]
    traced = header.fields["slice_pic_order_cnt_lsb"]
    assert traced.value == 77 and len(traced.bits) == still.poc_bits
    assert traced.position == hevc.poc_position(nal.to_rbsp(copy))
    # Everything after the POC is the P slice's own, as x265 wrote it.
    written = slice_headers(nal.annex_b([*still.parameter_sets, still.idr, still.repeat]), "hevc")
    after = {k: v.value for k, v in header.fields.items() if v.position > traced.position}
    assert after == {k: v.value for k, v in written[1].fields.items() if k in after}
    assert header["slice_type"] == 1  # P


@pytest.mark.parametrize(("width", "height"), [(100, 60), (66, 50)])
def test_the_conformance_window_crops_the_padding_in_every_decoder(width: int, height: int) -> None:
    still = x265_still(width, height)
    coded = coded_size(width, height)
    sps = traced_sps(still)
    assert (sps["pic_width_in_luma_samples"], sps["pic_height_in_luma_samples"]) == coded
    assert sps["conformance_window_flag"] == 1
    window = [sps[f"conf_win_{side}_offset"] for side in ("left", "right", "top", "bottom")]
    assert window == [0, (coded[0] - width) // 2, 0, (coded[1] - height) // 2]  # 4:2:0 units
    assert still.poc_bits == sps["log2_max_pic_order_cnt_lsb_minus4"] + 4  # read past it
    stream = nal.annex_b(still.parameter_sets) + still.chunk(5)
    assert copies_problems(stream, 5, width, height) == []


def flipped(unit: bytes, bit: int) -> bytes:
    rbsp = bytearray(nal.to_rbsp(unit))
    rbsp[bit // 8] ^= 0x80 >> (bit % 8)
    return nal.to_nal(bytes(rbsp))


@pytest.mark.parametrize("where", ["poc", "data"])
def test_a_flipped_bit_in_a_copy_is_caught(still: hevc.HevcStill, where: str) -> None:
    # The checks above can fail: one bit of one copy changed, in its POC or at the start of
    # its slice data (the byte after the header), and the trace or the decoders say so.
    frames = 6
    units = nal.split_nal_units(nal.annex_b(still.parameter_sets) + still.chunk(frames))
    copies = [index for index, unit in enumerate(units) if hevc.nal_type(unit) == hevc.TRAIL_R]
    target = copies[2]
    rbsp = nal.to_rbsp(units[target])
    if where == "poc":
        bit = hevc.poc_position(rbsp) + still.poc_bits - 1
    else:
        header = slice_headers(nal.annex_b(units), "hevc")[3]
        end = max(field.position + len(field.bits) for field in header.fields.values())
        bit = -(-end // 8) * 8
    units[target] = flipped(units[target], bit)
    stream = nal.annex_b(units)
    problems = poc_problems(slice_headers(stream, "hevc"), still.poc_bits)
    problems += copies_problems(stream, frames, 64, 48)
    assert problems != []
