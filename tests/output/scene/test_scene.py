"""render -o scene.glb / .gltf: the timeline as a glTF scene, read back from its bytes (tests/
gltfread.py): the stills' PNGs as textures, one quad a image at the visual angle, the
animation's switches on the manifest's segment starts, the same segments in the root's extras."""

from __future__ import annotations

import io
import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from gltfread import Scene, read_scene
from PIL import Image

from afterimage_video.output.scene.geometry import quad_for
from afterimage_video.rendering.viewing import Viewing

WORD = ["--text", "hello", "--rules", "f6", "--seed", "1"]
# Two plays of a card, a bias, a trigger and a rest: every kind of segment, and images
# shown more than once.
LOOP = ["--bias-seconds", "0.5", "--trigger-seconds", "0.3", "--card-seconds", "0.2"]
LOOP += ["--rest-seconds", "0.4", "--loop", "2", "--fps", "24000/1001"]
NEAREST = 9728


def paper_degrees(pixels: int, dpi: float = 98, distance_cm: float = 60) -> float:
    """The visual angle of `pixels` on a display of `dpi` seen from `distance_cm`, from first
    principles: the length in cm, and the angle it subtends centred on the line of sight."""
    length_cm = pixels / dpi * 2.54
    return math.degrees(2 * math.atan(length_cm / 2 / distance_cm))


def test_the_papers_image_is_19_6_degrees_wide_and_0_345_m_at_one_metre() -> None:
    assert paper_degrees(800) == pytest.approx(19.6, rel=0.005)
    assert Viewing(Fraction(98), Fraction(60)).degrees(800) == pytest.approx(19.6, rel=0.005)
    quad = quad_for((800, 600), None, Fraction(1))
    assert quad.width_m == pytest.approx(0.345, rel=0.005)
    assert quad.degrees[0] == pytest.approx(paper_degrees(800), rel=1e-9)
    assert quad.degrees[1] == pytest.approx(paper_degrees(600), rel=1e-9)


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """scene.glb and embedded.gltf of the same sequence, their manifests and its stills."""
    from afterimage_video.cli.main import main

    folder = tmp_path_factory.mktemp("scene")
    for name in ("scene.glb", "embedded.gltf"):
        args = [*WORD, *LOOP, "--stills", str(folder / "stills"), "-o", str(folder / name)]
        assert main(["render", *args]) == 0
    return folder


def manifest(folder: Path) -> dict:
    return json.loads((folder / "scene.json").read_text())


def quad_names(scene: Scene) -> list[str]:
    (root,) = scene.json["scenes"][scene.json["scene"]]["nodes"]
    return [scene.json["nodes"][child]["name"] for child in scene.json["nodes"][root]["children"]]


@pytest.mark.parametrize("name", ["scene.glb", "embedded.gltf"])
def test_the_textures_are_the_stills_own_pngs(written: Path, name: str) -> None:
    scene = read_scene(written / name)
    assert sorted(quad_names(scene)) == ["bias", "card", "rest", "trigger-1"]
    for still in ("bias", "trigger-1"):
        png = scene.image_png(still)
        assert png == (written / "stills" / f"{still}.png").read_bytes()
        decoded = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
        stored = np.asarray(Image.open(written / "stills" / f"{still}.png").convert("RGB"))
        assert np.array_equal(decoded, stored)
    rest = np.asarray(Image.open(io.BytesIO(scene.image_png("rest"))).convert("RGB"))
    colours = np.unique(rest.reshape(-1, 3), axis=0)
    assert len(colours) == 3  # its grey, the crosshair's black and green


@pytest.mark.parametrize("name", ["scene.glb", "embedded.gltf"])
def test_the_animation_switches_on_the_manifests_segment_starts(written: Path, name: str) -> None:
    scene = read_scene(written / name)
    document = manifest(written)
    fps = Fraction(*document["fps_rational"])
    segments = document["segments"]
    assert [s["image"] for s in segments] == ["card", "bias", "trigger-1", "rest"] * 2
    starts = [Fraction(s["first_frame"]) / fps for s in segments]
    ends = Fraction(document["frame_count"]) / fps
    (animation,) = scene.json["animations"]
    assert len(animation["channels"]) == 4  # one a quad
    for channel in animation["channels"]:
        assert "node" not in channel["target"] and channel["target"]["path"] == "pointer"
        pointer = channel["target"]["extensions"]["KHR_animation_pointer"]["pointer"]
        _, nodes, index, extensions, visibility, visible = pointer.split("/")
        assert (nodes, extensions, visibility, visible) == (
            "nodes", "extensions", "KHR_node_visibility", "visible"
        )  # fmt: skip
        image = scene.json["nodes"][int(index)]["name"]
        sampler = animation["samplers"][channel["sampler"]]
        assert sampler["interpolation"] == "STEP"
        times = scene.accessor(sampler["input"])
        assert times.dtype == np.float32
        assert list(times) == [np.float32(float(t)) for t in [*starts, ends]]
        values = scene.accessor(sampler["output"])
        assert scene.json["accessors"][sampler["output"]]["componentType"] == 5121
        shown = [int(s["image"] == image) for s in segments]
        assert list(values) == [*shown, shown[-1]]  # the last image stays up at the end
        initial = scene.json["nodes"][int(index)]["extensions"]["KHR_node_visibility"]["visible"]
        assert initial is (image == segments[0]["image"])


def quad_corners(scene: Scene, image: str) -> np.ndarray:
    """The quad's corners where the viewer sees them: its vertices moved by its node (and the
    root's, which has none)."""
    _, node = scene.node(image)
    (primitive,) = scene.json["meshes"][node["mesh"]]["primitives"]
    positions = scene.accessor(primitive["attributes"]["POSITION"]).astype(np.float64)
    _, root = scene.node("afterimage")
    assert not {"translation", "rotation", "scale", "matrix"} & root.keys()
    assert not {"rotation", "scale", "matrix"} & node.keys()
    return positions + np.array(node["translation"])


def subtended(corners: np.ndarray) -> tuple[float, float]:
    """The angles the quad's width and height subtend at the origin, centred on -Z."""
    left, right = corners[:, 0].min(), corners[:, 0].max()
    bottom, top = corners[:, 1].min(), corners[:, 1].max()
    (depth,) = set(corners[:, 2])
    assert depth < 0 and left == -right and bottom == -top  # ahead, centred on the line of sight

    def angle(low: float, high: float) -> float:
        return math.degrees(math.atan2(high, -depth) - math.atan2(low, -depth))

    return angle(left, right), angle(bottom, top)


def test_every_quad_faces_the_viewer_at_the_papers_angle(written: Path) -> None:
    scene = read_scene(written / "scene.glb")
    for image in quad_names(scene):
        corners = quad_corners(scene, image)
        width, height = subtended(corners)
        assert width == pytest.approx(paper_degrees(800), rel=0.005)
        assert height == pytest.approx(paper_degrees(600), rel=0.005)
        assert corners[0, 2] == pytest.approx(-1.0)  # --xr-distance's default, 1 m
        _, node = scene.node(image)
        (primitive,) = scene.json["meshes"][node["mesh"]]["primitives"]
        indices = scene.accessor(primitive["indices"])
        uv = scene.accessor(primitive["attributes"]["TEXCOORD_0"])
        for a, b, c in indices.reshape(-1, 3):
            # Counter-clockwise as the viewer sees it: the front face is towards the origin.
            normal = np.cross(corners[b] - corners[a], corners[c] - corners[a])
            assert normal[2] > 0 and normal[0] == normal[1] == 0
        top_left = np.argmin(corners[:, 0] - corners[:, 1])
        assert list(uv[top_left]) == [0, 0]  # the image's first pixel at the top left
        material = scene.json["materials"][primitive["material"]]
        assert "KHR_materials_unlit" in material["extensions"]
        texture = scene.json["textures"][
            material["pbrMetallicRoughness"]["baseColorTexture"]["index"]
        ]
        assert scene.json["images"][texture["source"]]["name"] == image
        sampler = scene.json["samplers"][texture["sampler"]]
        assert sampler["magFilter"] == sampler["minFilter"] == NEAREST  # no mipmaps either


def test_the_roots_extras_hold_the_manifests_segments(written: Path) -> None:
    scene = read_scene(written / "scene.glb")
    root_index, root = scene.node("afterimage")
    assert scene.json["scenes"] == [{"name": "afterimage scene", "nodes": [root_index]}]
    extras = root["extras"]
    document = manifest(written)
    assert [(s["image"], s["first_frame"], s["frame_count"]) for s in extras["segments"]] == [
        (s["image"], s["first_frame"], s["frame_count"]) for s in document["segments"]
    ]
    for segment in extras["segments"]:
        assert scene.json["nodes"][segment["node"]]["name"] == segment["image"]
        fps = Fraction(*extras["fps_rational"])
        assert segment["start_seconds"] == float(segment["first_frame"] / fps)
    assert extras["fps_rational"] == document["fps_rational"] == [24000, 1001]
    assert document["format"] == "glb" and document["scene"]["viewing"] == "98@60"
    assert json.loads((written / "embedded.json").read_text())["format"] == "gltf"
    assert document["scene"]["degrees"][0] == pytest.approx(paper_degrees(800), rel=1e-5)


def test_glb_and_gltf_hold_one_scene_and_a_second_render_the_same_bytes(
    written: Path, tmp_path: Path
) -> None:
    from afterimage_video.cli.main import main

    glb, gltf = read_scene(written / "scene.glb"), read_scene(written / "embedded.gltf")
    for key in ("nodes", "meshes", "materials", "textures", "samplers", "animations", "scenes"):
        assert glb.json[key] == gltf.json[key]
    for k in range(len(glb.json["accessors"])):
        assert np.array_equal(glb.accessor(k), gltf.accessor(k))
    again = tmp_path / "again.glb"
    assert main(["render", *WORD, *LOOP, "-o", str(again)]) == 0
    assert again.read_bytes() == (written / "scene.glb").read_bytes()


def test_another_viewing_and_distance_keep_the_visual_angle(tmp_path: Path) -> None:
    from afterimage_video.cli.main import main

    out = tmp_path / "far.glb"
    args = [*WORD, "--viewing", "220@50", "--xr-distance", "2.5", "-o", str(out)]
    assert main(["render", *args]) == 0
    scene = read_scene(out)
    size = json.loads(out.with_suffix(".json").read_text())["size"]
    assert size == [1496, 1122]  # the paper's 800 x 600 scaled for 220 dpi at 50 cm
    corners = quad_corners(scene, "bias")
    assert corners[0, 2] == pytest.approx(-2.5)
    width, height = subtended(corners)
    assert width == pytest.approx(paper_degrees(1496, 220, 50), rel=0.005)
    assert height == pytest.approx(paper_degrees(1122, 220, 50), rel=0.005)


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["-o", "x.mp4", "--xr-distance", "2"], "--xr-distance is for a glTF scene"),
        (["-o", "x.glb", "--xr-distance", "0.05"], "the quads stand 0.1..100 m"),
        (["-o", "x.glb", "--xr-distance", "far"], "give the distance in metres"),
        (["-o", "x.glb", "--crf", "20"], "this writes a glTF scene"),
        (["-o", "x.gltf", "--profile", "exact"], "this writes a glTF scene"),
        (["-o", "x.glb", "--loop", "0"], "a glTF scene's animation cannot loop forever"),
    ],
)
def test_options_a_scene_has_no_use_for_are_refused(
    run_cli, tmp_path: Path, args: list[str], says: str
) -> None:  # type: ignore[no-untyped-def]
    given = [str(tmp_path / a) if a.startswith("x.") else a for a in args]
    status, _, err = run_cli("render", *WORD, *given)
    assert status == 2 and says in err, err
    assert err.count("\n") <= 2 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
