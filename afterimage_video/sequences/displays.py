"""A display profile applied to a sequence: its viewing geometry and its tuned rule sets.

`render --display PROFILE` (or a preset's key ``display``) shows the sequence on
that display: its dpi and distance stand for ``--viewing`` unless one is given,
and the rule set in effect, one of the paper's f1..f6 (f6 when none is named),
is replaced by that display's tuned version of it where the profile has one.
A rule-set file is used as it is. When no rule set is named at all and the
profile tuned another of the paper's, that one is used: a profile made by
calibrating f2 makes f2 sequences. In colour, in the rgb basis, a primary's own tuning
(``[primaries.red.rules.f6]``, from ``calibrate --channels rgb``) is used for that primary's
channel before the profile's one tuning for all.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError
from afterimage_video.rendering.display import (
    PRIMARIES,
    DisplayProfile,
    find_display,
    load_display,
    shipped_displays_dir,
)
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, RuleSet
from afterimage_video.sequences.containment import check_inside
from afterimage_video.sourcefile import stands_at

DEFAULT_RULES = "f6"


def display_rules(rules: RuleSet | None, profile: DisplayProfile) -> RuleSet | None:
    """The rule set to use on `profile`: its tuned version of the paper's one in effect."""
    if rules is not None and rules.name not in BUILTIN_RULE_SETS:
        return rules  # a rule-set file says what it wants
    tuned = profile.tuned(DEFAULT_RULES if rules is None else rules.name)
    if tuned is not None:
        return tuned
    if rules is None and profile.rules:
        return next(iter(profile.rules.values()))
    return rules


def display_channel_rules(
    channels: tuple[RuleSet, RuleSet, RuleSet] | None,
    profile: DisplayProfile,
    single: RuleSet | None = None,
    on_primaries: bool = False,
) -> tuple[RuleSet, RuleSet, RuleSet] | None:
    """A colour rule set on `profile`: each channel's paper rule set its tuned version, as
    display_rules gives it for grey. `on_primaries` (a colour render in the rgb basis): a
    primary's own tuning first, for its channel; then, with no rule set a channel given,
    `single` (the one rule set, else f6) stands for all three wherever a primary has one."""
    if channels is None:
        if not (on_primaries and profile.primaries):
            return None
        one = single or BUILTIN_RULE_SETS[DEFAULT_RULES]
        channels = (one, one, one)
    red, green, blue = (
        _on_primary(rules, profile, primary if on_primaries else None)
        for rules, primary in zip(channels, PRIMARIES, strict=True)
    )
    return red, green, blue


def _on_primary(rules: RuleSet, profile: DisplayProfile, primary: str | None) -> RuleSet:
    own = profile.tuned_on(primary, rules.name) if primary is not None else None
    return own or display_rules(rules, profile) or rules


def _used(chosen: RuleSet | None, profile: DisplayProfile) -> str:
    name = DEFAULT_RULES if chosen is None else chosen.name
    if chosen is not None and chosen in profile.rules.values():
        tunes = next(key for key, value in profile.rules.items() if value == chosen)
        return f"{name} ({tunes} as tuned on it)"
    for primary, tunings in profile.primaries.items():
        for tunes, value in tunings.items():
            if chosen is not None and value == chosen:
                return f"{name} ({tunes} as tuned on its {primary} primary)"
    return f"{name} (not tuned on this display: the paper's intensities)"


def display_note(
    rules: RuleSet | None,
    profile: DisplayProfile,
    channels: tuple[RuleSet, RuleSet, RuleSet] | None = None,
) -> str:
    """One line for stderr: which display, and whether its tuned intensities are used (for a
    rule set a channel, each channel's in turn)."""
    if channels is not None:
        tuned = display_channel_rules(channels, profile) or channels
        each = ", ".join(_used(chosen, profile) for chosen in tuned)
        return f"display {profile.name}: rule sets per channel {each}"
    return f"display {profile.name}: rule set {_used(display_rules(rules, profile), profile)}"


def command_line_display(text: str) -> DisplayProfile:
    """--display: a profile file, or a shipped profile by name."""
    try:
        return load_display(find_display(text))
    except InputError as error:
        message = f"--display: {error}"
        raise InputError(message) from None


def preset_display_file(value: Any, preset: Path, allow_outside: bool) -> Path | None:
    """The profile a preset's key `display` names: a file in the preset's folder (or, with
    `allow_outside`, anywhere), or a shipped profile by its name; None if it names none."""
    if value is None:
        return None
    if not isinstance(value, str) or not value:
        message = f"{preset}: key 'display': {value!r} is not a profile file or name"
        raise InputError(message)
    beside = preset.parent / value
    if not allow_outside:
        check_inside(str(preset), "display", beside, preset.parent)
    if stands_at(beside):  # a FIFO there is a FIFO, not a missing file: the reader says so
        return beside
    shipped = shipped_displays_dir() / f"{Path(value).stem}.toml"
    if Path(value).parent == Path() and shipped.is_file():
        return shipped
    message = (
        f"{preset}: key 'display': {value!r} is neither a profile file ({beside}: not found)"
        " nor a shipped profile (afterimage-video displays list)"
    )
    raise InputError(message)


def preset_display(value: Any, preset: Path, allow_outside: bool) -> DisplayProfile | None:
    """The profile a preset's key `display` names (see preset_display_file), read."""
    path = preset_display_file(value, preset, allow_outside)
    return None if path is None else load_display(path)
