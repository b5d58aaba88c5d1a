"""The bit writer and reader of the H.264 and HEVC syntax, against the standards' own tables:
fixed-width fields, Exp-Golomb codes (H.264 clause 9.1, Tables 9-2 and 9-3; HEVC 9.2 is the
same code), and the emulation prevention of NAL units (7.3.1, 7.4.1)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from afterimage_video.errors import InternalError
from afterimage_video.output.codec.nal import BitReader, BitWriter, overwrite_bits, to_nal, to_rbsp


def written(out: BitWriter) -> str:
    """What a BitWriter holds, as a string of 0s and 1s."""
    return format(out.value, f"0{out.count}b") if out.count else ""


def ue_bits(value: int) -> str:
    out = BitWriter()
    out.ue(value)
    return written(out)


def se_bits(value: int) -> str:
    out = BitWriter()
    out.se(value)
    return written(out)


# Table 9-2: the bit strings of codeNum 0..15 (prefix, the 1, then the suffix xi).
TABLE_9_2 = {
    0: "1",
    1: "010",
    2: "011",
    3: "00100",
    4: "00101",
    5: "00110",
    6: "00111",
    7: "0001000",
    8: "0001001",
    13: "0001110",
    14: "0001111",
    15: "000010000",
    30: "000011111",
    31: "00000100000",
}
# Table 9-3: se(v)'s value of codeNum k is (-1)**(k + 1) * Ceil(k / 2).
TABLE_9_3 = {0: 0, 1: 1, 2: -1, 3: 2, 4: -2, 5: 3, 6: -3, 13: 7, 14: -7, 30: -15, 31: 16}


@pytest.mark.parametrize(("code_num", "bits"), TABLE_9_2.items())
def test_ue_writes_table_9_2(code_num: int, bits: str) -> None:
    assert ue_bits(code_num) == bits


@pytest.mark.parametrize(("code_num", "value"), TABLE_9_3.items())
def test_se_writes_the_code_num_of_table_9_3(code_num: int, value: int) -> None:
    assert se_bits(value) == TABLE_9_2[code_num]


def test_a_large_code_num_has_as_many_leading_zeros_as_suffix_bits() -> None:
    # 9.1: codeNum = 2**leadingZeroBits - 1 + read_bits(leadingZeroBits).
    bits = ue_bits(2**20 - 1 + 12345)
    assert bits == "0" * 20 + "1" + format(12345, "020b")


def test_fixed_width_fields_are_written_most_significant_bit_first() -> None:
    out = BitWriter()
    out.bits(0x41, 8)  # a NAL header: forbidden_zero_bit 0, nal_ref_idc 2, type 1
    out.bits(0b101, 3)
    out.bits(0, 2)
    assert written(out) == "01000001" + "101" + "00"


def test_fill_pads_to_the_byte_with_ones_or_zeros() -> None:
    ones, zeros = BitWriter(), BitWriter()
    for out, bit in ((ones, 1), (zeros, 0)):
        out.bits(0b101, 3)
        out.fill(bit)
        out.fill(bit)  # at a boundary: nothing more
    assert written(ones) == "10111111"
    assert written(zeros) == "10100000"
    assert ones.to_bytes() == b"\xbf"


def test_bits_ending_between_bytes_are_refused() -> None:
    out = BitWriter()
    out.bits(1, 3)
    with pytest.raises(ValueError, match="between bytes"):
        out.to_bytes()


@given(st.lists(st.integers(0, 2**24), min_size=1, max_size=20))
def test_the_reader_reads_back_every_exp_golomb_code(values: list[int]) -> None:
    out = BitWriter()
    for value in values:
        out.ue(value)
    out.bits(1, 1)
    out.fill(0)
    reader = BitReader(out.to_bytes())
    assert [reader.exp_golomb() for _ in values] == values
    assert reader.bits(1) == 1


def test_the_reader_refuses_to_read_past_the_end() -> None:
    reader = BitReader(b"\x00")
    with pytest.raises(InternalError, match="ends early"):
        reader.exp_golomb()


def test_overwrite_bits_changes_those_bits_alone() -> None:
    data = bytearray(b"\xff\x00\xff")
    overwrite_bits(data, 6, 0b0110, 4)  # bits 6..9: the last two of byte 0, first two of 1
    assert data == bytearray([0b11111101, 0b10000000, 0xFF])
    overwrite_bits(data, 6, 0b10110, 4)  # modulo 2**4: 0b0110 again
    assert data == bytearray([0b11111101, 0b10000000, 0xFF])


# 7.4.1: within a NAL unit, 0x000000, 0x000001, 0x000002 and 0x000003 never follow two
# zero bytes as they are: an emulation_prevention_three_byte goes in between.
EMULATION = {
    b"\x00\x00\x00": b"\x00\x00\x03\x00",
    b"\x00\x00\x01": b"\x00\x00\x03\x01",
    b"\x00\x00\x02": b"\x00\x00\x03\x02",
    b"\x00\x00\x03": b"\x00\x00\x03\x03",
    b"\x00\x00\x04": b"\x00\x00\x04",
    b"\x65\x00\x00\x00\x00\x01": b"\x65\x00\x00\x03\x00\x00\x03\x01",
    b"\x00\x01\x00\x00\x05": b"\x00\x01\x00\x00\x05",
}


@pytest.mark.parametrize(("rbsp", "nal"), EMULATION.items())
def test_emulation_prevention_as_7_4_1_gives_it(rbsp: bytes, nal: bytes) -> None:
    assert to_nal(rbsp) == nal
    assert to_rbsp(nal) == rbsp


@given(st.binary(max_size=64).map(lambda data: data + b"\x80"))  # an RBSP ends in its stop bit
def test_no_start_code_is_left_inside_a_unit(rbsp: bytes) -> None:
    nal = to_nal(rbsp)
    assert to_rbsp(nal) == rbsp
    for pattern in (b"\x00\x00\x00", b"\x00\x00\x01", b"\x00\x00\x02"):
        assert pattern not in nal
