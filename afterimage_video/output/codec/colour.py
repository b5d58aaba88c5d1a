"""RGB to Y'CbCr as the BT.709 matrix defines it, written down once for every YUV writer.

The stills are 8-bit RGB whose values mean what sRGB's do; a YUV file carries
them as limited-range BT.709 Y'CbCr (luma 16..235 at 8 bits, 64..940 at 10)
and tags them so (BT.709 primaries and matrix, the sRGB transfer: the values
are the stills' own, not re-encoded for a camera's curve). A QuickTime file
says BT.709 for the transfer instead (:data:`MOV_TRANSFER`): its nclc table
and ProRes's frame header (SMPTE RDD 36) define no sRGB code, and a Rec. 709
timeline takes BT.709-tagged values as they are (see docs/conformance.md). Greys have no
chroma, so they survive whatever matrix a player assumes; at 10 bits an 8-bit
grey is coded to within 0.15/255 and decodes back to itself.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from afterimage_video.arrays import RGB

KR, KB = 0.2126, 0.0722  # BT.709 luma weights
BAND_ROWS = 64  # bands keep the float work small at 4K; even, for whole 2 x 2 chroma blocks
# (horizontal, vertical) chroma subsampling of each layout
SUBSAMPLING = {"420": (2, 2), "422": (2, 1), "444": (1, 1)}
# ffmpeg's names of the tags written into every YUV file (through a setparams filter:
# some encoders ignore -color_primaries-style output options)
TAGS = {"color_primaries": "bt709", "color_trc": "iec61966-2-1", "colorspace": "bt709"}
# The transfer of a .mov: 1 (BT.709), the one code for SDR video that QuickTime's nclc
# table and ProRes's frame header both define (13, sRGB, is in neither).
MOV_TRANSFER = "bt709"


def setparams_filter(rgb: bool = False, transfer: str = TAGS["color_trc"]) -> str:
    """The filter that tags the frames; RGB frames have no matrix (their space is 'gbr')."""
    tags = dict(TAGS, color_trc=transfer)
    tags = dict(tags, colorspace="gbr") if rgb else tags
    fields = [f"{name}={value}" for name, value in tags.items()]
    fields.append("range=pc" if rgb else "range=tv")
    return "setparams=" + ":".join(fields)


def ycbcr_planes(image: RGB, bits: int, layout: str) -> bytes:
    """The image as planar limited-range BT.709 Y'CbCr, rounded half up.

    `bits` 8 gives bytes; more gives little-endian 16-bit words (yuv4xxp10le).
    Chroma is the mean of each subsampled block (sizes must divide).
    """
    height = image.shape[0]
    bands = [
        ycbcr_band(image[top : top + BAND_ROWS], bits, layout)
        for top in range(0, height, BAND_ROWS)
    ]
    return b"".join(b"".join(band[plane] for band in bands) for plane in range(3))


def ycbcr_band(rows: RGB, bits: int, layout: str) -> tuple[bytes, bytes, bytes]:
    """One band of rows as its three planes (see :func:`ycbcr_planes`)."""
    rgb = rows.astype(np.float32) / 255
    red, green, blue = rgb[:, :, 0], rgb[:, :, 1], rgb[:, :, 2]
    luma = KR * red + (1 - KR - KB) * green + KB * blue
    across, down = SUBSAMPLING[layout]
    height, width = luma.shape

    def block_mean(plane: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
        blocks = plane.reshape(height // down, down, width // across, across)
        means: np.ndarray[Any, Any] = blocks.mean((1, 3))
        return means

    cb = block_mean(blue - luma) / (2 * (1 - KB))
    cr = block_mean(red - luma) / (2 * (1 - KR))
    scale = 1 << (bits - 8)
    dtype = np.uint8 if bits == 8 else np.dtype("<u2")
    y_plane, cb_plane, cr_plane = (
        np.floor(plane * scale + 0.5).astype(dtype).tobytes()
        for plane in (16 + 219 * luma, 128 + 224 * cb, 128 + 224 * cr)
    )
    return y_plane, cb_plane, cr_plane


def gbr_planes(image: RGB) -> bytes:
    """The image as planar 8-bit G, B, R (ffmpeg's gbrp): the same values, reordered."""
    return b"".join(np.ascontiguousarray(image[:, :, channel]).tobytes() for channel in (1, 2, 0))
