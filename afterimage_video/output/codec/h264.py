"""Just enough H.264 Annex B handling to repeat a still picture without re-encoding it.

The encoder codes each image once, as an IDR picture. Every later frame of the
same image is a P picture written here (:func:`skip_slice`) whose macroblocks
are all skipped: P_Skip with nothing around it moving predicts each block from
the reference at motion (0, 0) and codes no residual, and with the deblocking
filter off for the slice nothing touches the copy, so it decodes to an exact
copy of its reference (8.4.1.1, 8.7). Each copy differs only in ``frame_num``:
the slice header field that must count up from the IDR. With
``pic_order_cnt_type`` 2 (no B-frames) frame_num is the only field that orders
the pictures, and it has a fixed width, so rewriting it in place leaves the
rest of the slice, CABAC data included, bit for bit as it was.
:mod:`afterimage_video.output.writers.mp4` decodes what it builds to confirm the copies are exact.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

from afterimage_video.errors import InternalError
from afterimage_video.output.codec.cabac import CabacWriter, context_state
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

NAL_SLICE = 1
NAL_IDR = 5
NAL_SEI = 6
NAL_SPS = 7
NAL_PPS = 8
NAL_AUD = 9

# Profiles whose SPS carries chroma format and bit depth fields (7.3.2.1.1).
_HIGH_PROFILES = {100, 110, 122, 244, 44, 83, 86, 118, 128, 138, 139, 134, 135}


def nal_type(nal: bytes) -> int:
    return nal[0] & 0x1F


def access_units(stream: bytes) -> list[list[bytes]]:
    """NAL units grouped by picture; the encoder is asked to open each with an AUD."""
    pictures: list[list[bytes]] = []
    for unit in split_nal_units(stream):
        if nal_type(unit) == NAL_AUD or not pictures:
            pictures.append([])
        pictures[-1].append(unit)
    return pictures


@dataclass(frozen=True)
class StreamFacts:
    """The sequence-level values a slice header is read with."""

    log2_max_frame_num: int
    pic_order_cnt_type: int
    frame_mbs_only: bool
    macroblocks: int = 0  # in a picture
    chroma: bool = True  # ChromaArrayType != 0: the slice header weighs chroma too
    reference_frames: int = 1  # max_num_ref_frames: the decoded pictures a level must hold


def sequence_facts(sps: bytes) -> StreamFacts:
    """Read an SPS (7.3.2.1.1) as far as the fields slice rewriting depends on."""
    reader = BitReader(to_rbsp(sps[1:]))
    profile = reader.bits(8)
    reader.bits(16)  # constraint flags, level
    reader.exp_golomb()  # seq_parameter_set_id
    chroma = True  # 4:2:0 unless a high profile says otherwise
    if profile in _HIGH_PROFILES:
        chroma_format = reader.exp_golomb()
        separate_planes = chroma_format == 3 and bool(reader.bits(1))
        chroma = chroma_format != 0 and not separate_planes
        reader.exp_golomb()  # bit depth luma
        reader.exp_golomb()  # bit depth chroma
        reader.bits(1)  # qpprime_y_zero_transform_bypass_flag
        if reader.bits(1):
            message = "H.264 stream has scaling matrices; cannot repeat its frames"
            raise InternalError(message)
    log2_max_frame_num = reader.exp_golomb() + 4
    poc_type = reader.exp_golomb()
    if poc_type == 0:
        reader.exp_golomb()
    elif poc_type == 1:
        message = "H.264 stream uses picture order count type 1; cannot repeat its frames"
        raise InternalError(message)
    reference_frames = reader.exp_golomb()  # max_num_ref_frames
    reader.bits(1)  # gaps_in_frame_num_value_allowed_flag
    columns = reader.exp_golomb() + 1  # pic_width_in_mbs_minus1
    rows = reader.exp_golomb() + 1  # pic_height_in_map_units_minus1 (frames: macroblocks)
    frame_mbs_only = bool(reader.bits(1))
    macroblocks = columns * rows
    return StreamFacts(
        log2_max_frame_num, poc_type, frame_mbs_only, macroblocks, chroma, reference_frames
    )


@dataclass(frozen=True)
class PictureFacts:
    """The PPS values (7.3.2.2) that a P slice header's fields depend on."""

    pps_id: int
    cabac: bool
    weighted_pred: bool
    init_qp: int
    deblocking_control: bool
    redundant_pic_cnt: bool


def picture_facts(pps: bytes) -> PictureFacts:
    reader = BitReader(to_rbsp(pps[1:]))

    def signed() -> int:
        code = reader.exp_golomb()
        return (code + 1) // 2 if code % 2 else -(code // 2)

    pps_id = reader.exp_golomb()
    reader.exp_golomb()  # seq_parameter_set_id
    cabac = bool(reader.bits(1))  # entropy_coding_mode_flag
    reader.bits(1)  # bottom_field_pic_order_in_frame_present_flag
    if reader.exp_golomb():  # num_slice_groups_minus1
        message = "H.264 stream has slice groups; cannot repeat its frames"
        raise InternalError(message)
    reader.exp_golomb()  # num_ref_idx_l0_default_active_minus1
    reader.exp_golomb()  # num_ref_idx_l1_default_active_minus1
    weighted_pred = bool(reader.bits(1))
    reader.bits(2)  # weighted_bipred_idc
    init_qp = 26 + signed()  # pic_init_qp_minus26
    signed()  # pic_init_qs_minus26
    signed()  # chroma_qp_index_offset
    deblocking_control = bool(reader.bits(1))
    reader.bits(1)  # constrained_intra_pred_flag
    redundant = bool(reader.bits(1))
    return PictureFacts(pps_id, cabac, weighted_pred, init_qp, deblocking_control, redundant)


NAL_REFERENCE_SLICE = 0x41  # nal_ref_idc 2, type 1: a non-IDR slice that later ones refer to
P_SLICE = 5  # slice_type P, and every slice of the picture is P
SKIP_FLAG_INIT = (23, 33)  # (m, n) of mb_skip_flag's context 11 for cabac_init_idc 0 (Table 9-13)


@functools.lru_cache(maxsize=16)
def skip_slice(sequence: StreamFacts, picture: PictureFacts, frame_num: int = 1) -> bytes:
    """A P slice, the whole picture, whose every macroblock is P_Skip: a copy of its reference.

    Kept for the next image with the same parameter sets (a sequence's images all
    share them, and so do a batch's same-sized presets): coding thousands of
    macroblocks bit by bit is the one slow step of a still's stream.

    The header (7.3.3) names one reference picture, changes no list or
    marking, gives no weights and turns deblocking off; the slice QP is the
    PPS's own (nothing is quantised). Then each macroblock is mb_skip_flag 1:
    with CABAC, a decision in context 11 (with no neighbour coded, its
    increment is 0 throughout) and an end_of_slice_flag; with CAVLC, one
    mb_skip_run of all of them.
    """
    out = BitWriter()
    out.bits(NAL_REFERENCE_SLICE, 8)
    out.ue(0)  # first_mb_in_slice
    out.ue(P_SLICE)
    out.ue(picture.pps_id)
    out.bits(frame_num % (1 << sequence.log2_max_frame_num), sequence.log2_max_frame_num)
    if picture.redundant_pic_cnt:
        out.ue(0)  # redundant_pic_cnt
    out.bits(1, 1)  # num_ref_idx_active_override_flag: one reference, the last picture
    out.ue(0)  # num_ref_idx_l0_active_minus1
    out.bits(0, 1)  # ref_pic_list_modification_flag_l0
    if picture.weighted_pred:  # pred_weight_table: no weights (the default ones)
        out.ue(0)  # luma_log2_weight_denom
        if sequence.chroma:
            out.ue(0)  # chroma_log2_weight_denom
        out.bits(0, 2 if sequence.chroma else 1)  # luma_weight_l0_flag, chroma_weight_l0_flag
    out.bits(0, 1)  # adaptive_ref_pic_marking_mode_flag: the sliding window
    if picture.cabac:
        out.ue(0)  # cabac_init_idc
    out.se(0)  # slice_qp_delta
    if picture.deblocking_control:
        out.ue(1)  # disable_deblocking_filter_idc: off
    if picture.cabac:
        out.fill(1)  # cabac_alignment_one_bit
        coder = CabacWriter(out, *context_state(*SKIP_FLAG_INIT, picture.init_qp))
        for index in range(sequence.macroblocks):
            coder.decision(1)  # mb_skip_flag
            coder.terminate(int(index == sequence.macroblocks - 1))  # end_of_slice_flag
    else:
        out.ue(sequence.macroblocks)  # mb_skip_run
        out.bits(1, 1)  # rbsp_stop_one_bit
    out.fill(0)  # rbsp_alignment_zero_bits
    return to_nal(out.to_bytes())


def frame_num_position(rbsp: bytes) -> int:
    """Bit offset of frame_num in a slice RBSP: after the NAL header and three ue(v) fields."""
    reader = BitReader(rbsp)
    reader.bits(8)  # NAL header
    reader.exp_golomb()  # first_mb_in_slice
    reader.exp_golomb()  # slice_type
    reader.exp_golomb()  # pic_parameter_set_id
    return reader.position


def with_frame_num(slice_nal: bytes, frame_num: int, facts: StreamFacts) -> bytes:
    """The same slice with frame_num replaced (modulo MaxFrameNum)."""
    width = facts.log2_max_frame_num
    rbsp = bytearray(to_rbsp(slice_nal))
    overwrite_bits(rbsp, frame_num_position(bytes(rbsp)), frame_num, width)
    return to_nal(bytes(rbsp))


def slice_frame_num(slice_nal: bytes, facts: StreamFacts) -> int:
    rbsp = to_rbsp(slice_nal)
    reader = BitReader(rbsp)
    reader.position = frame_num_position(rbsp)
    return reader.bits(facts.log2_max_frame_num)


I_SLICE_TYPES = (2, 7)  # slice_type I; 7: every slice of the picture is I


@dataclass(frozen=True)
class IdrHeader:
    """Where an IDR slice's idr_pic_id lies, and where its header ends (bit offsets)."""

    id_start: int
    id_end: int
    end: int
    idr_pic_id: int


def idr_header(rbsp: bytes, sequence: StreamFacts, picture: PictureFacts) -> IdrHeader:
    """Read an IDR I slice's header (7.3.3) to its end: idr_pic_id comes after frame_num,
    and with picture order count type 2 only the marking, the QP and the deblocking fields
    follow it."""
    reader = BitReader(rbsp)
    reader.bits(8)  # NAL header
    reader.exp_golomb()  # first_mb_in_slice
    if reader.exp_golomb() not in I_SLICE_TYPES:
        message = "H.264 IDR slice is not an I slice; cannot number it"
        raise InternalError(message)
    reader.exp_golomb()  # pic_parameter_set_id
    reader.bits(sequence.log2_max_frame_num)  # frame_num
    id_start = reader.position
    idr_pic_id = reader.exp_golomb()
    id_end = reader.position
    if picture.redundant_pic_cnt:
        reader.exp_golomb()
    reader.bits(2)  # dec_ref_pic_marking: no_output_of_prior_pics, long_term_reference
    reader.exp_golomb()  # slice_qp_delta (se(v): read as its code)
    if picture.deblocking_control and reader.exp_golomb() != 1:
        reader.exp_golomb()  # slice_alpha_c0_offset_div2
        reader.exp_golomb()  # slice_beta_offset_div2
    return IdrHeader(id_start, id_end, reader.position, idr_pic_id)


def slice_idr_pic_id(idr: bytes, sequence: StreamFacts, picture: PictureFacts) -> int:
    return idr_header(to_rbsp(idr), sequence, picture).idr_pic_id


def with_idr_pic_id(
    idr: bytes, idr_pic_id: int, sequence: StreamFacts, picture: PictureFacts
) -> bytes:
    """The same IDR slice with another idr_pic_id, its picture data bit for bit as it was.

    Two IDR pictures in a row must differ in idr_pic_id (7.4.3), and every still
    is coded alone, so each carries 0. The field is ue(v), so another value can
    change the header's length: with CABAC the slice data starts on the next
    byte boundary after the header (cabac_alignment_one_bit), and its bytes are
    copied as they are; with CAVLC the data follows the header bit by bit and
    moves with it.
    """
    rbsp = to_rbsp(idr)
    header = idr_header(rbsp, sequence, picture)
    out = BitWriter()
    out.bits(bits_between(rbsp, 0, header.id_start), header.id_start)
    out.ue(idr_pic_id)
    out.bits(bits_between(rbsp, header.id_end, header.end), header.end - header.id_end)
    if picture.cabac:
        out.fill(1)  # cabac_alignment_one_bit
        data = rbsp[-(-header.end // 8) :]
        out.bits(int.from_bytes(data, "big"), 8 * len(data))
    else:
        stop = stop_bit_position(rbsp)
        out.bits(bits_between(rbsp, header.end, stop), stop - header.end)
        out.bits(1, 1)  # rbsp_stop_one_bit
        out.fill(0)
    return to_nal(out.to_bytes())


LEVEL_IDC_BYTE = 3  # NAL header, profile_idc, the constraint flags, then level_idc


def sps_level_idc(sps: bytes) -> int:
    return to_rbsp(sps)[LEVEL_IDC_BYTE]


def with_level_idc(sps: bytes, level_idc: int) -> bytes:
    """The same SPS with another level_idc (a byte of its own, before any ue(v) field)."""
    rbsp = bytearray(to_rbsp(sps))
    rbsp[LEVEL_IDC_BYTE] = level_idc
    return to_nal(bytes(rbsp))


@dataclass(frozen=True)
class StillStream:
    """One image as an IDR slice plus the P slice of skipped macroblocks that repeats it: a
    :class:`~afterimage_video.output.codec.still.RepeatedStill`.

    Two IDR pictures in a row must differ in ``idr_pic_id`` (7.4.3): a chunk
    after an even number of IDRs has its IDR numbered 0, after an odd number 1.
    """

    sps: bytes
    pps: bytes
    idr: bytes
    repeat: bytes
    facts: StreamFacts

    def repeats(self) -> tuple[bytes, ...]:
        """The repeat slice for each frame_num; frame_num counts modulo MaxFrameNum."""
        return self._repeats

    @functools.cached_property
    def _repeats(self) -> tuple[bytes, ...]:
        return tuple(
            with_frame_num(self.repeat, number, self.facts)
            for number in range(1 << self.facts.log2_max_frame_num)
        )

    def numbered_idr(self, idr_pic_id: int) -> bytes:
        """The IDR slice with this idr_pic_id (x264 writes 0; see :func:`with_idr_pic_id`)."""
        return _numbered_idr(self.idr, self.pps, self.facts, idr_pic_id)

    def header(self) -> bytes:
        return annex_b([self.sps, self.pps])

    def chunk(self, frames: int, idrs_before: int = 0) -> bytes:
        """Annex B bytes of `frames` pictures of the image: the IDR, then repeats."""
        repeats = self._repeats
        units = [self.numbered_idr(idrs_before % 2)]
        units.extend(repeats[index % len(repeats)] for index in range(1, frames))
        return annex_b(units)

    def check_frames(self) -> bytes:
        """The IDR, its P frame and one rewritten copy, then the IDR numbered 1."""
        return self.chunk(CHECK_FRAMES - 1) + annex_b([self.numbered_idr(1)])


@functools.lru_cache(maxsize=64)
def _numbered_idr(idr: bytes, pps: bytes, facts: StreamFacts, idr_pic_id: int) -> bytes:
    picture = picture_facts(pps)
    if slice_idr_pic_id(idr, facts, picture) == idr_pic_id:
        return idr
    return with_idr_pic_id(idr, idr_pic_id, facts, picture)


def still_stream(stream: bytes) -> StillStream:
    """Parse the encoder's output for one image, an IDR picture, and write its repeat."""
    pictures = access_units(stream)
    if len(pictures) != 1:
        message = f"the encoder gave {len(pictures)} pictures for a still, expected 1"
        raise InternalError(message)
    by_type = {nal_type(unit): unit for unit in pictures[0]}
    idr_slices = [unit for unit in pictures[0] if nal_type(unit) == NAL_IDR]
    if not {NAL_SPS, NAL_PPS} <= set(by_type) or len(idr_slices) != 1:
        message = "the encoder's stream for a still is not SPS, PPS and one IDR slice"
        raise InternalError(message)
    facts = sequence_facts(by_type[NAL_SPS])
    if facts.pic_order_cnt_type != 2 or not facts.frame_mbs_only:
        message = "the encoder's stream must be progressive without B-frames (POC type 2)"
        raise InternalError(message)
    repeat = skip_slice(facts, picture_facts(by_type[NAL_PPS]))
    return StillStream(by_type[NAL_SPS], by_type[NAL_PPS], idr_slices[0], repeat, facts)


def same_parameter_sets(streams: Sequence[StillStream]) -> bool:
    """Chunks can share one MP4 track only if their SPS and PPS agree."""
    return len({(stream.sps, stream.pps) for stream in streams}) <= 1
