"""Display profiles: the paper's two displays shipped, profiles read and refused by key."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from afterimage_video.errors import InputError, RuleSetError
from afterimage_video.rendering.display import (
    find_display,
    load_display,
    profile_document,
    profile_lines,
    profile_toml,
    shipped_display_files,
)


def test_the_papers_two_displays_are_shipped_with_the_papers_geometry() -> None:
    names = [path.stem for path in shipped_display_files()]
    assert names == ["paper-laptop", "paper-macbook"]
    laptop = load_display(find_display("paper-laptop"))
    macbook = load_display(find_display("paper-macbook"))
    # Section 2: 98 dpi from about 60 cm, the paper's own geometry (scale 1).
    assert (laptop.viewing.dpi, laptop.viewing.distance_cm) == (98, 60)
    assert laptop.viewing.scale == 1
    # Section 3.2: the MacBook Pro 13" (227 ppi panel) from about 50 cm; its 800 x 600 px
    # images at two device pixels a pixel covered "~ 18 by 13 cm".
    assert (macbook.viewing.dpi, macbook.viewing.distance_cm) == (227, 50)
    width_cm = 800 * 2 / macbook.viewing.dpi * Fraction(254, 100)
    assert round(float(width_cm)) == 18
    assert laptop.rules == {} and macbook.rules == {}


def _write(tmp_path: Path, text: str, name: str = "mine.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_a_profile_holds_its_geometry_gamma_and_a_tuned_rule_set(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        'name = "hall"\ndpi = 14.5\ndistance_cm = 600\ngamma = 2.4\ndate = 2026-12-17\n'
        '[rules.f2]\nname = "f2-hall"\npairs = [[0, 0, 1], [1, 1, 2], [0, 0.85, 2], [1, 0.17, 1]]\n'
        "[model]\nk = 0.35\n",
    )
    profile = load_display(path)
    assert profile.viewing.dpi == Fraction(29, 2) and profile.viewing.distance_cm == 600
    assert profile.gamma == 2.4 and profile.date == "2026-12-17"
    tuned = profile.tuned("f2")
    assert tuned is not None and tuned.name == "f2-hall"
    assert tuned.as_triples()[2] == [0.0, 0.85, 2]
    assert profile.tuned("f6") is None
    assert profile.model == {"k": 0.35}
    document = profile_document(profile)
    assert document["rules"]["f2"]["pairs"][3] == [1.0, 0.17, 1]
    assert any("f2 tuned as f2-hall" in line for line in profile_lines(profile))


def test_a_tuned_rule_set_may_be_a_file_beside_the_profile(tmp_path: Path) -> None:
    _write(tmp_path, 'name = "f6-mine"\npairs = ' + _f6_pairs(0.27, 0.72) + "\n", "f6-mine.toml")
    profile = load_display(_write(tmp_path, 'dpi = 110\nrules.f6 = "f6-mine.toml"\n'))
    tuned = profile.tuned("f6")
    assert tuned is not None and tuned.pairs[1].trigger == 0.27
    assert profile.name == "mine"  # the file's name stands in for a missing name
    assert profile.viewing.distance_cm == 60 and profile.gamma == 2.2


def _f6_pairs(t1: float, t4: float) -> str:
    return f"[[1, 0.52, 1], [0, {t1}, 1], [0, 0.48, 2], [1, {t4}, 2]]"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("distance_cm = 50\n", "missing key 'dpi'"),
        ("dpi = 0\n", "key 'dpi': 0 must be more than 0"),
        ('dpi = "98"\n', "key 'dpi': '98' is not a number"),
        ("dpi = 98\ngamma = 9\n", "key 'gamma': 9 must be a number from 1 to 4"),
        ("dpi = 98\nbrightness = 1\n", "unknown key 'brightness'"),
        ("dpi = 98\n[rules.f9]\npairs = []\n", "key 'rules.f9': name the paper's rule set"),
        ("dpi = 98\n[model]\nk = inf\n", "key 'model.k': inf is not a finite number"),
        ("dpi = 0.01\n", "less than a pixel"),
        ("dpi = 98\n[primaries.cyan.rules.f6]\npairs = []\n", "key 'primaries.cyan': name a"),
        ("dpi = 98\n[primaries.red.f6]\npairs = []\n", "key 'primaries.red': give its tuned"),
        ("dpi = 98\n[primaries.red.rules.f9]\npairs = []\n", "key 'primaries.red.rules.f9'"),
    ],
)
def test_a_bad_profile_is_refused_naming_the_file_and_key(
    tmp_path: Path, text: str, words: str
) -> None:
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as caught:
        load_display(path)
    assert str(caught.value).startswith(str(path))
    assert words in str(caught.value)


def test_a_tuned_rule_set_must_keep_the_papers_pairs(tmp_path: Path) -> None:
    path = _write(tmp_path, "dpi = 98\n[rules.f2]\npairs = [[0, 0, 1], [1, 1, 2]]\n")
    with pytest.raises(RuleSetError, match=r"key 'rules.f2': pairs give levels \[1, 2\]"):
        load_display(path)
    named = _write(tmp_path, 'dpi = 98\n[rules.f2]\nname = "f2"\npairs = [[0, 0, 1]]\n', "n.toml")
    with pytest.raises(RuleSetError, match=r"not f1\.\.f6"):
        load_display(named)


def test_an_unknown_display_name_lists_the_shipped_ones() -> None:
    with pytest.raises(InputError, match="shipped: paper-laptop, paper-macbook"):
        find_display("projector")


PRIMARY_TUNINGS = (
    'dpi = 98\n[rules.f6]\nname = "f6-all"\npairs = ' + _f6_pairs(0.3, 0.7) + "\n"
    '[primaries.red.rules.f6]\nname = "f6-red"\npairs = ' + _f6_pairs(0.28, 0.72) + "\n"
    '[primaries.blue.rules.f6]\nname = "f6-blue"\npairs = ' + _f6_pairs(0.33, 0.68) + "\n"
)


def test_a_profile_holds_each_primarys_own_tuning_and_writes_it_back(tmp_path: Path) -> None:
    profile = load_display(_write(tmp_path, PRIMARY_TUNINGS))
    red, blue = profile.tuned_on("red", "f6"), profile.tuned_on("blue", "f6")
    assert red is not None and red.name == "f6-red" and red.pairs[1].trigger == 0.28
    assert blue is not None and blue.pairs[3].trigger == 0.68
    assert profile.tuned_on("green", "f6") is None and profile.tuned_on("red", "f2") is None
    lines = profile_lines(profile)
    assert any("f6 tuned on the red primary as f6-red" in line for line in lines)
    again = load_display(_write(tmp_path, profile_toml(profile), "again.toml"))
    assert profile_document(again) == profile_document(profile)
    assert again.primaries == profile.primaries and again.rules == profile.rules
