"""NAL units and their bits, as H.264 and HEVC both frame them.

An Annex B byte stream is NAL units behind start codes. A unit's payload (its
RBSP) has emulation prevention bytes inserted wherever it would otherwise hold
a start code; fields are read and written in it bit by bit, most significant
first, fixed-width or Exp-Golomb (ue(v), se(v)). The codecs' own syntax is in
:mod:`~afterimage_video.output.codec.h264` and :mod:`~afterimage_video.output.codec.hevc`.
"""

from __future__ import annotations

from collections.abc import Iterable

from afterimage_video.errors import InternalError

START_CODE = b"\x00\x00\x00\x01"


def split_nal_units(stream: bytes) -> list[bytes]:
    """NAL units of an Annex B byte stream, start codes removed."""
    starts: list[int] = []
    position = stream.find(b"\x00\x00\x01")
    while position != -1:
        starts.append(position + 3)
        position = stream.find(b"\x00\x00\x01", position + 3)
    units = []
    for index, start in enumerate(starts):
        end = starts[index + 1] - 3 if index + 1 < len(starts) else len(stream)
        unit = stream[start:end]
        if index + 1 < len(starts):
            unit = unit.rstrip(b"\x00")  # the leading zero of a 4-byte start code
        if unit:
            units.append(unit)
    return units


def annex_b(units: Iterable[bytes]) -> bytes:
    return b"".join(START_CODE + unit for unit in units)


def to_rbsp(nal: bytes) -> bytes:
    """Remove emulation prevention bytes (0x000003 -> 0x0000)."""
    out = bytearray()
    zeros = 0
    for byte in nal:
        if zeros >= 2 and byte == 3:
            zeros = 0
            continue
        out.append(byte)
        zeros = zeros + 1 if byte == 0 else 0
    return bytes(out)


def overwrite_bits(rbsp: bytearray, start: int, value: int, width: int) -> None:
    """Write `value` (modulo 2**width) as `width` bits from bit `start` on, in place: a
    slice header's frame_num (H.264) or picture order count (HEVC) rewritten for a copy."""
    value %= 1 << width
    for offset in range(width):
        bit = (value >> (width - 1 - offset)) & 1
        index, shift = divmod(start + offset, 8)
        mask = 1 << (7 - shift)
        rbsp[index] = (rbsp[index] | mask) if bit else (rbsp[index] & ~mask)


def to_nal(rbsp: bytes) -> bytes:
    """Insert emulation prevention bytes so that no start code appears inside a unit."""
    out = bytearray()
    zeros = 0
    for byte in rbsp:
        if zeros >= 2 and byte <= 3:
            out.append(3)
            zeros = 0
        out.append(byte)
        zeros = zeros + 1 if byte == 0 else 0
    return bytes(out)


class BitReader:
    """Bits read most significant first: fixed-width fields and ue(v)."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.position = 0

    def bits(self, count: int) -> int:
        value = 0
        for _ in range(count):
            if self.position >= 8 * len(self.data):
                message = "a NAL unit's header ends early"
                raise InternalError(message)
            byte = self.data[self.position >> 3]
            value = (value << 1) | ((byte >> (7 - (self.position & 7))) & 1)
            self.position += 1
        return value

    def exp_golomb(self) -> int:
        zeros = 0
        while self.bits(1) == 0:
            zeros += 1
        return (1 << zeros) - 1 + self.bits(zeros)


def bits_between(rbsp: bytes, start: int, end: int) -> int:
    """Bits start..end (end not included) of `rbsp`, as one number."""
    total = 8 * len(rbsp)
    return (int.from_bytes(rbsp, "big") >> (total - end)) & ((1 << (end - start)) - 1)


def stop_bit_position(rbsp: bytes) -> int:
    """Where an RBSP's rbsp_stop_one_bit is: its last bit set."""
    body = rbsp.rstrip(b"\x00")
    return 8 * len(body) - 1 - ((body[-1] & -body[-1]).bit_length() - 1)


class BitWriter:
    """Bits written most significant first, as H.264's and HEVC's syntax read them."""

    def __init__(self) -> None:
        self.value = 0
        self.count = 0

    def bits(self, value: int, count: int) -> None:
        self.value = (self.value << count) | value
        self.count += count

    def ue(self, value: int) -> None:
        """ue(v): Exp-Golomb, value + 1 in binary after as many zeros as it has bits but one."""
        code = value + 1
        self.bits(code, 2 * code.bit_length() - 1)

    def se(self, value: int) -> None:
        """se(v): 1, -1, 2, -2, ... as ue 1, 2, 3, 4, ..."""
        self.ue(2 * value - 1 if value > 0 else -2 * value)

    def fill(self, bit: int) -> None:
        """Bits of one value up to the next byte boundary."""
        pad = -self.count % 8
        self.bits((1 << pad) - 1 if bit else 0, pad)

    def to_bytes(self) -> bytes:
        if self.count % 8:
            message = "the bits end between bytes"
            raise ValueError(message)
        return self.value.to_bytes(self.count // 8, "big")
