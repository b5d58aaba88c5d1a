"""Reading a written glTF scene back as a glTF reader would, from the bytes alone: the GLB
container's chunks (or the .gltf's data URIs), accessors as arrays, images as PNG bytes. Written
from the glTF 2.0 specification (Sections 3.6, 4.4), not from the writer."""

from __future__ import annotations

import base64
import json
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

COMPONENTS = {5121: "u1", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


@dataclass(frozen=True)
class Scene:
    json: dict[str, Any]
    buffer: bytes

    def view(self, index: int) -> bytes:
        view = self.json["bufferViews"][index]
        start = view.get("byteOffset", 0)
        return self.buffer[start : start + view["byteLength"]]

    def accessor(self, index: int) -> np.ndarray:
        accessor = self.json["accessors"][index]
        dtype = np.dtype(COMPONENTS[accessor["componentType"]])
        width = WIDTHS[accessor["type"]]
        data = self.view(accessor["bufferView"])
        start = accessor.get("byteOffset", 0)
        count = accessor["count"] * width
        values = np.frombuffer(data, dtype=dtype, count=count, offset=start)
        return values.reshape(accessor["count"], width) if width > 1 else values

    def image_png(self, name: str) -> bytes:
        (image,) = [image for image in self.json["images"] if image.get("name") == name]
        if "uri" in image:
            return base64.b64decode(image["uri"].split(",", 1)[1])
        assert image["mimeType"] == "image/png"
        return self.view(image["bufferView"])

    def node(self, name: str) -> tuple[int, dict[str, Any]]:
        (found,) = [(k, n) for k, n in enumerate(self.json["nodes"]) if n.get("name") == name]
        return found


def read_scene(path: Path) -> Scene:
    data = path.read_bytes()
    if path.suffix == ".gltf":
        document = json.loads(data)
        (buffer,) = document["buffers"]
        return Scene(document, base64.b64decode(buffer["uri"].split(",", 1)[1]))
    magic, version, length = struct.unpack_from("<III", data, 0)
    assert (magic, version, length) == (0x46546C67, 2, len(data))
    json_length, json_kind = struct.unpack_from("<II", data, 12)
    assert json_kind == 0x4E4F534A and json_length % 4 == 0
    document = json.loads(data[20 : 20 + json_length])
    bin_at = 20 + json_length
    bin_length, bin_kind = struct.unpack_from("<II", data, bin_at)
    assert bin_kind == 0x004E4942 and bin_at + 8 + bin_length == len(data)
    buffer = data[bin_at + 8 : bin_at + 8 + bin_length]
    assert document["buffers"] == [{"byteLength": len(buffer)}]
    return Scene(document, buffer)
