"""`playlist SHOW.toml -o show.glb`: the playlist's items in one scene, switched on the
manifest's segment starts, at the one visual angle they share; a playlist whose items want
different angles refused before any work."""

from __future__ import annotations

import io
import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from errorlines import the_error_line
from gltfread import read_scene
from pagedata import decoded, page_data
from PIL import Image
from playlists import write_playlist

from afterimage_video.cli.main import main


def test_the_scene_plays_the_items_in_turn_at_their_angle(tmp_path: Path) -> None:
    # 227 dpi from 50 cm and 454 dpi from 25 cm: one pixel, one angle.
    show = write_playlist(tmp_path, ("227@50", "454@25"))
    out, page = tmp_path / "show.glb", tmp_path / "show.html"
    assert main(["playlist", str(show), "--xr-distance", "2", "-o", str(out)]) == 0
    assert main(["player", "--playlist", str(show), "-o", str(page)]) == 0
    document = json.loads(out.with_suffix(".json").read_text())
    scene = read_scene(out)
    fps = Fraction(*document["fps_rational"])
    segments = document["segments"]
    images = [s["image"] for s in segments]
    assert images[5:7] == ["item-1/rest", "item-2/card"]
    starts = [Fraction(s["first_frame"]) / fps for s in segments]
    ends = Fraction(document["frame_count"]) / fps
    (animation,) = scene.json["animations"]
    switched = set()
    for channel in animation["channels"]:
        pointer = channel["target"]["extensions"]["KHR_animation_pointer"]["pointer"]
        image = scene.json["nodes"][int(pointer.split("/")[2])]["name"]
        sampler = animation["samplers"][channel["sampler"]]
        times = scene.accessor(sampler["input"])
        assert list(times) == [np.float32(float(t)) for t in [*starts, ends]]
        shown = [int(name == image) for name in images]
        assert list(scene.accessor(sampler["output"])) == [*shown, shown[-1]]
        switched.add(image)
    assert switched == set(images)
    # Each item's images as the player's page of the playlist shows them.
    for name, uri in page_data(page)["images"].items():
        texture = Image.open(io.BytesIO(scene.image_png(name))).convert("RGB")
        assert np.array_equal(np.asarray(texture), decoded(uri))
    width_cm = 160 / 227 * 2.54
    extras = scene.node("afterimage")[1]["extras"]
    assert extras["viewing"] == "227@50" and document["scene"]["viewing"] == "227@50"
    assert extras["quad_m"][0] == pytest.approx(2 * width_cm / 50, abs=1e-6)


@pytest.mark.parametrize(
    ("viewings", "args", "says"),
    [
        (("98@60", "150@70"), ["-o", "x.glb"], "items[2]: two.toml is made to be seen at 150@70"),
        (("98@60", "98@60"), ["-o", "x.mp4", "--xr-distance", "2"], "is for a glTF scene"),
    ],
)
def test_what_a_playlists_scene_cannot_show_is_refused(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    viewings: tuple[str, str],
    args: list[str],
    says: str,
) -> None:
    show = write_playlist(tmp_path, viewings)
    before = set(tmp_path.iterdir())
    given = [str(tmp_path / a) if a.startswith("x.") else a for a in args]
    with pytest.raises(SystemExit) as stopped:
        main(["playlist", str(show), *given])
    assert stopped.value.code == 2
    assert says in the_error_line(capsys.readouterr().err)
    assert set(tmp_path.iterdir()) == before
