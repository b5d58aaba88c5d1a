"""The files of a jsPsych study folder, from rendered sequences (and a design).

A study folder holds:

``index.html``
    loads jsPsych, its plugins, the afterimage plugin, ``study.js``, ``study-tools.js`` and
    ``timeline.js``, each from the folder itself;
``jspsych/``
    jsPsych and the plugins, vendored from npm at locked versions, with their licences;
``stimuli/NAME/``
    each stimulus' ``bias.png`` and ``trigger-K.png`` (the bytes of ``render --stills``)
    and its full ``manifest.json`` (target grids included);
``study.js``
    ``window.afterimageStudy``: the stimuli (image paths, timing, surround, a manifest of
    rule set, seed and target) and, for a design, the design;
``timeline.js``
    the timeline a researcher edits; ``study-tools.js`` its building blocks;
``README.md``
    how to run it, edit it, host it and read its data.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from html import escape
from importlib import resources
from typing import Any

from afterimage_video.output.timing.shown import BIAS, sequence_images
from afterimage_video.output.writers.manifest import manifest, to_json
from afterimage_video.output.writers.stills import png_bytes
from afterimage_video.program import PROG, package_version
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.web.page import surround_hex

PACKAGE = "afterimage_video.web.jspsych"
VENDOR = f"{PACKAGE}.vendor"
GENERIC_TIMELINE = "timeline.js"
DESIGN_TIMELINE = "experiment-timeline.js"
DEFAULT_REFRESH_SAMPLES = 40  # the plugin's default: 0.7 s at 60 Hz
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


@dataclass(frozen=True)
class StudyStimulus:
    """One rendered sequence of a study, with the timing and order it is shown in."""

    name: str
    rendered: Rendered
    bias_seconds: Fraction
    trigger_seconds: tuple[Fraction, ...]  # one for every trigger
    order: str
    target: str  # the word to recognise, "" if none
    preset: str | None


def package_bytes(package: str, name: str) -> bytes:
    return resources.files(package).joinpath(name).read_bytes()


def vendored_files() -> dict[str, bytes]:
    """jsPsych, its plugins, the afterimage plugin and their licences, for jspsych/."""
    folder = resources.files(VENDOR)
    names = sorted(
        entry.name
        for entry in folder.iterdir()
        if entry.is_file() and entry.name.endswith((".js", ".css", ".md", ".json"))
    )
    return {f"jspsych/{name}": folder.joinpath(name).read_bytes() for name in names}


def folder_name(name: str, taken: set[str]) -> str:
    """A stimulus' folder: its name in letters, digits, '.', '_' and '-', made unique."""
    base = _UNSAFE.sub("-", name).strip(".-") or "stimulus"
    chosen, number = base, 2
    while chosen in taken:
        chosen, number = f"{base}-{number}", number + 1
    taken.add(chosen)
    return chosen


def surround_level(rendered: Rendered) -> int | str:
    """The last trigger's mean, the surround that leaves no new afterimage after it: a grey
    level, or in colour its colour (#rrggbb, channel by channel), as the player's."""
    in_colour = rendered.settings.colour is not None
    surround = surround_hex(in_colour, rendered.trigger_images[-1])
    return surround if in_colour else int(surround[1:3], 16)


def short_manifest(stimulus: StudyStimulus) -> dict[str, Any]:
    """What every trial's data records of its stimulus: no target grids (manifest.json in
    the stimulus' folder has them)."""
    settings = stimulus.rendered.settings
    geometry = settings.geometry
    return {
        "stimulus": stimulus.name,
        "preset": stimulus.preset,
        "version": package_version(),
        "size": [geometry.width, geometry.height],
        "square": geometry.square,
        "blur": settings.blur,
        "seed": settings.seed,
        "rules": {"name": settings.rules.name, "pairs": settings.rules.as_triples()},
        "targets": [target.label for target in settings.targets],
        "target": stimulus.target,
    }


def _seconds(value: Fraction) -> float | int:
    return int(value) if value.denominator == 1 else float(value)


def stimulus_files(stimulus: StudyStimulus, folder: str) -> tuple[dict[str, bytes], dict[str, Any]]:
    """The stimulus' files in stimuli/FOLDER/ and its entry in study.js."""
    images = sequence_images(stimulus.rendered)
    files = {f"stimuli/{folder}/{name}.png": png_bytes(pixels) for name, pixels in images.items()}
    full = manifest(stimulus.rendered) | {"target": stimulus.target, "preset": stimulus.preset}
    files[f"stimuli/{folder}/manifest.json"] = (to_json(full) + "\n").encode("utf-8")
    first = stimulus.rendered.bias_image
    entry = {
        "bias": f"stimuli/{folder}/{BIAS}.png",
        "triggers": [f"stimuli/{folder}/{name}.png" for name in images if name != BIAS],
        "size": [int(first.shape[1]), int(first.shape[0])],
        "surround": surround_level(stimulus.rendered),
        "timing": {
            "bias_seconds": _seconds(stimulus.bias_seconds),
            "trigger_seconds": [_seconds(s) for s in stimulus.trigger_seconds],
            "order": stimulus.order,
        },
        "manifest": short_manifest(stimulus),
    }
    return files, entry


def index_html(title: str) -> bytes:
    html = package_bytes(PACKAGE, "index.html").decode("utf-8")
    return html.replace(
        "<title>afterimage study</title>", f"<title>{escape(title)}</title>"
    ).encode("utf-8")


def study_script(study: Mapping[str, Any]) -> bytes:
    """study.js: the study's data as a script, so that it loads from disk too (a page opened
    from file:// may not fetch a JSON file)."""
    text = to_json(dict(study))
    script = f"// Written by {PROG}; timeline.js reads it.\nwindow.afterimageStudy = {text};\n"
    return script.encode("utf-8")


def study_files(
    title: str,
    stimuli: Sequence[StudyStimulus],
    timeline: str = GENERIC_TIMELINE,
    design: Mapping[str, Any] | None = None,
    refresh_samples: int | None = None,
) -> dict[str, bytes]:
    """Every file of the study folder, by its path in the folder (the marker aside)."""
    files = vendored_files()
    taken: set[str] = set()
    entries = {}
    for stimulus in stimuli:
        folder = folder_name(stimulus.name, taken)
        written, entries[stimulus.name] = stimulus_files(stimulus, folder)
        files |= written
    study: dict[str, Any] = {"title": title, "written_by": f"{PROG} {package_version()}"}
    study["stimuli"] = entries
    study["refresh_samples"] = refresh_samples or DEFAULT_REFRESH_SAMPLES
    if design is not None:
        study["design"] = dict(design)
    files["study.js"] = study_script(study)
    files["index.html"] = index_html(title)
    files["study-tools.js"] = package_bytes(PACKAGE, "study-tools.js")
    files["timeline.js"] = package_bytes(PACKAGE, timeline)
    files["README.md"] = package_bytes(PACKAGE, "study-readme.md")
    return files
