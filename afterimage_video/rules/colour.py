"""Colour rule sets: the greyscale method once per channel (Section 5's first next step).

A colour render has three channels (the display's primaries, or the cone
classes: see :mod:`afterimage_video.channels`), each with a rule set of its
own (``--rules f6`` for all three, ``--rules f6,f2,f6`` one each) and its own
random choices. A target colour is one level per channel, so the reachable
colours are every combination of the channels' levels (f6 in all three: 2 x 2
x 2 = 8). What a rule set guarantees of one image in grey holds in each
channel; the choices being independent, a channel's image tells nothing of
another channel's levels. The sum of the channels that a viewer sees as light
and dark can still tell the target (:mod:`afterimage_video.rules.colourcheck`).

Seeds. Channel k (1, 2, 3) draws from numpy's generator seeded with the
sequence [seed, k] (a SeedSequence of that entropy): three streams independent
of one another and of the grey render's stream, which is seeded with the seed
alone and so is unchanged by colour's existence.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property

from afterimage_video.channels import CHANNEL_NAMES, DEFAULT_BASIS, Basis
from afterimage_video.errors import RuleSetError
from afterimage_video.rules.ruleset import RuleSet, resolve_rule_set

Ranks = tuple[int, int, int]  # a colour: one level per channel


@dataclass(frozen=True)
class ChannelRules:
    """A colour rule set: the basis its channels stand for and one rule set per channel."""

    rules: tuple[RuleSet, RuleSet, RuleSet]
    basis: Basis = DEFAULT_BASIS

    def __post_init__(self) -> None:
        if len(self.rules) != 3:
            message = f"a colour rule set has 3 channels, not {len(self.rules)}"
            raise RuleSetError(message)

    @property
    def name(self) -> str:
        """'f6' when every channel has it, else 'f6,f2,f6' (the form --rules takes)."""
        names = [rules.name for rules in self.rules]
        return names[0] if len(set(names)) == 1 else ",".join(names)

    @property
    def channel_names(self) -> tuple[str, str, str]:
        return CHANNEL_NAMES[self.basis]

    @property
    def levels(self) -> Ranks:
        first, second, third = (rules.levels for rules in self.rules)
        return first, second, third

    @cached_property
    def reachable(self) -> tuple[Ranks, ...]:
        """Every colour the rule sets can produce, channel by channel (a1 first)."""
        return tuple(
            (r, g, b) for r, g, b in itertools.product(*(range(1, n + 1) for n in self.levels))
        )

    def describe(self) -> str:
        """'f6 in red, green and blue' or 'f6 (red), f2 (green), f6 (blue)'."""
        names = self.channel_names
        if len({rules.name for rules in self.rules}) == 1:
            return f"{self.rules[0].name} in {names[0]}, {names[1]} and {names[2]}"
        return ", ".join(
            f"{rules.name} ({name})" for rules, name in zip(self.rules, names, strict=True)
        )


def channel_seed(seed: int, channel: int) -> tuple[int, int]:
    """The entropy channel `channel` (0, 1, 2) draws its choices from (see module doc)."""
    return seed, channel + 1


def split_rule_names(text: str, what: str = "--rules") -> list[str]:
    """'f6' -> ['f6']; 'f6,f2,f6' -> the three; anything else is refused, naming `what`."""
    names = [name.strip() for name in text.split(",")]
    if len(names) not in (1, 3) or not all(names):
        message = (
            f"{what} {text!r}: give one rule set for every channel (f6) or one for each of"
            " the three channels, separated by commas (f6,f2,f6)"
        )
        raise RuleSetError(message)
    return names


def resolve_channel_rules(names: list[str]) -> tuple[RuleSet, RuleSet, RuleSet]:
    """One rule set per channel from one name (for all) or three."""
    found = [resolve_rule_set(name) for name in names]
    if len(found) == 1:
        found *= 3
    return found[0], found[1], found[2]


def channel_rules(text: str, basis: Basis = DEFAULT_BASIS, what: str = "--rules") -> ChannelRules:
    """The colour rule set that --rules TEXT names for the basis."""
    return ChannelRules(resolve_channel_rules(split_rule_names(text, what)), basis)


def is_colour_rules_text(text: str) -> bool:
    """Whether a --rules value names one rule set per channel (it holds commas)."""
    return "," in text
