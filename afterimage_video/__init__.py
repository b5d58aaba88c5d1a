"""afterimage-video: shapes seen only in the retinal afterimage (de Jong & van der Veer, 2022)."""

from .encode import Encoded, encode_sequence
from .errors import AfterimageError, FitError, FontError, InputError, RuleSetError, ShapeError
from .grid import Geometry
from .images import Crosshair, box_blur
from .pipeline import Rendered, RenderSettings, render
from .rules import BUILTIN_RULE_SETS, Pair, RuleSet, load_rule_set_file, resolve_rule_set
from .target import TextTarget, target_grid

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
    "ShapeError",
    "TextTarget",
    "box_blur",
    "encode_sequence",
    "load_rule_set_file",
    "render",
    "resolve_rule_set",
    "target_grid",
]
