"""HEVC (H.265) syntax: the few fields of x265's stream that repeating a still rewrites.

An image is coded (see :mod:`afterimage_video.output.writers.hevc`) as an IDR
picture and a P picture of skips; every later frame of the image is that P
picture again with only ``slice_pic_order_cnt_lsb`` changed, the one field that
orders HEVC pictures; it has a fixed width and sits in the slice header before
the byte-aligned slice data, so rewriting it leaves the rest bit for bit. The
conformance window crops the padding to whole coding blocks off the picture.
"""

from __future__ import annotations

from dataclasses import dataclass

from afterimage_video.errors import InternalError
from afterimage_video.output.codec.nal import (
    BitReader,
    BitWriter,
    annex_b,
    bits_between,
    overwrite_bits,
    split_nal_units,
    stop_bit_position,
    to_nal,
    to_rbsp,
)
from afterimage_video.output.codec.still import CHECK_FRAMES

AUD, VPS, SPS, PPS = 35, 32, 33, 34
IRAP = range(16, 24)
IDR_TYPES = (19, 20)
TRAIL_R = 1


def nal_type(nal: bytes) -> int:
    return (nal[0] >> 1) & 0x3F


def _at_conformance_window(rbsp: bytes) -> BitReader:
    """A reader of an SPS's RBSP (its NAL header left out) at conformance_window_flag."""
    reader = BitReader(rbsp)
    reader.bits(4)  # sps_video_parameter_set_id
    sub_layers = reader.bits(3)  # sps_max_sub_layers_minus1
    reader.bits(1)
    if sub_layers:
        message = "HEVC stream has temporal sub-layers; cannot repeat its frames"
        raise InternalError(message)
    reader.bits(96)  # profile_tier_level of one layer: 88 bits of profile, 8 of level
    reader.exp_golomb()  # sps_seq_parameter_set_id
    if reader.exp_golomb() == 3:  # chroma_format_idc
        reader.bits(1)
    reader.exp_golomb()  # width
    reader.exp_golomb()  # height
    return reader


def poc_lsb_bits(sps: bytes) -> int:
    """log2_max_pic_order_cnt_lsb from an SPS (7.3.2.2), read as far as that field."""
    reader = _at_conformance_window(to_rbsp(sps[2:]))
    if reader.bits(1):  # conformance_window_flag
        for _ in range(4):
            reader.exp_golomb()
    reader.exp_golomb()  # bit depth luma
    reader.exp_golomb()  # bit depth chroma
    return reader.exp_golomb() + 4


def with_conformance_window(sps: bytes, right: int, bottom: int) -> bytes:
    """The SPS with a conformance window that crops `right` columns and `bottom` rows of
    luma off the coded picture, where x265 wrote none (4:2:0: the offsets count chroma
    samples, two luma samples each). The window's fields go in after the flag, and the
    rest of the SPS follows them bit for bit."""
    rbsp = to_rbsp(sps[2:])
    reader = _at_conformance_window(rbsp)
    flag = reader.position
    if reader.bits(1):
        message = "x265's SPS has a conformance window already; cannot set one"
        raise InternalError(message)
    stop = stop_bit_position(rbsp)
    out = BitWriter()
    out.bits(bits_between(rbsp, 0, flag), flag)
    out.bits(1, 1)  # conformance_window_flag
    for offset in (0, right // 2, 0, bottom // 2):  # left, right, top, bottom
        out.ue(offset)
    out.bits(bits_between(rbsp, flag + 1, stop), stop - flag - 1)
    out.bits(1, 1)  # rbsp_stop_one_bit
    out.fill(0)
    return sps[:2] + to_nal(out.to_bytes())


def poc_position(rbsp: bytes) -> int:
    """Bit offset of slice_pic_order_cnt_lsb in a P slice's RBSP (one slice a picture,
    no extra slice header bits and no output flag: x265's settings)."""
    reader = BitReader(rbsp)
    reader.bits(16)  # NAL header
    if not reader.bits(1):  # first_slice_segment_in_pic_flag
        message = "HEVC picture has several slices; cannot repeat its frames"
        raise InternalError(message)
    reader.exp_golomb()  # slice_pic_parameter_set_id
    reader.exp_golomb()  # slice_type
    return reader.position


def with_poc(slice_nal: bytes, poc: int, width: int) -> bytes:
    rbsp = bytearray(to_rbsp(slice_nal))
    overwrite_bits(rbsp, poc_position(bytes(rbsp)), poc, width)
    return to_nal(bytes(rbsp))


@dataclass(frozen=True)
class HevcStill:
    """One image as an IDR picture and the P picture of skips that repeats it, each copy
    numbered by its POC: a :class:`~afterimage_video.output.codec.still.RepeatedStill`."""

    parameter_sets: tuple[bytes, ...]  # VPS, SPS, PPS
    idr: bytes
    repeat: bytes
    poc_bits: int

    def header(self) -> bytes:
        return annex_b(self.parameter_sets)

    def chunk(self, frames: int, idrs_before: int = 0) -> bytes:
        """The IDR, then frames - 1 copies; HEVC's IDRs need no number of their own."""
        units = [self.idr]
        units += [with_poc(self.repeat, k, self.poc_bits) for k in range(1, frames)]
        return annex_b(units)

    def check_frames(self) -> bytes:
        """The IDR, its P picture and two rewritten copies."""
        return self.chunk(CHECK_FRAMES)


def still_from_stream(stream: bytes) -> HevcStill:
    units = split_nal_units(stream)
    pictures: list[list[bytes]] = []
    for unit in units:
        if nal_type(unit) == AUD or not pictures:
            pictures.append([])
        pictures[-1].append(unit)
    if len(pictures) != 2:
        message = f"x265 gave {len(pictures)} pictures for a still, expected 2"
        raise InternalError(message)
    first = {nal_type(u): u for u in pictures[0]}
    idr = [u for u in pictures[0] if nal_type(u) in IDR_TYPES]
    repeat = [u for u in pictures[1] if nal_type(u) == TRAIL_R]
    if not {VPS, SPS, PPS} <= set(first) or len(idr) != 1 or len(repeat) != 1:
        message = "x265's stream for a still is not an IDR picture and one P slice"
        raise InternalError(message)
    sets = (first[VPS], first[SPS], first[PPS])
    return HevcStill(sets, idr[0], repeat[0], poc_lsb_bits(first[SPS]))
