"""A stimulus whose preset names a display: the experiment page and the jsPsych study show
it as `render PRESET` does, on the display's viewing with its tuned rule sets."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from pagedata import decoded
from PIL import Image

from afterimage_video.web.design import load_design
from afterimage_video.web.experiment import experiment_data
from afterimage_video.web.jspsych.design_study import design_study_files

F6_MINE = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]
PROFILE = f"""name = "mine"
dpi = 196
distance_cm = 60
gamma = 2.4
[rules.f6]
name = "f6-mine"
pairs = {json.dumps(F6_MINE)}
"""
PRESET = """title = "on mine"
display = "mine.toml"
size = [400, 300]
targets = [{ pattern = "checkerboard" }]
seed = 4
"""
DESIGN = """title = "mine"
question = "What did you see?"
[timing.afterimage]
bias_seconds = 1
trigger_seconds = 1
[timing.normal]
bias_seconds = 1
trigger_seconds = 1
[stimuli]
board = { preset = "board.toml", target = "chequers" }
[[blocks]]
name = "main"
kind = "trials"
stimuli = ["board"]
"""


def test_a_stimulus_is_shown_on_its_presets_display(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    (tmp_path / "mine.toml").write_text(PROFILE)
    (tmp_path / "board.toml").write_text(PRESET)
    (tmp_path / "design.toml").write_text(DESIGN)
    status, _, err = run_cli("render", tmp_path / "board.toml", "--stills", tmp_path / "st")
    assert status == 0, err
    design = load_design(tmp_path / "design.toml")
    page = experiment_data(design)
    study = design_study_files(design)
    assert page["stimuli"]["board"]["rules"] == "f6-mine"
    assert (page["width"], page["height"]) == (400, 300)
    for image in ("bias", "trigger-1"):
        still = tmp_path / "st" / f"{image}.png"
        by_render = np.asarray(Image.open(still).convert("RGB"))
        assert np.array_equal(decoded(page["images"][f"board/{image}"]), by_render), image
        assert study[f"stimuli/board/{image}.png"] == still.read_bytes(), image
