"""`rules show` for a colour rule set: each channel's properties, and what luminance shows.

Each channel keeps what its rule set guarantees (Section 2.4): a channel's
bias image is as ambiguous or scrambled as a grey one. But a viewer also sees
the channels' sum, the image's light and dark (luminance, Rec. 709 luma of the
displayed values), and there the channels' choices, drawn independently, add
up: where each channel's trigger greys lean lighter for a lighter level (as
f6's do, 0.25 and 0.52 for a1 against 0.48 and 0.74 for a2), a cell's luma
averages three such leanings, its spread shrinks and the lean remains, so a
word that is light in every channel can stand out in the trigger's luminance
although no channel shows it alone.

The check applies the paper's own definitions to luminance: every combination
of one pair per channel is a pair of its own, (luma of the biases, luma of
the triggers) -> the colour it gives, and the luminance of a side is
ambiguous or scrambling (Props. 3 and 4) as a grey rule set's would be. A
side on which every channel is ambiguous or scrambling but luminance is
neither is flagged: there the colour rule set can reveal a target that no
channel reveals.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np

from afterimage_video.channels import luminance, to_display
from afterimage_video.rules.colour import ChannelRules
from afterimage_video.rules.properties import SIDES, Side, Verdict, ambiguous, scrambling
from afterimage_video.rules.ruleset import Pair, RuleSet, to_grey

MAX_COMBINATIONS = 20_000  # one pair per channel: beyond this the luminance check is skipped


@dataclass(frozen=True)
class SideCheck:
    side: Side
    channels_hide: bool  # every channel is ambiguous or scrambling on this side
    ambiguous: Verdict
    scrambling: Verdict

    @property
    def luminance_hides(self) -> bool:
        return self.ambiguous.holds or self.scrambling.holds

    @property
    def flagged(self) -> bool:
        """The channels hide the target on this side, their luminance does not."""
        return self.channels_hide and not self.luminance_hides


def _displayed_luma(values: tuple[float, float, float], channels: ChannelRules) -> float:
    """The luma a cell of these channel intensities displays as, from its 8-bit values."""
    shown = to_display(np.array(values), channels.basis)
    eight_bit = np.array([to_grey(float(v)) for v in shown]) / 255.0
    return round(float(luminance(eight_bit)), 6)


def luminance_rule_set(channels: ChannelRules) -> RuleSet | None:
    """Every combination of one pair per channel as one pair in luminance, its level the
    colour's place among the reachable colours; None if there are too many combinations."""
    count = int(np.prod([len(rules.pairs) for rules in channels.rules]))
    if count > MAX_COMBINATIONS:
        return None
    index = {ranks: number for number, ranks in enumerate(channels.reachable, 1)}
    pairs = []
    for combination in itertools.product(*(rules.pairs for rules in channels.rules)):
        first, second, third = combination
        bias = _displayed_luma((first.bias, second.bias, third.bias), channels)
        trigger = _displayed_luma((first.trigger, second.trigger, third.trigger), channels)
        colour = index[(first.rank, second.rank, third.rank)]
        pairs.append(Pair(bias, trigger, colour))
    return RuleSet(f"{channels.name} in luminance", tuple(dict.fromkeys(pairs)))


def side_checks(channels: ChannelRules) -> tuple[SideCheck, ...] | None:
    """Each side's luminance check (see module doc); None where it was skipped."""
    found = luminance_rule_set(channels)
    if found is None:
        return None
    checks = []
    for side in SIDES:
        hide = all(
            ambiguous(rules, side).holds or scrambling(rules, side).holds
            for rules in channels.rules
        )
        checks.append(SideCheck(side, hide, ambiguous(found, side), scrambling(found, side)))
    return tuple(checks)


def luminance_lines(channels: ChannelRules) -> list[str]:
    checks = side_checks(channels)
    if checks is None:
        return [f"luminance: not checked (more than {MAX_COMBINATIONS:,} combinations of pairs)"]
    numbered = ", ".join(
        f"a{number} = {'/'.join(f'a{r}' for r in ranks)}"
        for number, ranks in enumerate(channels.reachable, 1)
    )
    lines = [
        f"luminance (Rec. 709 luma of the displayed colours, every combination of one pair per"
        f" channel; its levels are the {len(channels.reachable)} colours: {numbered})"
    ]
    for check in checks:
        state = (
            "ambiguous"
            if check.ambiguous.holds
            else "scrambling"
            if check.scrambling.holds
            else "NEITHER ambiguous nor scrambling"
        )
        lines.append(f"  {check.side:<8} {state}")
        if not check.luminance_hides:
            lines.append(f"           {check.scrambling.reason}")
        if check.flagged:
            lines.append(
                f"  FLAGGED: every channel hides the target in the {check.side} image, but their"
                " luminance can show it (the channels' leanings add up); run audit on the"
                " target, or choose rule sets whose luminance hides it"
            )
    return lines


def luminance_document(channels: ChannelRules) -> dict[str, Any] | None:
    checks = side_checks(channels)
    if checks is None:
        return None
    document: dict[str, Any] = {}
    for check in checks:
        document[f"{check.side}_ambiguous"] = check.ambiguous.holds
        document[f"{check.side}_scrambling"] = check.scrambling.holds
        document[f"{check.side}_reason"] = check.scrambling.reason
    document["flagged"] = [check.side for check in checks if check.flagged]
    return document


def colour_report_text(channels: ChannelRules) -> str:
    """The text of `rules show` for a colour rule set: per channel, then luminance."""
    from afterimage_video.rules.report import report_text

    lines = [
        f"colour rule set {channels.name} ({channels.basis}): {channels.describe()};"
        f" {len(channels.reachable)} reachable colours"
    ]
    for name, rules in zip(channels.channel_names, channels.rules, strict=True):
        lines += ["", f"== channel {name} ==", report_text(rules)]
    lines += ["", *luminance_lines(channels)]
    return "\n".join(lines)


def colour_report_document(channels: ChannelRules) -> dict[str, Any]:
    from afterimage_video.rules.report import report_document

    return {
        "name": channels.name,
        "channels": channels.basis,
        "reachable_colours": len(channels.reachable),
        "per_channel": [
            {"channel": name, **report_document(rules)}
            for name, rules in zip(channels.channel_names, channels.rules, strict=True)
        ],
        "luminance": luminance_document(channels),
    }
