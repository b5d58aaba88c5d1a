"""afterimage-video: shapes seen only in the retinal afterimage (de Jong & van der Veer, 2022).

The names below are imported when first used, not with the package: the command
line starts from :mod:`afterimage_video.cli.entry`, which must be able to catch a
Ctrl-C while numpy, Pillow and fontTools are still loading.
"""

from __future__ import annotations

import importlib

# Not typing's: importing typing takes a good part of the package's start, a time in which
# a Ctrl-C still meets Python's own handler (see cli.entry). Type checkers take it as True.
TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any

    from afterimage_video.api.sequence import Sequence, load_sequence, sequence
    from afterimage_video.errors import (
        AfterimageError,
        FitError,
        FontError,
        InputError,
        RuleSetError,
        ShapeError,
    )
    from afterimage_video.grid import Geometry
    from afterimage_video.rendering.encode import Encoded, encode_sequence
    from afterimage_video.rendering.images import Crosshair, box_blur
    from afterimage_video.rendering.pipeline import Rendered, RenderSettings, render
    from afterimage_video.rules.ruleset import (
        BUILTIN_RULE_SETS,
        Pair,
        RuleSet,
        load_rule_set_file,
        resolve_rule_set,
    )
    from afterimage_video.shapes.target import TextTarget, target_grid

# Each public name and the module that defines it.
_HOMES = {
    "Encoded": "rendering.encode",
    "encode_sequence": "rendering.encode",
    "AfterimageError": "errors",
    "FitError": "errors",
    "FontError": "errors",
    "InputError": "errors",
    "RuleSetError": "errors",
    "ShapeError": "errors",
    "Geometry": "grid",
    "Crosshair": "rendering.images",
    "box_blur": "rendering.images",
    "Rendered": "rendering.pipeline",
    "RenderSettings": "rendering.pipeline",
    "render": "rendering.pipeline",
    "BUILTIN_RULE_SETS": "rules.ruleset",
    "Pair": "rules.ruleset",
    "RuleSet": "rules.ruleset",
    "load_rule_set_file": "rules.ruleset",
    "resolve_rule_set": "rules.ruleset",
    "TextTarget": "shapes.target",
    "Sequence": "api.sequence",
    "load_sequence": "api.sequence",
    "sequence": "api.sequence",
    "target_grid": "shapes.target",
}

__all__ = [
    "BUILTIN_RULE_SETS",
    "AfterimageError",
    "Crosshair",
    "Encoded",
    "FitError",
    "FontError",
    "Geometry",
    "InputError",
    "Pair",
    "RenderSettings",
    "Rendered",
    "RuleSet",
    "RuleSetError",
    "Sequence",
    "ShapeError",
    "TextTarget",
    "box_blur",
    "encode_sequence",
    "load_rule_set_file",
    "load_sequence",
    "render",
    "resolve_rule_set",
    "sequence",
    "target_grid",
]


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        message = f"module 'afterimage_video' has no attribute {name!r}"
        raise AttributeError(message)
    return getattr(importlib.import_module(f".{home}", __name__), name)


def __dir__() -> list[str]:
    # The public names are not in the module's namespace until first used: list them,
    # so that dir(), help() and completion in an interactive session show them.
    return sorted({*globals(), *__all__})
