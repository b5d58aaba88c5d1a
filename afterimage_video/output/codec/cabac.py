"""CABAC's arithmetic coder, as much of it as a P slice of skipped macroblocks needs.

Just what :func:`afterimage_video.output.codec.h264.skip_slice` writes after
the slice header's plain fields (:class:`~afterimage_video.output.codec.nal.BitWriter`)
where the picture parameter set asks for CABAC: one ``mb_skip_flag`` and one
``end_of_slice_flag`` a macroblock. The coder follows the encoding process of
H.264 clause 9.3.4 (InitEncoder, EncodeDecision, RenormE, PutBit,
EncodeTerminate, EncodeFlush) step by step; the tables are the standard's. A
decoder run over what it writes checks it (see
:func:`afterimage_video.output.writers.mp4.check_repeats`).
"""

from __future__ import annotations

from afterimage_video.output.codec.nal import BitWriter

# Table 9-44: codIRangeLPS by pStateIdx (rows) and qCodIRangeIdx (columns).
RANGE_LPS = (
    (128, 176, 208, 240), (128, 167, 197, 227), (128, 158, 187, 216), (123, 150, 178, 205),
    (116, 142, 169, 195), (111, 135, 160, 185), (105, 128, 152, 175), (100, 122, 144, 166),
    (95, 116, 137, 158), (90, 110, 130, 150), (85, 104, 123, 142), (81, 99, 117, 135),
    (77, 94, 111, 128), (73, 89, 105, 122), (69, 85, 100, 116), (66, 80, 95, 110),
    (62, 76, 90, 104), (59, 72, 86, 99), (56, 69, 81, 94), (53, 65, 77, 89),
    (51, 62, 73, 85), (48, 59, 69, 80), (46, 56, 66, 76), (43, 53, 63, 72),
    (41, 50, 59, 69), (39, 48, 56, 65), (37, 45, 54, 62), (35, 43, 51, 59),
    (33, 41, 48, 56), (32, 39, 46, 53), (30, 37, 43, 50), (29, 35, 41, 48),
    (27, 33, 39, 45), (26, 31, 37, 43), (24, 30, 35, 41), (23, 28, 33, 39),
    (22, 27, 32, 37), (21, 26, 30, 35), (20, 24, 29, 33), (19, 23, 27, 31),
    (18, 22, 26, 30), (17, 21, 25, 28), (16, 20, 23, 27), (15, 19, 22, 25),
    (14, 18, 21, 24), (14, 17, 20, 23), (13, 16, 19, 22), (12, 15, 18, 21),
    (12, 14, 17, 20), (11, 14, 16, 19), (11, 13, 15, 18), (10, 12, 15, 17),
    (10, 12, 14, 16), (9, 11, 13, 15), (9, 11, 12, 14), (8, 10, 12, 14),
    (8, 9, 11, 13), (7, 9, 11, 12), (7, 9, 10, 12), (7, 8, 10, 11),
    (6, 8, 9, 11), (6, 7, 9, 10), (6, 7, 8, 9), (2, 2, 2, 2),
)  # fmt: skip
# Table 9-45: the state after a least probable symbol (after the most probable: one up, to 62).
TRANS_LPS = (
    0, 0, 1, 2, 2, 4, 4, 5, 6, 7, 8, 9, 9, 11, 11, 12, 13, 13, 15, 15, 16, 16, 18, 18,
    19, 19, 21, 21, 22, 22, 23, 24, 24, 25, 26, 26, 27, 27, 28, 29, 29, 30, 30, 30, 31, 32,
    32, 33, 33, 33, 34, 34, 35, 35, 35, 36, 36, 36, 37, 37, 37, 38, 38, 63,
)  # fmt: skip
HIGHEST_MPS_STATE = 62


def context_state(m: int, n: int, slice_qp: int) -> tuple[int, int]:
    """A context's (pStateIdx, valMPS) at the start of a slice (9.3.1.1)."""
    pre = max(1, min(126, ((m * max(0, min(51, slice_qp))) >> 4) + n))
    return (63 - pre, 0) if pre <= 63 else (pre - 64, 1)


class CabacWriter:
    """The arithmetic coder of 9.3.4, writing into a BitWriter at a byte boundary, with one
    context (all a skipped picture codes), and terminating bins."""

    def __init__(self, out: BitWriter, state: int, mps: int) -> None:
        self.out = out
        self.low = 0
        self.range = 510
        self.first_bit = True
        self.outstanding = 0
        self.state = state
        self.mps = mps

    def _put_bit(self, bit: int) -> None:
        if self.first_bit:
            self.first_bit = False
        else:
            self.out.bits(bit, 1)
        if self.outstanding:
            count = self.outstanding
            self.out.bits(0 if bit else (1 << count) - 1, count)
            self.outstanding = 0

    def _renormalise(self) -> None:
        while self.range < 256:
            if self.low < 256:
                self._put_bit(0)
            elif self.low >= 512:
                self.low -= 512
                self._put_bit(1)
            else:
                self.low -= 256
                self.outstanding += 1
            self.range <<= 1
            self.low <<= 1

    def decision(self, bin_value: int) -> None:
        lps = RANGE_LPS[self.state][(self.range >> 6) & 3]
        self.range -= lps
        if bin_value != self.mps:
            self.low += self.range
            self.range = lps
            if self.state == 0:
                self.mps = 1 - self.mps
            self.state = TRANS_LPS[self.state]
        else:
            self.state = min(self.state + 1, HIGHEST_MPS_STATE)
        self._renormalise()

    def terminate(self, bin_value: int) -> None:
        """A terminating bin; 1 ends the slice, its last bit being the rbsp_stop_one_bit."""
        self.range -= 2
        if not bin_value:
            self._renormalise()
            return
        self.low += self.range
        self.range = 2
        self._renormalise()
        self._put_bit((self.low >> 9) & 1)
        self.out.bits(((self.low >> 7) & 3) | 1, 2)
