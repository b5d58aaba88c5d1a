"""CABAC's arithmetic coder (H.264 clause 9.3.4) against worked examples and a decoder.

The worked examples below were computed by hand from the clauses, step by step:
9.3.1.1 for a context's initial state, 9.3.4.2 (EncodeDecision), 9.3.4.3 (RenormE,
PutBit), 9.3.4.5 (EncodeTerminate, EncodeFlush), with Tables 9-44 (rangeTabLPS) and
9-45 (transIdxLPS, transIdxMPS). The decoder here follows 9.3.1.2 (the decoding
engine's initialisation) and 9.3.3.2 (DecodeDecision, RenormD, DecodeTerminate);
it shares nothing with the coder but the two tables, which are checked against the
standard's printed values and against the tables of two decoders nobody here wrote.
"""

from __future__ import annotations

import glob
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from afterimage_video.output.codec.cabac import (
    RANGE_LPS,
    TRANS_LPS,
    CabacWriter,
    context_state,
)
from afterimage_video.output.codec.nal import BitWriter


def coded(state: int, mps: int, bins: list[int]) -> str:
    """The bits of `bins` coded in one context, each followed by a terminating bin (0, then
    1 after the last, which flushes): the shape of a slice of skipped macroblocks."""
    out = BitWriter()
    coder = CabacWriter(out, state, mps)
    for index, bin_value in enumerate(bins):
        coder.decision(bin_value)
        coder.terminate(int(index == len(bins) - 1))
    return format(out.value, f"0{out.count}b")


# Table 9-45, transIdxMPS: one state up, but 62 stays (63 is for the terminating bin alone).
TRANS_MPS = (*range(1, 63), 62, 63)


class Decoder:
    """H.264 9.3.1.2 and 9.3.3.2, one context: what a decoder reads from the coder's bits."""

    def __init__(self, bits: str, state: int, mps: int) -> None:
        self.bits = bits
        self.position = 9
        self.offset = int(bits[:9].ljust(9, "0"), 2)  # codIOffset = read_bits(9)
        self.range = 510
        self.state = state
        self.mps = mps

    def read_bit(self) -> int:
        bit = int(self.bits[self.position]) if self.position < len(self.bits) else 0
        self.position += 1
        return bit

    def renormalise(self) -> None:  # RenormD, Figure 9-4
        while self.range < 256:
            self.range <<= 1
            self.offset = (self.offset << 1) | self.read_bit()

    def decision(self) -> int:  # DecodeDecision, Figure 9-3
        lps = RANGE_LPS[self.state][(self.range >> 6) & 3]
        self.range -= lps
        if self.offset >= self.range:
            bin_value = 1 - self.mps
            self.offset -= self.range
            self.range = lps
            if self.state == 0:
                self.mps = 1 - self.mps
            self.state = TRANS_LPS[self.state]
        else:
            bin_value = self.mps
            self.state = TRANS_MPS[self.state]
        self.renormalise()
        return bin_value

    def terminate(self) -> int:  # DecodeTerminate, Figure 9-5
        self.range -= 2
        if self.offset >= self.range:
            return 1  # the end: the decoder then reads rbsp_stop_one_bit's byte as data ends
        self.renormalise()
        return 0


def decoded(bits: str, state: int, mps: int) -> tuple[list[int], int]:
    """The bins up to the terminating 1, and how many bits the decoder read for them (it
    stops on its own where bits that never terminate run far past their end)."""
    decoder = Decoder(bits, state, mps)
    bins = [decoder.decision()]
    while decoder.position < len(bits) + 64 and not decoder.terminate():
        bins.append(decoder.decision())
    return bins, decoder.position


# Table 9-44, rows as printed in the standard (pStateIdx: the 4 ranges by qCodIRangeIdx).
TABLE_9_44 = {
    0: (128, 176, 208, 240),
    1: (128, 167, 197, 227),
    6: (105, 128, 152, 175),
    7: (100, 122, 144, 166),
    23: (43, 53, 63, 72),
    30: (30, 37, 43, 50),
    45: (14, 17, 20, 23),
    61: (6, 7, 9, 10),
    62: (6, 7, 8, 9),
    63: (2, 2, 2, 2),
}
# Table 9-45, transIdxLPS for pStateIdx 0..63.
TABLE_9_45 = (
    0, 0, 1, 2, 2, 4, 4, 5, 6, 7, 8, 9, 9, 11, 11, 12,
    13, 13, 15, 15, 16, 16, 18, 18, 19, 19, 21, 21, 22, 22, 23, 24,
    24, 25, 26, 26, 27, 27, 28, 29, 29, 30, 30, 30, 31, 32, 32, 33,
    33, 33, 34, 34, 35, 35, 35, 36, 36, 36, 37, 37, 37, 38, 38, 63,
)  # fmt: skip


@pytest.mark.parametrize(("state", "ranges"), TABLE_9_44.items())
def test_the_lps_ranges_are_table_9_44s(state: int, ranges: tuple[int, ...]) -> None:
    assert RANGE_LPS[state] == ranges


def test_the_lps_ranges_shrink_with_the_state_and_grow_with_the_range() -> None:
    assert len(RANGE_LPS) == 64
    for row, below in zip(RANGE_LPS[1:63], RANGE_LPS[:62], strict=True):
        assert all(a <= b for a, b in zip(row, below, strict=True))
        assert list(row) == sorted(row)


def test_the_lps_transitions_are_table_9_45s() -> None:
    assert TRANS_LPS == TABLE_9_45


def held_by(pattern: bytes, names: str) -> bool:
    """Whether one of Debian's shared libraries matching `names` holds `pattern`'s bytes."""
    paths = sorted(glob.glob(f"/usr/lib/*/{names}"))
    assert paths, f"no {names} (apt-get install libde265-examples libopenh264-7; see .ci/run)"
    return any(pattern in Path(path).read_bytes() for path in paths)


def test_the_tables_are_byte_for_byte_those_of_two_decoders_nobody_here_wrote() -> None:
    # libde265 (HEVC's CABAC has the same tables, H.265 Tables 9-52 and 9-53) and Cisco's
    # OpenH264 each keep rangeTabLPS as 64 rows of 4 bytes; libde265 keeps transIdxLPS too.
    # (Should a new release keep them otherwise, this fails with our tables still right:
    # compare them by hand with the standard's, then find them in the new layout.)
    ranges = bytes(value for row in RANGE_LPS for value in row)
    assert held_by(ranges, "libde265.so.*"), "rangeTabLPS differs from libde265's"
    assert held_by(ranges, "libopenh264.so.*"), "rangeTabLPS differs from OpenH264's"
    assert held_by(bytes(TRANS_LPS), "libde265.so.*"), "transIdxLPS differs from libde265's"


@pytest.mark.parametrize("state", range(63))
def test_each_decision_moves_the_state_as_table_9_45_says(state: int) -> None:
    for mps in (0, 1):
        coder = CabacWriter(BitWriter(), state, mps)
        coder.decision(mps)
        assert (coder.state, coder.mps) == (TRANS_MPS[state], mps)
        coder = CabacWriter(BitWriter(), state, mps)
        coder.decision(1 - mps)
        flipped = 1 - mps if state == 0 else mps  # the MPS turns only at state 0
        assert (coder.state, coder.mps) == (TABLE_9_45[state], flipped)


# 9.3.1.1, equation 9-5: preCtxState = Clip3(1, 126, ((m * Clip3(0, 51, SliceQPY)) >> 4) + n);
# up to 63 pStateIdx = 63 - preCtxState, valMPS 0; beyond, preCtxState - 64 and valMPS 1.
# mb_skip_flag's ctxIdx 11 with cabac_init_idc 0 has (m, n) = (23, 33) (Table 9-13).
@pytest.mark.parametrize(
    ("m", "n", "qp", "state"),
    [
        (23, 33, 26, (6, 1)),  # (598 >> 4) + 33 = 70: 70 - 64 = 6, MPS 1
        (23, 33, 0, (30, 0)),  # 33: 63 - 33 = 30, MPS 0
        (23, 33, 13, (12, 0)),  # (299 >> 4) + 33 = 51: 63 - 51 = 12, MPS 0
        (23, 33, 51, (42, 1)),  # (1173 >> 4) + 33 = 106: 42, MPS 1
        (23, 33, 60, (42, 1)),  # SliceQPY clipped to 51
        (-28, 127, 26, (17, 1)),  # (-728 >> 4) = -46 (an arithmetic shift): 81: 17, MPS 1
        (0, 0, 26, (62, 0)),  # clipped to 1: 63 - 1 = 62, MPS 0
        (0, 127, 26, (62, 1)),  # clipped to 126: 126 - 64 = 62, MPS 1
    ],
)
def test_a_contexts_initial_state_is_equation_9_5s(
    m: int, n: int, qp: int, state: tuple[int, int]
) -> None:
    assert context_state(m, n, qp) == state


def test_two_skipped_macroblocks_at_qp_26_code_as_worked_by_hand() -> None:
    # State (6, MPS 1); codILow 0, codIRange 510, firstBitFlag 1.
    # mb_skip_flag 1 (the MPS): qCodIRangeIdx (510 >> 6) & 3 = 3, rangeLPS 175: range 335;
    #   state 7; no renormalisation.
    # end_of_slice_flag 0: range 333; no renormalisation.
    # mb_skip_flag 1: index (333 >> 6) & 3 = 1, rangeLPS 122: range 211; state 8; RenormE
    #   once: low 0 < 256, PutBit(0) with firstBitFlag set writes nothing; range 422.
    # end_of_slice_flag 1: range 420, low 0 + 420 = 420, then EncodeFlush: range 2 and
    #   RenormE: 420 is in [256, 512): outstanding 1, low 328; again: outstanding 2, low 144;
    #   144 < 256: PutBit(0) writes 0 and the outstanding 1 1, low 288; [256, 512):
    #   outstanding 1, low 64; PutBit(0): 0 1, low 128; PutBit(0): 0, low 256; [256, 512):
    #   outstanding 1, low 0, range 256. PutBit((0 >> 9) & 1 = 0): 0 1; then
    #   WriteBits(((0 >> 7) & 3) | 1 = 1, 2): 01, whose 1 is the rbsp_stop_one_bit.
    assert coded(6, 1, [1, 1]) == "011" + "01" + "0" + "01" + "01"


def test_a_skipped_macroblock_at_qp_0_codes_its_lps_as_worked_by_hand() -> None:
    # State (30, MPS 0): mb_skip_flag 1 is the least probable symbol.
    # rangeLPS[30][3] = 50: range 510 - 50 = 460; LPS: low 460, range 50, state 23.
    # RenormE: three times in [256, 512): outstanding 3, low 96, range 400.
    # end_of_slice_flag 1: range 398, low 494; EncodeFlush, range 2: four more times in
    # [256, 512) (outstanding 7, low 224, range 32); 224 < 256: PutBit(0), the first bit,
    # writes nothing but the seven outstanding 1s; low 448: [256, 512) twice (outstanding
    # 2, low 256, range 256). PutBit((256 >> 9) & 1 = 0): 0 1 1; WriteBits((2 & 3) | 1, 2): 11.
    assert coded(30, 0, [1]) == "1111111" + "011" + "11"


@given(
    st.integers(0, 62),
    st.integers(0, 1),
    st.lists(st.integers(0, 1), min_size=1, max_size=300),
)
def test_the_decoder_of_9_3_3_2_reads_back_every_bin(state: int, mps: int, bins: list[int]) -> None:
    bits = coded(state, mps, bins)
    # The decoder reads every bit the coder wrote and no more: the last, a 1, is the
    # rbsp_stop_one_bit (9.3.4.5), and the slice's trailing bits follow it.
    assert decoded(bits, state, mps) == (bins, len(bits))
    assert bits.endswith("1")


def test_a_long_run_walks_every_state_and_still_decodes() -> None:
    # 1s from (30, MPS 0) fall as LPS to state 0, where MPS flips to 1, then climb as MPS to
    # 62: every row of Table 9-44 in the path, as a skipped picture at QP 0 goes.
    bins = [1] * 200
    bits = coded(30, 0, bins)
    assert decoded(bits, 30, 0) == (bins, len(bits))


def test_a_flipped_bit_decodes_to_other_bins() -> None:
    bins = [1, 0, 1, 1, 0, 0, 1, 1, 1, 0, 1, 0, 0, 1]
    bits = coded(6, 1, bins)
    # Every bit but the last: that is the rbsp_stop_one_bit, which the slice's syntax reads,
    # not the arithmetic decoder.
    for index in range(len(bits) - 1):
        flipped = bits[:index] + str(1 - int(bits[index])) + bits[index + 1 :]
        assert decoded(flipped, 6, 1) != (bins, len(bits)), index
