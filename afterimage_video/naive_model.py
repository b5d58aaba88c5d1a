"""Checking a rule set against the naive model of afterimage intensity (Section 2.3).

The model knows nothing of the values a_1 < ... < a_|A| except what the pairs
imply. A rule set respects the afterimage function f_a (Prop. 2), so each pair
(b, t) -> a_r says f_a(b, t) = a_r, and the model then demands:

- b = t gives a_r = t; b > t gives a_r < t; b < t gives a_r > t;
- Prop. (1): for one trigger t, the lighter bias gives the strictly darker
  afterimage; with the levels ordered by rank that means the lighter bias must
  have the lower rank.

Prop. (1) is a condition on ranks alone. What remains is a chain
a_1 < ... < a_|A| with a bound from every pair on its own level: it has a
solution exactly when no lower bound on a level i is at or above an upper bound
on a level j >= i (for i = j: above, or equal with one of them strict), since
every cycle of this difference-constraint system runs from a lower bound up the
chain to an upper bound. Each such clash is a contradiction that names its
two pairs; without one, :func:`check` also builds values a_r that satisfy
every constraint.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from .errors import RuleSetError
from .rules import Pair, RuleSet, describe_pair


@dataclass(frozen=True)
class Bound:
    """A bound on one level, a_rank > value (strict) or a_rank >= value, from one pair."""

    rank: int
    value: float
    strict: bool
    pair: Pair


@dataclass(frozen=True)
class Contradiction:
    rule: str  # "Prop. 1" or "Section 2.3"
    pairs: tuple[Pair, ...]
    message: str


@dataclass(frozen=True)
class LevelRange:
    """The values a_rank can take given all constraints: (lower, upper), None unbounded."""

    rank: int
    lower: float | None
    lower_strict: bool
    upper: float | None
    upper_strict: bool

    def describe(self) -> str:
        if self.lower is not None and self.lower == self.upper:
            return f"a{self.rank} = {_number(self.lower)}"
        low = "(-inf" if self.lower is None else ("(" if self.lower_strict else "[")
        if self.lower is not None:
            low += _number(self.lower)
        high = "inf)" if self.upper is None else _number(self.upper)
        if self.upper is not None:
            high += ")" if self.upper_strict else "]"
        return f"a{self.rank} in {low}, {high}"


@dataclass(frozen=True)
class ModelCheck:
    contradictions: tuple[Contradiction, ...]
    ranges: tuple[LevelRange, ...]
    witness: tuple[float, ...] | None  # values a_1 < ... < a_|A| meeting every constraint

    @property
    def consistent(self) -> bool:
        return not self.contradictions


def _number(value: float) -> str:
    return f"{value:g}"


def lower_bounds(rules: RuleSet) -> tuple[Bound, ...]:
    """b < t gives a > t; b = t gives a = t, so a >= t."""
    return tuple(
        Bound(pair.rank, pair.trigger, pair.bias < pair.trigger, pair)
        for pair in rules.pairs
        if pair.bias <= pair.trigger
    )


def upper_bounds(rules: RuleSet) -> tuple[Bound, ...]:
    """b > t gives a < t; b = t gives a = t, so a <= t."""
    return tuple(
        Bound(pair.rank, pair.trigger, pair.bias > pair.trigger, pair)
        for pair in rules.pairs
        if pair.bias >= pair.trigger
    )


def _why(pair: Pair) -> str:
    """The model's demand on one pair, in words."""
    a, t = f"a{pair.rank}", _number(pair.trigger)
    if pair.bias == pair.trigger:
        return f"{a} = {t} (bias equals trigger)"
    if pair.bias > pair.trigger:
        return f"{a} < {t} (bias lighter than trigger)"
    return f"{a} > {t} (bias darker than trigger)"


def prop1_contradictions(rules: RuleSet) -> list[Contradiction]:
    """Pairs with one trigger whose lighter bias does not give a strictly darker level."""
    found = []
    for first, second in itertools.combinations(rules.pairs, 2):
        if first.trigger != second.trigger or first.bias == second.bias:
            continue
        lighter, darker = (first, second) if first.bias > second.bias else (second, first)
        if lighter.rank < darker.rank:
            continue
        if lighter.rank == darker.rank:
            clash = f"but both give a{lighter.rank}"
        else:
            clash = f"but a{lighter.rank} is lighter than a{darker.rank}"
        message = (
            f"pairs {describe_pair(lighter)} and {describe_pair(darker)} break Prop. 1: with"
            f" the same trigger {_number(lighter.trigger)}, the lighter bias"
            f" {_number(lighter.bias)} must give a strictly darker afterimage than bias"
            f" {_number(darker.bias)}, {clash}"
        )
        found.append(Contradiction("Prop. 1", (lighter, darker), message))
    return found


def _clashes(low: Bound, high: Bound) -> bool:
    if low.rank > high.rank or low.pair == high.pair:
        return False
    if low.rank < high.rank:
        return low.value >= high.value  # a_i >= low, a_j <= high, a_i < a_j
    return low.value > high.value or (low.value == high.value and (low.strict or high.strict))


def bound_contradictions(rules: RuleSet) -> list[Contradiction]:
    """A lower bound on some level at or above an upper bound on the same or a lighter level."""
    found = []
    for low in lower_bounds(rules):
        for high in upper_bounds(rules):
            if not _clashes(low, high):
                continue
            if low.rank == high.rank:
                order = f"which no single value of a{low.rank} meets"
            else:
                order = f"but a{low.rank} < a{high.rank}"
            message = (
                f"pairs {describe_pair(low.pair)} and {describe_pair(high.pair)} contradict"
                f" Section 2.3: the model needs {_why(low.pair)} and {_why(high.pair)}, {order}"
            )
            found.append(Contradiction("Section 2.3", (low.pair, high.pair), message))
    return found


@dataclass(frozen=True)
class _Limit:
    value: float
    strict: bool


def _tighter_lower(current: _Limit | None, new: _Limit) -> _Limit:
    """The larger lower bound; of two equal ones the strict (a > x beats a >= x)."""
    if current is None or new.value > current.value:
        return new
    if new.value == current.value and new.strict:
        return new
    return current


def _tighter_upper(current: _Limit | None, new: _Limit) -> _Limit:
    """The smaller upper bound; of two equal ones the strict."""
    if current is None or new.value < current.value:
        return new
    if new.value == current.value and new.strict:
        return new
    return current


def level_ranges(rules: RuleSet) -> tuple[LevelRange, ...]:
    """Each level's bounds, its own combined with those passed along a_1 < a_2 < ... < a_|A|."""
    lows: dict[int, _Limit] = {}
    highs: dict[int, _Limit] = {}
    for bound in lower_bounds(rules):
        lows[bound.rank] = _tighter_lower(lows.get(bound.rank), _Limit(bound.value, bound.strict))
    for bound in upper_bounds(rules):
        highs[bound.rank] = _tighter_upper(highs.get(bound.rank), _Limit(bound.value, bound.strict))
    ranks = range(1, rules.levels + 1)
    for rank in ranks[1:]:  # a_{r-1} > x (or >= x) gives a_r > x
        if rank - 1 in lows:
            lows[rank] = _tighter_lower(lows.get(rank), _Limit(lows[rank - 1].value, True))
    for rank in reversed(ranks[:-1]):  # a_{r+1} < x (or <= x) gives a_r < x
        if rank + 1 in highs:
            highs[rank] = _tighter_upper(highs.get(rank), _Limit(highs[rank + 1].value, True))
    return tuple(_level_range(rank, lows.get(rank), highs.get(rank)) for rank in ranks)


def _level_range(rank: int, low: _Limit | None, high: _Limit | None) -> LevelRange:
    return LevelRange(
        rank=rank,
        lower=None if low is None else low.value,
        lower_strict=low is not None and low.strict,
        upper=None if high is None else high.value,
        upper_strict=high is not None and high.strict,
    )


# How far past a one-sided bound the witness puts a level; any positive step would do.
_STEP = 0.25


def witness(ranges: tuple[LevelRange, ...]) -> tuple[float, ...]:
    """Values a_1 < ... < a_|A| inside consistent ranges, each above the one before.

    Each value is the middle of what is left of its range above the previous
    value: consistency guarantees that is never empty.
    """
    values: list[float] = []
    for level in ranges:
        low = level.lower
        if values and (low is None or values[-1] >= low):
            low = values[-1]
        high = level.upper
        if low is not None and high is not None:
            values.append(low if low == high else (low + high) / 2)
        elif low is not None:
            values.append(low + _STEP)
        elif high is not None:
            values.append(high - _STEP)
        else:
            values.append(0.5)
    return tuple(values)


def check(rules: RuleSet) -> ModelCheck:
    """Every contradiction between the pairs and the naive model, or values that fit them."""
    prop1 = prop1_contradictions(rules)
    # Two pairs with one trigger whose bounds clash also break Prop. 1: say it once.
    explained = {frozenset(item.pairs) for item in prop1}
    bounds = [
        item for item in bound_contradictions(rules) if frozenset(item.pairs) not in explained
    ]
    contradictions = (*prop1, *bounds)
    ranges = level_ranges(rules)
    return ModelCheck(
        contradictions=contradictions,
        ranges=ranges,
        witness=None if contradictions else witness(ranges),
    )


def describe_contradictions(found: ModelCheck, limit: int = 3) -> str:
    """The first few contradictions in one line, for an error message."""
    shown = "; ".join(item.message for item in found.contradictions[:limit])
    more = len(found.contradictions) - limit
    return shown + (f"; and {more} more" if more > 0 else "")


def require_consistent(rules: RuleSet) -> None:
    """Refuse a rule set whose pairs the naive model cannot explain."""
    found = check(rules)
    if found.consistent:
        return
    message = (
        f"rule set {rules.name!r} contradicts the naive model of Section 2.3:"
        f" {describe_contradictions(found)}; to render it anyway, pass --ignore-naive-model"
    )
    raise RuleSetError(message)
