"""The frame-plan rule in Python: output/timing/timeline.py against the table of cases that
web/frameplan.js is held to as well (tests/cases/frame_plan.json, tests/web/frameplan.test.mjs).

The table's expected frames are worked out from the rule's definition in fractions by
tests/cases/make_frame_plan.py; here the table is checked to be that script's output, and
timeline.py's plan, and the page data the player is given, to be what the table says.
"""

from __future__ import annotations

import json
from fractions import Fraction
from typing import Any

import pytest
from cases.make_frame_plan import TABLE, table_text

from afterimage_video.errors import InputError
from afterimage_video.output.timing.timeline import Timing, cut_segments, plan, played
from afterimage_video.sequences.sweep import SweepRequest, clip_timeline
from afterimage_video.web.player import segments_data, sequence_segments

CASES: list[dict[str, Any]] = json.loads(TABLE.read_text(encoding="utf-8"))


def exact(text: str | None) -> Fraction | None:
    return None if text is None else Fraction(text)


def timing_of(case: dict[str, Any]) -> Timing:
    given = case["timing"]
    triggers = given["trigger_seconds"]
    return Timing(
        fps=Fraction(case["fps"]),
        bias_seconds=exact(given["bias_seconds"]),
        trigger_seconds=None if triggers is None else tuple(Fraction(t) for t in triggers),
        order=given["order"],
        plays=given["plays"],
        card_seconds=exact(given["card_seconds"]),
        rest_seconds=exact(given["rest_seconds"]),
        duration=exact(given["duration"]),
    )


def by_name(names: list[str]) -> list[Any]:
    return [pytest.param(case, id=case["name"]) for case in CASES if case["name"] in names]


def test_the_table_is_what_its_generator_writes() -> None:
    assert TABLE.read_text(encoding="utf-8") == table_text()


def test_the_table_covers_ntsc_rates_long_loops_rests_halves_1_and_240_fps() -> None:
    rates = {Fraction(case["fps"]) for case in CASES}
    assert {Fraction(24000, 1001), Fraction(30000, 1001), Fraction(60000, 1001)} <= rates
    assert {Fraction(1), Fraction(240)} <= rates
    assert max(case["frames"] / Fraction(case["fps"]) for case in CASES) > 10 * 3600
    assert any(case["timing"]["rest_seconds"] for case in CASES)
    assert any(case["timing"]["duration"] for case in CASES)
    # Cuts exactly on a half frame, which the rule rounds up.
    assert len([case for case in CASES if any(cut.denominator == 2 for cut in cuts(case))]) >= 4


def seconds_shown(case: dict[str, Any]) -> list[str]:
    return [segment["seconds"] for segment in case["segments"]] * case["plays"]


def cuts(case: dict[str, Any]) -> list[Fraction]:
    """Where each segment of a case ends, in frames: cumulative seconds x fps, exactly."""
    fps, elapsed, found = Fraction(case["fps"]), Fraction(0), []
    for seconds in seconds_shown(case):
        elapsed += Fraction(seconds)
        found.append(elapsed * fps)
    return found


def expected_spans(case: dict[str, Any]) -> list[tuple[str, int, int]]:
    return [(row["image"], row["first_frame"], row["frames"]) for row in case["expected"]]


PLANNED = [c["name"] for c in CASES if all(row["frames"] > 0 for row in c["expected"])]
REFUSED = [c["name"] for c in CASES if c["name"] not in PLANNED]


@pytest.mark.parametrize("case", by_name(PLANNED))
def test_the_timeline_starts_every_segment_on_the_tables_frame(case: dict[str, Any]) -> None:
    planned = plan(timing_of(case), case["timing"]["triggers"])
    segments = planned.timeline.segments
    assert [(s.image, s.first_frame, s.frame_count) for s in segments] == expected_spans(case)
    assert planned.timeline.frame_count == case["frames"]
    assert planned.plays == case["plays"]


@pytest.mark.parametrize("case", by_name(PLANNED + REFUSED))
def test_one_play_is_the_tables_segments(case: dict[str, Any]) -> None:
    play, plays = played(timing_of(case), case["timing"]["triggers"])
    assert [(image, seconds) for image, seconds in play] == [
        (segment["image"], Fraction(segment["seconds"])) for segment in case["segments"]
    ]
    assert plays == case["plays"]


@pytest.mark.parametrize("case", by_name(PLANNED + REFUSED))
def test_the_player_is_given_the_tables_segments_every_play(case: dict[str, Any]) -> None:
    """What frameplan.test.mjs gives framePlan is what the player page's data holds."""
    shown = sequence_segments(timing_of(case), case["timing"]["triggers"])
    assert segments_data(shown) == [
        {"image": segment["image"], "seconds": float(Fraction(segment["seconds"]))}
        for segment in case["segments"] * case["plays"]
    ]


@pytest.mark.parametrize("case", by_name(REFUSED))
def test_a_video_refuses_a_segment_the_rule_gives_no_frame(case: dict[str, Any]) -> None:
    (empty, *_) = [row["image"] for row in case["expected"] if row["frames"] == 0]
    with pytest.raises(InputError, match=f"^{empty}: .* is less than one frame"):
        plan(timing_of(case), case["timing"]["triggers"])


@pytest.mark.parametrize("case", by_name(PLANNED + REFUSED))
def test_the_one_cutting_rule_gives_the_tables_frames_segments_of_none_included(
    case: dict[str, Any],
) -> None:
    """timeline.cut_segments, which every timeline is cut by (a video's plan, the sweep's
    clips), on the table's durations as they are played: a refused case's empty segment
    comes out with no frames, for its caller to refuse."""
    shown = [(s["image"], Fraction(s["seconds"])) for s in case["segments"]] * case["plays"]
    segments = cut_segments(shown, Fraction(case["fps"]))
    assert [(s.image, s.first_frame, s.frame_count) for s in segments] == expected_spans(case)


@pytest.mark.parametrize("fps", [Fraction(24000, 1001), Fraction(30000, 1001), Fraction(240)])
def test_a_sweep_clip_is_cut_by_the_same_rule(fps: Fraction) -> None:
    """Card 4 s, bias 20.02 s, trigger 5.005 s: each cut on round(cumulative seconds x fps),
    halves up, worked out here from the seconds alone."""
    durations = (Fraction(4), Fraction(2002, 100), Fraction(5005, 1000))
    card, bias, trigger = durations
    # The clip's timeline reads only the durations and the rate.
    request = SweepRequest(None, None, (), card_seconds=card, bias_seconds=bias,  # type: ignore[arg-type]
                           trigger_seconds=trigger, fps=fps)  # fmt: skip
    ends = [sum(durations[: k + 1], Fraction(0)) * fps for k in range(3)]
    cuts = [0, *(int(end + Fraction(1, 2)) for end in ends)]
    timeline = clip_timeline(request)
    assert [(s.image, s.first_frame, s.frame_count) for s in timeline.segments] == [
        (image, cuts[k], cuts[k + 1] - cuts[k])
        for k, image in enumerate(("card", "bias", "trigger-1"))
    ]
