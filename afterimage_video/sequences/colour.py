"""A sequence's colour options: which basis, one rule set per channel, the target colours.

Colour is on when the basis is given (``--channels rgb|lms``, or ``channels``
in a preset), when ``--rules`` names a rule set per channel (``f6,f2,f6``), or
when a text or background colour is given; then the basis is rgb unless given.
Without any of them a render is grey, exactly as before colour existed. An SVG
or a PNG alone does not turn colour on: in grey its colours pick levels by
their lightness, as they always have.

In a preset::

    channels = "rgb"                # or "lms"
    rules = "f6,f2,f6"              # or ["f6", "f2", "f6"], or "f6" for all three
    text_colour = "red"             # CSS colours
    background_colour = "white"
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from afterimage_video.channels import BASES, DEFAULT_BASIS, Basis, is_basis
from afterimage_video.errors import InputError
from afterimage_video.rules.colour import ChannelRules, split_rule_names
from afterimage_video.rules.ruleset import RuleSet

if TYPE_CHECKING:  # the colour targets' module (and its CSS parser) loads for colour alone
    from afterimage_video.shapes.colour import TargetColours

RuleTriple = tuple[RuleSet, RuleSet, RuleSet]


def checked_basis(value: Any, where: str) -> Basis:
    if not is_basis(value):
        message = f"{where} {value!r} is not one of {', '.join(BASES)}"
        raise InputError(message)
    return value


def checked_colour(value: Any, where: str) -> str:
    """A CSS colour as given (kept as text for the manifest), refused if it is none."""
    if not isinstance(value, str):
        message = f'{where} {value!r} is not a CSS colour (a string such as "red")'
        raise InputError(message)
    from afterimage_video.shapes.svg.csscolour import css_colour

    css_colour(value, where)
    return value


def colour_on(
    channels: str | None,
    channel_rules: RuleTriple | None,
    text_colour: str | None,
    background_colour: str | None,
) -> bool:
    return any(
        value is not None for value in (channels, channel_rules, text_colour, background_colour)
    )


def channel_settings(
    channels: str | None,
    rules: RuleSet | None,
    channel_rules: RuleTriple | None,
    text_colour: str | None,
    background_colour: str | None,
    default_rules: RuleSet,
) -> tuple[ChannelRules | None, TargetColours | None]:
    """The colour rule set and target colours a sequence's options give; (None, None) for
    a grey render."""
    if not colour_on(channels, channel_rules, text_colour, background_colour):
        return None, None
    from afterimage_video.shapes.colour import TargetColours

    basis: Basis = DEFAULT_BASIS if channels is None else checked_basis(channels, "--channels")
    single = rules or default_rules
    triple = channel_rules or (single, single, single)
    return ChannelRules(triple, basis), TargetColours(text_colour, background_colour)


def preset_rules(
    value: Any, resolve_one: Callable[[str], RuleSet], where: str
) -> RuleTriple | None:
    """A preset's ``rules`` when it names one rule set per channel ('f6,f2,f6' or a list of
    three); None when it names one (the grey key, read as before)."""
    if isinstance(value, list):
        if len(value) != 3 or not all(isinstance(name, str) for name in value):
            message = f'{where}: give three rule-set names, one a channel, e.g. ["f6", "f2", "f6"]'
            raise InputError(message)
        names = list(value)
    elif isinstance(value, str) and "," in value:
        names = split_rule_names(value)
    else:
        return None
    found = [resolve_one(name) for name in names]
    if len(found) == 1:
        found *= 3
    return found[0], found[1], found[2]


def rules_files(value: Any, path: Path, builtin: Callable[[str], bool]) -> list[Path]:
    """The rule-set files a preset's per-channel ``rules`` names (beside the preset)."""
    names = value if isinstance(value, list) else str(value).split(",")
    return [path.parent / name.strip() for name in names if not builtin(name.strip())]
