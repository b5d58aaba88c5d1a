"""Target grids to (bias, trigger) intensity grids with a rule set (Section 2.4).

Where several pairs produce a cell's level, one is chosen at random (the
paper's non-deterministic use of rule sets), from a generator seeded by the
caller, so the same seed gives the same images. Multi-trigger sequences
(Section 2.4.4) keep the bias of the first target and, per cell, choose a
trigger that takes that fixed bias to the later target's level.

On an ambiguous side the choice is made in two steps: first that side's
intensity, evenly among all of them (each leads to every level), then a pair
with it. A plain choice among pairs would favour an intensity with more pairs
for one level than for another, and the shape would show in that image as a
difference in how often each grey appears. Where every intensity has one pair
per level (as in f1..f6) both ways are the same choice, drawn the same way.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afterimage_video.arrays import Grid, Intensities, Mask
from afterimage_video.errors import RuleSetError, ShapeError
from afterimage_video.rules.properties import SIDES, Side, ambiguous
from afterimage_video.rules.ruleset import Pair, RuleSet


@dataclass(frozen=True)
class Encoded:
    """One bias grid and one trigger grid per target, intensities in [0, 1]."""

    bias: Intensities
    triggers: tuple[Intensities, ...]


def check_ranks(target: Grid, rules: RuleSet, label: str) -> None:
    # The ranks outside 1..|A| by a comparison (np.unique would sort every cell, and loads
    # numpy.ma, a twentieth of a render's time, to do it).
    stray = target[(target < 1) | (target > rules.levels)]
    if stray.size:
        outside = sorted(set(stray.tolist()))
        message = (
            f"{label} uses level {outside[0]}, but rule set {rules.name} has levels"
            f" 1..{rules.levels}"
        )
        raise ShapeError(message)


def missing_bias_links(rules: RuleSet) -> list[tuple[float, int]]:
    """(bias, rank) combinations with no pair: where a fixed bias cannot reach a level."""
    linked = {(pair.bias, pair.rank) for pair in rules.pairs}
    return [
        (bias, rank)
        for bias in rules.bias_intensities
        for rank in range(1, rules.levels + 1)
        if (bias, rank) not in linked
    ]


def check_multi_trigger(rules: RuleSet) -> None:
    """Section 2.4.4: one fixed bias image can target any later pattern only if bias-ambiguous."""
    missing = missing_bias_links(rules)
    if missing:
        bias, rank = missing[0]
        message = (
            f"rule set {rules.name} cannot make a multi-trigger sequence: it is not"
            f" bias-ambiguous (no pair takes bias {bias:g} to a{rank}), so a later trigger"
            " cannot reach every level from the first target's bias; use f2 or f6"
        )
        raise RuleSetError(message)


def _choose(
    cells: Mask,
    options: Sequence[Pair],
    rng: np.random.Generator,
    bias: Intensities,
    trigger: Intensities,
) -> None:
    count = int(cells.sum())
    if count == 0:
        return
    picks = rng.integers(0, len(options), size=count)
    bias[cells] = np.array([pair.bias for pair in options])[picks]
    trigger[cells] = np.array([pair.trigger for pair in options])[picks]


def ambiguous_side(rules: RuleSet) -> Side | None:
    """The side whose image must not depend on the target: bias or trigger, if either is ambiguous.

    No rule set fitting the naive model is ambiguous on both sides (Section
    2.4.1); one that does not fit it and is, is treated as bias-ambiguous.
    """
    for side in SIDES:
        if ambiguous(rules, side).holds:
            return side
    return None


def _groups(options: Sequence[Pair], side: Side | None) -> list[list[Pair]]:
    """The pairs by the ambiguous side's intensity, in the order they are listed; else one each."""
    if side is None:
        return [[pair] for pair in options]
    groups: dict[float, list[Pair]] = {}
    for pair in options:
        groups.setdefault(pair.bias if side == "bias" else pair.trigger, []).append(pair)
    return list(groups.values())


def _choose_level(
    cells: Mask,
    options: Sequence[Pair],
    side: Side | None,
    rng: np.random.Generator,
    bias: Intensities,
    trigger: Intensities,
) -> None:
    """A pair for each cell of one level: an intensity of the ambiguous side first, evenly."""
    groups = _groups(options, side)
    if all(len(group) == 1 for group in groups):
        _choose(cells, [group[0] for group in groups], rng, bias, trigger)
        return
    count = int(cells.sum())
    if count == 0:
        return
    picks = rng.integers(0, len(groups), size=count)
    chosen = np.zeros(cells.shape, dtype=np.int64)
    chosen[cells] = picks
    for index, group in enumerate(groups):
        _choose(cells & (chosen == index), group, rng, bias, trigger)


def encode_first(
    target: Grid, rules: RuleSet, rng: np.random.Generator
) -> tuple[Intensities, Intensities]:
    """Bias and trigger grids for one target: a random pair among those producing each level."""
    bias = np.zeros(target.shape, dtype=np.float64)
    trigger = np.zeros(target.shape, dtype=np.float64)
    side = ambiguous_side(rules)
    for rank in range(1, rules.levels + 1):
        _choose_level(target == rank, rules.pairs_for_rank(rank), side, rng, bias, trigger)
    return bias, trigger


def encode_next(
    target: Grid, bias: Intensities, rules: RuleSet, rng: np.random.Generator
) -> Intensities:
    """A trigger grid that takes the fixed bias grid to a later target's levels."""
    trigger = np.zeros(target.shape, dtype=np.float64)
    scratch = np.zeros(target.shape, dtype=np.float64)
    for b in rules.bias_intensities:
        for rank in range(1, rules.levels + 1):
            options = [pair for pair in rules.pairs if pair.bias == b and pair.rank == rank]
            cells = (bias == b) & (target == rank)
            if options:
                _choose(cells, options, rng, scratch, trigger)
    return trigger


def encode_sequence(
    targets: Sequence[Grid], rules: RuleSet, seed: int | tuple[int, ...]
) -> Encoded:
    """Encode one or more targets: one bias grid, one trigger grid per target. A tuple seeds
    the generator with that entropy (a colour channel's: rules/colour.py)."""
    if not targets:
        message = "no target given: use --text (one or more)"
        raise ShapeError(message)
    for index, target in enumerate(targets, 1):
        check_ranks(target, rules, f"target {index}")
    if len(targets) > 1:
        check_multi_trigger(rules)
    rng = np.random.default_rng(seed)
    bias, first = encode_first(targets[0], rules, rng)
    later = tuple(encode_next(target, bias, rules, rng) for target in targets[1:])
    return Encoded(bias=bias, triggers=(first, *later))
