"""The Khronos glTF Validator (npm gltf-validator, locked) on the scenes: no errors, no
warnings, no hints. Its informational messages are only that it cannot check
KHR_node_visibility (it knows no such extension yet), that its checks of
KHR_animation_pointer are incomplete, and that the images are not powers of two (which
sampling without mipmaps or repeat does not mind)."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest
from playlists import write_playlist

from afterimage_video.cli.main import main

ROOT = Path(__file__).resolve().parents[3]
SCRIPT = ROOT / "tests" / "web" / "gltf_validate.mjs"
WORD = ["--text", "hello", "--rules", "f6", "--seed", "1"]
EXPECTED_INFOS = {
    ("UNSUPPORTED_EXTENSION", "/extensionsUsed/2"),  # KHR_node_visibility, sorted third
    ("INCOMPLETE_EXTENSION_SUPPORT", "KHR_animation_pointer"),
    ("IMAGE_NPOT_DIMENSIONS", "/images/"),
}


def validated(*files: Path) -> list[dict]:
    node = shutil.which("node")
    if node is None or not (ROOT / "node_modules" / "gltf-validator").is_dir():
        pytest.fail("the validator needs Node and the npm packages: npm ci (make test runs it)")
    done = subprocess.run(
        [node, str(SCRIPT), *map(str, files)],
        cwd=ROOT, capture_output=True, text=True, timeout=60, check=True,
    )  # fmt: skip
    return [json.loads(line) for line in done.stdout.splitlines()]


def info_kind(message: dict) -> tuple[str, str] | None:
    for code, where in EXPECTED_INFOS:
        if message["code"] == code and where in message["pointer"]:
            return code, where
    return None


@pytest.fixture(scope="module")
def scenes(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    folder = tmp_path_factory.mktemp("validated")
    written = []
    for name, extra in [
        ("one.glb", []),
        ("loop.gltf", ["--loop", "3", "--rest-seconds", "1", "--card-seconds", "1"]),
        ("two.glb", ["--text", "world", "--viewing", "150@70", "--xr-distance", "3"]),
    ]:
        out = folder / name
        assert main(["render", *WORD, "--bias-seconds", "2", *extra, "-o", str(out)]) == 0
        written.append(out)
    out = folder / "playlist.glb"  # items named item-N/..., a card between them
    assert main(["playlist", str(write_playlist(folder)), "-o", str(out)]) == 0
    return [*written, out]


def test_the_validator_finds_no_error_warning_or_hint(scenes: list[Path]) -> None:
    reports = validated(*scenes)
    assert [report["file"] for report in reports] == [str(path) for path in scenes]
    for report in reports:
        assert (report["numErrors"], report["numWarnings"], report["numHints"]) == (0, 0, 0)
        assert report["numInfos"] == len(report["messages"])
        kinds = [info_kind(message) for message in report["messages"]]
        assert None not in kinds, report["messages"]
        unsupported = [m for m in report["messages"] if m["code"] == "UNSUPPORTED_EXTENSION"]
        assert [m["message"] for m in unsupported] == [
            "Cannot validate an extension as it is not supported by the validator:"
            " 'KHR_node_visibility'."
        ]


def test_the_validator_would_say_so_of_a_broken_scene(scenes: list[Path], tmp_path: Path) -> None:
    """The same scene with the animation's last key time claimed to be later than it is:
    the validator must report it, or a pass above would mean nothing."""
    document = json.loads(scenes[1].read_text())
    times = document["animations"][0]["samplers"][0]["input"]
    document["accessors"][times]["max"] = [document["accessors"][times]["max"][0] + 1]
    broken = tmp_path / "broken.gltf"
    broken.write_text(json.dumps(document))
    (report,) = validated(broken)
    assert report["numErrors"] >= 1
    assert "ACCESSOR_MAX_MISMATCH" in {message["code"] for message in report["messages"]}
