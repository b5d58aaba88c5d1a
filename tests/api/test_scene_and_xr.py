"""The API's glTF scene and xr page: the very files `render -o x.glb` and the `xr` command
write for the same preset, to the byte; the scene valid by the Khronos glTF Validator."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

import afterimage_video as av
from afterimage_video.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
VALIDATOR = ROOT / "tests" / "web" / "gltf_validate.mjs"  # npm gltf-validator, locked
SHORT = {"bias_seconds": 2, "trigger_seconds": 1}


def validated(path: Path) -> dict:
    node = shutil.which("node")
    if node is None or not (ROOT / "node_modules" / "gltf-validator").is_dir():
        pytest.fail("the validator needs Node and the npm packages: npm ci (make test runs it)")
    done = subprocess.run(
        [node, str(VALIDATOR), str(path)],
        cwd=ROOT, capture_output=True, text=True, timeout=60, check=True,
    )  # fmt: skip
    report: dict = json.loads(done.stdout)
    return report


@pytest.mark.parametrize(
    ("suffix", "distance", "flags"),
    [(".glb", None, []), (".gltf", 0.6, ["--xr-distance", "0.6"])],
)
def test_a_saved_scene_is_renders_to_the_byte_and_valid(
    tmp_path: Path, suffix: str, distance: float | None, flags: list[str]
) -> None:
    seq = av.sequence(text="hello", rules="f6", seed=1, viewing="150@70", loop=2, **SHORT)
    notes = seq.save(tmp_path / f"api{suffix}", xr_distance=distance)
    assert any("viewing 150@70" in note for note in notes)
    seq.save(tmp_path / "hello.toml")
    out = tmp_path / f"cli{suffix}"
    assert main(["render", str(tmp_path / "hello.toml"), *flags, "-o", str(out)]) == 0
    assert (tmp_path / f"api{suffix}").read_bytes() == out.read_bytes()
    assert (tmp_path / "api.json").read_text() == (tmp_path / "cli.json").read_text()
    report = validated(tmp_path / f"api{suffix}")
    assert (report["numErrors"], report["numWarnings"], report["numHints"]) == (0, 0, 0)
    quad = json.loads((tmp_path / "api.json").read_text())["scene"]
    assert quad["distance_m"] == (0.6 if distance else 1)


def test_the_xr_page_is_the_xr_commands(tmp_path: Path) -> None:
    seq = av.sequence(text="hello", rules="f6", seed=1, display="paper-macbook", **SHORT)
    seq = seq.replace(title="my <show>")
    assert any("paper-macbook" in note for note in seq.xr(tmp_path / "api.html", "2.5m"))
    seq.save(tmp_path / "show.toml")
    cli = tmp_path / "cli.html"
    assert main(["xr", str(tmp_path / "show.toml"), "--xr-distance", "2.5", "-o", str(cli)]) == 0
    page = (tmp_path / "api.html").read_text()
    assert page == cli.read_text()
    assert '"distance_m":2.5' in page.replace(" ", "")
    seq.xr(tmp_path / "default.html")
    assert main(["xr", str(tmp_path / "show.toml"), "-o", str(cli)]) == 0
    assert (tmp_path / "default.html").read_text() == cli.read_text()


@pytest.mark.parametrize(
    ("distance", "said"),
    [
        (0.05, "--xr-distance 0.05: the quads stand 0.1..100 m from the viewer"),
        (1e-5, "--xr-distance 0.00001: the quads stand 0.1..100 m from the viewer"),
        ("far", "--xr-distance 'far': give the distance in metres, e.g. 1 or 0.6"),
        (True, "--xr-distance True: give the distance in metres, e.g. 1 or 0.6"),
        (float("nan"), "--xr-distance 'NaN': give the distance in metres, e.g. 1 or 0.6"),
    ],
)
def test_a_bad_distance_gets_the_command_lines_message_and_writes_nothing(
    tmp_path: Path, distance: object, said: str
) -> None:
    seq = av.sequence(text="hi", rules="f6", seed=1, **SHORT)
    for write in (seq.xr, seq.save):
        with pytest.raises(av.InputError) as error:
            write(tmp_path / "x.glb", xr_distance=distance)  # type: ignore[operator]
        assert str(error.value) == said
    assert list(tmp_path.iterdir()) == []


def test_a_distance_for_no_scene_is_refused_as_render_refuses_it(tmp_path: Path) -> None:
    seq = av.sequence(text="hi", rules="f6", seed=1, **SHORT)
    for name in ("x.mp4", "x.toml", "x.html"):
        with pytest.raises(av.InputError, match=r"--xr-distance is for a glTF scene .* a \."):
            seq.save(tmp_path / name, xr_distance=2)
    existing = tmp_path / "kept.glb"
    existing.write_bytes(b"mine")
    with pytest.raises(av.InputError, match=r"0\.1\.\.100 m"):
        seq.save(existing, xr_distance=200)
    assert existing.read_bytes() == b"mine"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["kept.glb"]
