from __future__ import annotations

from afterimage_video.api.cache import PIXELS_A_UNIT, Kept, RenderCache, weight_of


def test_values_are_kept_by_their_weight_the_newest_whatever_it_weighs() -> None:
    kept: Kept[str] = Kept(6)
    for name in "abcdef":
        kept.get(name, lambda name=name: name)
    assert len(kept) == 6 and kept.weight() == 6
    kept.get("large", lambda: "L", weight=5)  # pushes out the five oldest
    assert len(kept) == 2 and kept.weight() == 6
    assert kept.get("f", lambda: "computed again") == "f"
    assert kept.get("a", lambda: "computed again") == "computed again"
    kept.get("huge", lambda: "H", weight=50)  # heavier than the whole: kept alone
    assert len(kept) == 1 and kept.get("huge", lambda: "again") == "H"


def test_a_4k_sequence_weighs_as_much_as_five_of_the_paper_s() -> None:
    assert weight_of(800, 600) == 1
    assert weight_of(1920, 1080) == 2
    assert weight_of(3840, 2160) == 5 == -(-3840 * 2160 // PIXELS_A_UNIT)
    cache = RenderCache()
    assert cache.percepts.size // weight_of(3840, 2160) == 1
    assert cache.percepts.size // weight_of(800, 600) == 6
