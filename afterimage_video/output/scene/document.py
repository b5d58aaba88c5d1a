"""The glTF JSON of a sequence and the binary buffer it points into.

One quad mesh a image (they share the vertices; each has its own unlit material and PNG
texture), one node a quad under one root node, and one animation "sequence" whose channels
set each quad node's KHR_node_visibility `visible` through KHR_animation_pointer, STEP
interpolated, bool values as unsigned bytes (both extensions' specifications). Textures
are sampled NEAREST without mipmaps and clamped, so that a texel stays a texel; the PNGs
are the stills' own bytes. Engines that lack the visibility extension find the same
segments in the root node's extras.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from afterimage_video.output.scene.geometry import Quad
from afterimage_video.output.scene.keys import Keys, float32_seconds

NEAREST = 9728
CLAMP_TO_EDGE = 33071
FLOAT = 5126
UNSIGNED_BYTE = 5121
UNSIGNED_SHORT = 5123
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
VISIBILITY = "KHR_node_visibility"
POINTER = "KHR_animation_pointer"
UNLIT = "KHR_materials_unlit"
ROOT_NAME = "afterimage"  # the root node: engines find the segments in its extras
SCENE_NAME = "afterimage scene"


@dataclass
class Buffer:
    """The binary buffer as it is filled: views appended on 4-byte boundaries (every
    accessor's component size divides 4), and the glTF's bufferViews describing them."""

    data: bytearray = field(default_factory=bytearray)
    views: list[dict[str, Any]] = field(default_factory=list)

    def add(self, payload: bytes, target: int | None = None) -> int:
        self.data.extend(b"\0" * (-len(self.data) % 4))
        view: dict[str, Any] = {
            "buffer": 0,
            "byteOffset": len(self.data),
            "byteLength": len(payload),
        }
        if target is not None:
            view["target"] = target
        self.data.extend(payload)
        self.views.append(view)
        return len(self.views) - 1

    def padded(self) -> bytes:
        return bytes(self.data) + b"\0" * (-len(self.data) % 4)


def _accessor(
    view: int, component: int, count: int, kind: str, values: Any = None
) -> dict[str, Any]:
    accessor: dict[str, Any] = {
        "bufferView": view,
        "componentType": component,
        "count": count,
        "type": kind,
    }
    if values is not None:  # min and max as the stored numbers: single precision, exactly
        array = np.asarray(values).reshape(count, -1)
        accessor["min"] = [v.item() for v in array.min(axis=0)]
        accessor["max"] = [v.item() for v in array.max(axis=0)]
    return accessor


def _quad_arrays(quad: Quad) -> dict[str, np.ndarray[Any, Any]]:
    """Corners counter-clockwise seen from the viewer; glTF's UV origin is the image's
    top-left corner."""
    x, y = quad.width_m / 2, quad.height_m / 2
    return {
        "POSITION": np.array([[-x, -y, 0], [x, -y, 0], [x, y, 0], [-x, y, 0]], dtype="<f4"),
        "NORMAL": np.array([[0, 0, 1]] * 4, dtype="<f4"),
        "TEXCOORD_0": np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype="<f4"),
        "indices": np.array([0, 1, 2, 0, 2, 3], dtype="<u2"),
    }


@dataclass(frozen=True)
class SceneParts:
    """What the document is made of: the images' PNGs in the order of their quads, the quad,
    the animation keys, the root's extras and the generator's name."""

    pngs: Mapping[str, bytes]
    quad: Quad
    keys: Keys
    extras: Mapping[str, Any]
    generator: str


def _vertex_accessors(buffer: Buffer, quad: Quad) -> tuple[dict[str, int], int, list[Any]]:
    accessors: list[dict[str, Any]] = []
    attributes: dict[str, int] = {}
    arrays = _quad_arrays(quad)
    for name in ("POSITION", "NORMAL", "TEXCOORD_0"):
        array = arrays[name]
        view = buffer.add(array.tobytes(), ARRAY_BUFFER)
        kind = "VEC3" if array.shape[1] == 3 else "VEC2"
        bounds = array if name == "POSITION" else None  # POSITION must have them
        attributes[name] = len(accessors)
        accessors.append(_accessor(view, FLOAT, len(array), kind, bounds))
    view = buffer.add(arrays["indices"].tobytes(), ELEMENT_ARRAY_BUFFER)
    accessors.append(_accessor(view, UNSIGNED_SHORT, 6, "SCALAR"))
    return attributes, len(accessors) - 1, accessors


def _animation(buffer: Buffer, accessors: list[Any], keys: Keys, nodes: dict[str, int]) -> Any:
    """One channel a quad node, each with its own sampler over the shared key times."""
    times = float32_seconds(keys.times)
    accessors.append(_accessor(buffer.add(times.tobytes()), FLOAT, len(times), "SCALAR", times))
    time_accessor = len(accessors) - 1
    channels, samplers = [], []
    for image, node in nodes.items():
        values = np.array(keys.visible[image], dtype="u1")
        accessors.append(
            _accessor(buffer.add(values.tobytes()), UNSIGNED_BYTE, len(values), "SCALAR")
        )
        samplers.append(
            {"input": time_accessor, "output": len(accessors) - 1, "interpolation": "STEP"}
        )
        pointer = f"/nodes/{node}/extensions/{VISIBILITY}/visible"
        target = {"path": "pointer", "extensions": {POINTER: {"pointer": pointer}}}
        channels.append({"sampler": len(samplers) - 1, "target": target})
    return {"name": "sequence", "channels": channels, "samplers": samplers}


def scene_document(parts: SceneParts, embed: bool) -> tuple[dict[str, Any], bytes]:
    """The glTF JSON and its buffer. `embed`: images as data URIs (a .gltf) rather than
    buffer views (a .glb), and the buffer's URI is the container's to set."""
    buffer = Buffer()
    attributes, indices, accessors = _vertex_accessors(buffer, parts.quad)
    names = list(parts.pngs)
    nodes = {name: k + 1 for k, name in enumerate(names)}  # node 0 is the root
    first = parts.keys.visible
    images: list[dict[str, Any]] = []
    for name in names:
        if embed:
            from base64 import b64encode

            uri = "data:image/png;base64," + b64encode(parts.pngs[name]).decode("ascii")
            images.append({"name": name, "uri": uri})
        else:
            view = buffer.add(parts.pngs[name])
            images.append({"name": name, "bufferView": view, "mimeType": "image/png"})
    animation = _animation(buffer, accessors, parts.keys, nodes)
    quad_nodes = [
        {
            "name": name,
            "mesh": k,
            "translation": [0.0, 0.0, -parts.quad.distance_m],
            "extensions": {VISIBILITY: {"visible": bool(first[name][0])}},
        }
        for k, name in enumerate(names)
    ]
    root = {"name": ROOT_NAME, "children": list(nodes.values()), "extras": dict(parts.extras)}
    document: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": parts.generator},
        "extensionsUsed": sorted([POINTER, UNLIT, VISIBILITY]),
        "scene": 0,
        "scenes": [{"name": SCENE_NAME, "nodes": [0]}],
        "nodes": [root, *quad_nodes],
        "meshes": [
            {
                "name": name,
                "primitives": [{"attributes": attributes, "indices": indices, "material": k}],
            }
            for k, name in enumerate(names)
        ],
        "materials": [
            {
                "name": name,
                "pbrMetallicRoughness": {
                    "baseColorTexture": {"index": k},
                    "metallicFactor": 0.0,
                    "roughnessFactor": 1.0,
                },
                "extensions": {UNLIT: {}},
            }
            for k, name in enumerate(names)
        ],
        "textures": [{"sampler": 0, "source": k} for k in range(len(names))],
        "samplers": [
            {
                "magFilter": NEAREST,
                "minFilter": NEAREST,
                "wrapS": CLAMP_TO_EDGE,
                "wrapT": CLAMP_TO_EDGE,
            }
        ],
        "images": images,
        "animations": [animation],
        "accessors": accessors,
        "bufferViews": buffer.views,
    }
    data = buffer.padded()
    document["buffers"] = [{"byteLength": len(data)}]
    return document, data
