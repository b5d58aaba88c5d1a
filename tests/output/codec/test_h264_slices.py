"""The H.264 slices written and rewritten for a still (output/codec/h264.py), read by decoders
nobody here wrote: the skip slice that repeats a picture, frame_num rewritten in it, and
idr_pic_id rewritten in x264's IDR slice. Debian's ffmpeg traces each header field, with the
bit it starts at (trace_headers), and ffmpeg and OpenH264 decode every copy to the picture
it repeats. A bit flipped in a header or in the slice data is caught by the same checks.
"""

from __future__ import annotations

import subprocess
from collections.abc import Sequence

import numpy as np
import pytest
from rawstreams import (
    Header,
    ffmpeg_decoded,
    openh264_decoded,
    slice_headers,
)

from afterimage_video.output.codec import h264, nal
from afterimage_video.output.codec.nal import BitWriter
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.writers import mp4

WIDTH, HEIGHT = 176, 144  # 99 macroblocks: from QP 0 a skipped picture walks every state
CABAC, CAVLC = Mp4Options(), Mp4Options(preset="ultrafast")


def x264_still(options: Mp4Options, seed: int = 7) -> h264.StillStream:
    rng = np.random.default_rng(seed)
    image = rng.integers(0, 256, (HEIGHT, WIDTH, 3), dtype=np.uint8)
    return mp4.encode_still(image, 30, options).stream


def pps_with_init_qp(pps: bytes, pps_id: int, init_qp: int) -> bytes:
    """x264's PPS as another PPS (`pps_id`) with another pic_init_qp (7.3.2.2), so that a
    skip slice can be coded from any initial CABAC state and still refer to the same SPS."""
    reader = nal.BitReader(nal.to_rbsp(pps))
    out = BitWriter()
    out.bits(reader.bits(8), 8)  # NAL header
    reader.exp_golomb()
    out.ue(pps_id)
    out.ue(reader.exp_golomb())  # seq_parameter_set_id
    out.bits(reader.bits(2), 2)  # entropy_coding_mode_flag, bottom_field_pic_order...
    for _ in range(3):  # num_slice_groups_minus1 (0), num_ref_idx_l0/l1_default_active_minus1
        out.ue(reader.exp_golomb())
    out.bits(reader.bits(3), 3)  # weighted_pred_flag, weighted_bipred_idc
    reader.exp_golomb()  # pic_init_qp_minus26
    out.se(init_qp - 26)
    rbsp = nal.to_rbsp(pps)
    stop = nal.stop_bit_position(rbsp)
    out.bits(nal.bits_between(rbsp, reader.position, stop), stop - reader.position)
    out.bits(1, 1)
    out.fill(0)
    return nal.to_nal(out.to_bytes())


def frame_nums(count: int, facts: h264.StreamFacts) -> list[int]:
    return [number % (1 << facts.log2_max_frame_num) for number in range(count)]


def copies_problems(stream: bytes, frames: int) -> list[str]:
    """What independent decoders find wrong with `stream`, a picture and its copies: fewer
    or more frames than `frames`, a copy that is not the picture, a decoding error."""
    problems = []
    decoders = {
        "ffmpeg": lambda: ffmpeg_decoded(stream, "h264", WIDTH, HEIGHT),
        "openh264": lambda: openh264_decoded(stream, WIDTH, HEIGHT),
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


def numbering_problems(headers: Sequence[Header], expected: Sequence[int]) -> list[str]:
    numbers = [header["frame_num"] for header in headers]
    return [] if numbers == list(expected) else [f"frame_num {numbers}, not {list(expected)}"]


def repeated(still: h264.StillStream, repeat: bytes, count: int, *pps: bytes) -> bytes:
    """The picture's IDR, then `count` copies of `repeat`, numbered 1, 2, ..."""
    copies = [h264.with_frame_num(repeat, number, still.facts) for number in range(1, count + 1)]
    return nal.annex_b([still.sps, still.pps, *pps, still.idr, *copies])


@pytest.mark.parametrize(
    ("options", "init_qp"),
    [(CABAC, 26), (CABAC, 0), (CABAC, 13), (CABAC, 51), (CAVLC, 26)],
    ids=["cabac-qp26", "cabac-qp0", "cabac-qp13", "cabac-qp51", "cavlc"],
)
def test_skip_slices_decode_to_their_picture_in_ffmpeg_and_openh264(
    options: Mp4Options, init_qp: int
) -> None:
    still = x264_still(options)
    extra = () if init_qp == 26 else (pps_with_init_qp(still.pps, 1, init_qp),)
    picture = h264.picture_facts(extra[0] if extra else still.pps)
    assert (picture.cabac, picture.init_qp) == (options is CABAC, init_qp)
    repeat = h264.skip_slice(still.facts, picture)
    count = (1 << still.facts.log2_max_frame_num) + 3  # frame_num wraps round
    stream = repeated(still, repeat, count, *extra)
    assert copies_problems(stream, count + 1) == []
    alone = ffmpeg_decoded(nal.annex_b([still.sps, still.pps, still.idr]), "h264", WIDTH, HEIGHT)
    assert (ffmpeg_decoded(stream, "h264", WIDTH, HEIGHT)[0] == alone[0]).all()
    headers = slice_headers(stream, "h264")
    assert numbering_problems(headers, frame_nums(count + 1, still.facts)) == []


@pytest.mark.parametrize("options", [CABAC, CAVLC], ids=["cabac", "cavlc"])
def test_a_skip_slices_header_is_the_fields_written_where_the_parser_finds_them(
    options: Mp4Options,
) -> None:
    still = x264_still(options)
    picture = h264.picture_facts(still.pps)
    copies = [still.repeats()[number] for number in (1, 5, 15)]
    headers = slice_headers(nal.annex_b([still.sps, still.pps, still.idr, *copies]), "h264")
    expected = {
        "nal_ref_idc": 2,  # a reference: the next copy predicts from this one
        "nal_unit_type": 1,
        "first_mb_in_slice": 0,
        "slice_type": 5,  # P, and every slice of the picture P
        "pic_parameter_set_id": picture.pps_id,
        "num_ref_idx_active_override_flag": 1,
        "num_ref_idx_l0_active_minus1": 0,
        "ref_pic_list_modification_flag_l0": 0,
        "adaptive_ref_pic_marking_mode_flag": 0,
        "slice_qp_delta": 0,
        "disable_deblocking_filter_idc": 1,  # off: nothing touches the copy
    }
    if picture.cabac:
        expected["cabac_init_idc"] = 0
    if picture.weighted_pred:  # the default weights, none given
        expected |= {"luma_log2_weight_denom": 0, "luma_weight_l0_flag[0]": 0}
    for header, copy, number in zip(headers[1:], copies, (1, 5, 15), strict=True):
        assert {name: header[name] for name in expected} == expected
        assert header["frame_num"] == number
        rbsp = nal.to_rbsp(copy)
        assert header.fields["frame_num"].position == h264.frame_num_position(rbsp)
        assert len(header.fields["frame_num"].bits) == still.facts.log2_max_frame_num
        assert h264.slice_frame_num(copy, still.facts) == number


@pytest.mark.parametrize("options", [CABAC, CAVLC], ids=["cabac", "cavlc"])
def test_renumbered_idrs_read_as_numbered_and_decode_to_their_picture(
    options: Mp4Options,
) -> None:
    still = x264_still(options)
    picture = h264.picture_facts(still.pps)
    # IDRs in a row, each numbered apart from the one before (7.4.3), a long ue(v) among them.
    numbers = [0, 1, 0, 2, 300, 1]
    idrs = [still.numbered_idr(number) for number in numbers]
    stream = nal.annex_b([still.sps, still.pps, *idrs])
    headers = slice_headers(stream, "h264")
    assert [header["idr_pic_id"] for header in headers] == numbers
    for header, idr in zip(headers, idrs, strict=True):
        found = h264.idr_header(nal.to_rbsp(idr), still.facts, picture)
        traced = header.fields["idr_pic_id"]
        assert (traced.position, traced.position + len(traced.bits)) == (
            found.id_start,
            found.id_end,
        )
        fields = [f for name, f in header.fields.items() if name != "cabac_alignment_one_bit"]
        last = max(fields, key=lambda field: field.position)
        assert last.position + len(last.bits) == found.end  # the header ends where it ends
        if picture.cabac:  # then the data starts at the next byte: 7.3.4's alignment bits
            assert header.fields["cabac_alignment_one_bit"].position == -(-found.end // 8) * 8 - 1
    assert copies_problems(stream, len(numbers)) == []


def flipped(unit: bytes, bit: int) -> bytes:
    """The NAL unit with one bit of its RBSP flipped."""
    rbsp = bytearray(nal.to_rbsp(unit))
    rbsp[bit // 8] ^= 0x80 >> (bit % 8)
    return nal.to_nal(bytes(rbsp))


@pytest.mark.parametrize("where", ["frame_num", "data"])
def test_a_flipped_bit_in_a_copy_is_caught(where: str) -> None:
    # The checks above can fail: one bit of one copy changed, in its frame_num or in its
    # CABAC data, and the trace or the decoders say so.
    still = x264_still(CABAC)
    count = 6
    copies = [still.repeats()[number] for number in range(1, count + 1)]
    clean = nal.annex_b([still.sps, still.pps, still.idr, *copies])
    rbsp = nal.to_rbsp(copies[2])
    if where == "frame_num":
        bit = h264.frame_num_position(rbsp) + 1
    else:  # the first bit of the CABAC data, which starts at the byte after the header
        # (the coder's last bits have slack: a flip there may decode to the same bins)
        fields = slice_headers(clean, "h264")[3].fields.values()
        end = max(field.position + len(field.bits) for field in fields)
        bit = -(-end // 8) * 8
    copies[2] = flipped(copies[2], bit)
    stream = nal.annex_b([still.sps, still.pps, still.idr, *copies])
    assert stream != clean and copies_problems(clean, count + 1) == []
    headers = slice_headers(stream, "h264")
    problems = numbering_problems(headers, frame_nums(count + 1, still.facts))
    problems += copies_problems(stream, count + 1)
    assert problems != []
