"""A display profile in the studio: its viewing and tuned rule sets, as render applies them."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
from PIL import Image

from afterimage_video.studio.live import Live, digest_of
from afterimage_video.studio.workspace import Workspace

F6_MINE = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]
PROFILE = f"""name = "mine"
dpi = 196
distance_cm = 60
gamma = 2.4
[rules.f6]
name = "f6-mine"
pairs = {json.dumps(F6_MINE)}
"""


def test_an_uploaded_display_shows_as_render_display_renders(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    space = Workspace(tmp_path / "out")
    stored = space.store("display", "mine.toml", PROFILE.encode())
    settings = {
        "title": "on mine",
        "targets": [{"pattern": "checkerboard"}],
        "display": stored,
        "seed": 4,
        "size": [400, 300],
        "bias_seconds": 1,
        "trigger_seconds": 1,
    }
    live = Live(space)
    answer = live.update(settings)
    assert answer["ok"], answer
    assert answer["rules"] == "f6-mine"
    assert answer["notes"][0] == "display mine: rule set f6-mine (f6 as tuned on it)"
    profile = tmp_path / "mine.toml"
    profile.write_text(PROFILE)
    status, _, err = run_cli(
        "render",
        "--pattern",
        "checkerboard",
        "--display",
        profile,
        "--seed",
        "4",
        "--size",
        "400x300",
        "--bias-seconds",
        "1",
        "--trigger-seconds",
        "1",
        "--stills",
        tmp_path / "cli",
    )
    assert status == 0, err
    for name in ("bias", "trigger-1", "target-1"):
        png = live.by_digest[digest_of(answer["images"][name])]
        shown = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
        by_render = np.asarray(Image.open(tmp_path / "cli" / f"{name}.png").convert("RGB"))
        assert np.array_equal(shown, by_render), name
