"""Encoding with rule sets: every cell's pair comes from the rule set and gives its level."""

from __future__ import annotations

import numpy as np
import pytest

from afterimage_video.encode import encode_sequence
from afterimage_video.errors import RuleSetError, ShapeError
from afterimage_video.rules import BUILTIN_RULE_SETS, RuleSet

# A hand-typed target: a 2-level "T" on a 6 x 7 grid.
T_SHAPE = np.array(
    [
        [1, 1, 1, 1, 1, 1, 1],
        [1, 2, 2, 2, 2, 2, 1],
        [1, 1, 1, 2, 1, 1, 1],
        [1, 1, 1, 2, 1, 1, 1],
        [1, 1, 1, 2, 1, 1, 1],
        [1, 1, 1, 1, 1, 1, 1],
    ]
)
THREE_TONES = np.array([[1, 2, 3, 3], [3, 2, 1, 1], [2, 2, 2, 2]])


def pair_map(rules: RuleSet) -> dict[tuple[float, float], int]:
    return {(p.bias, p.trigger): p.rank for p in rules.pairs}


@pytest.mark.parametrize("name", sorted(BUILTIN_RULE_SETS))
def test_every_cell_gets_a_pair_of_the_rule_set_that_maps_to_its_level(name: str) -> None:
    rules = BUILTIN_RULE_SETS[name]
    target = THREE_TONES if rules.levels == 3 else T_SHAPE
    encoded = encode_sequence([target], rules, seed=1)
    pairs = pair_map(rules)
    for (row, column), rank in np.ndenumerate(target):
        cell = (encoded.bias[row, column], encoded.triggers[0][row, column])
        assert pairs[cell] == rank, (name, row, column)


def test_every_pair_of_a_level_gets_used_on_a_large_target() -> None:
    # f6 has two pairs per level: random choice must use both, in roughly equal shares.
    rules = BUILTIN_RULE_SETS["f6"]
    target = np.ones((60, 60), dtype=np.int64)
    target[:, 30:] = 2
    encoded = encode_sequence([target], rules, seed=5)
    for pair in rules.pairs:
        share = np.mean((encoded.bias == pair.bias) & (encoded.triggers[0] == pair.trigger))
        assert 0.2 < share < 0.3  # each pair covers half of its level's half of the cells


def test_same_seed_same_grids_other_seed_other_grids() -> None:
    rules = BUILTIN_RULE_SETS["f2"]
    first = encode_sequence([T_SHAPE], rules, seed=42)
    again = encode_sequence([T_SHAPE], rules, seed=42)
    other = encode_sequence([T_SHAPE], rules, seed=43)
    assert np.array_equal(first.bias, again.bias)
    assert np.array_equal(first.triggers[0], again.triggers[0])
    assert not np.array_equal(first.bias, other.bias)


def test_multi_trigger_keeps_the_bias_and_reaches_each_later_target() -> None:
    # Section 2.4.4: one bias image, a trigger per target; each later trigger takes the
    # fixed bias of every cell to the later target's level.
    rules = BUILTIN_RULE_SETS["f6"]
    second = 3 - T_SHAPE  # the inverse pattern
    third = np.where(np.arange(7) % 2 == 0, 1, 2)[np.newaxis, :].repeat(6, axis=0)
    encoded = encode_sequence([T_SHAPE, second, third], rules, seed=9)
    assert len(encoded.triggers) == 3
    pairs = pair_map(rules)
    for trigger, target in zip(encoded.triggers, (T_SHAPE, second, third), strict=True):
        for (row, column), rank in np.ndenumerate(target):
            assert pairs[(encoded.bias[row, column], trigger[row, column])] == rank


def test_multi_trigger_works_with_f2() -> None:
    encoded = encode_sequence([T_SHAPE, 3 - T_SHAPE], BUILTIN_RULE_SETS["f2"], seed=2)
    assert len(encoded.triggers) == 2


@pytest.mark.parametrize("name", ["f1", "f3", "f4", "f5"])
def test_multi_trigger_refuses_a_rule_set_that_is_not_bias_ambiguous(name: str) -> None:
    rules = BUILTIN_RULE_SETS[name]
    target = THREE_TONES if rules.levels == 3 else T_SHAPE
    with pytest.raises(RuleSetError, match=rf"rule set {name} .*not bias-ambiguous"):
        encode_sequence([target, target], rules, seed=0)


def test_a_level_the_rule_set_lacks_is_refused() -> None:
    with pytest.raises(ShapeError, match=r"level 3.*f6 has levels 1\.\.2"):
        encode_sequence([THREE_TONES], BUILTIN_RULE_SETS["f6"], seed=0)
