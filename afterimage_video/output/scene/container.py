"""A glTF document as bytes: the binary container (.glb) or JSON with the buffer embedded.

GLB (glTF 2.0, Section 4.4): a 12-byte header ("glTF", version 2, total length), then a
JSON chunk padded with spaces and a BIN chunk padded with zeros, each to 4 bytes. A .gltf
holds the buffer as a base64 data URI, so that either is one self-contained file.
"""

from __future__ import annotations

import base64
import json
import struct
from typing import Any

GLB_MAGIC = 0x46546C67  # "glTF"
GLB_VERSION = 2
JSON_CHUNK = 0x4E4F534A  # "JSON"
BIN_CHUNK = 0x004E4942  # "BIN\0"


def json_bytes(document: dict[str, Any]) -> bytes:
    """Compact UTF-8 JSON, keys in the order built: the same scene gives the same bytes."""
    return json.dumps(document, separators=(",", ":"), ensure_ascii=False).encode("utf-8")


def _chunk(kind: int, payload: bytes, pad: bytes) -> bytes:
    payload += pad * (-len(payload) % 4)
    return struct.pack("<II", len(payload), kind) + payload


def glb_bytes(document: dict[str, Any], buffer: bytes) -> bytes:
    chunks = _chunk(JSON_CHUNK, json_bytes(document), b" ") + _chunk(BIN_CHUNK, buffer, b"\0")
    return struct.pack("<III", GLB_MAGIC, GLB_VERSION, 12 + len(chunks)) + chunks


def gltf_bytes(document: dict[str, Any], buffer: bytes) -> bytes:
    embedded = dict(document)
    uri = "data:application/octet-stream;base64," + base64.b64encode(buffer).decode("ascii")
    embedded["buffers"] = [{"byteLength": len(buffer), "uri": uri}]
    return json_bytes(embedded)
