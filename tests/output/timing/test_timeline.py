"""The timeline: the paper's durations, exact cut frames at any frame rate, the control order."""

from __future__ import annotations

import re
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import pytest
from errorlines import the_error_line
from hypothesis import given
from hypothesis import strategies as st

from afterimage_video.errors import InputError
from afterimage_video.output.timing.timeline import Timing, parse_seconds, parse_seconds_list, plan


def spans(timing: Timing, triggers: int = 1) -> list[tuple[str, int, int]]:
    timeline = plan(timing, triggers).timeline
    return [(s.image, s.first_frame, s.frame_count) for s in timeline.segments]


def test_single_trigger_is_20_s_of_bias_then_5_s_of_trigger_at_30_fps() -> None:
    assert spans(Timing()) == [("bias", 0, 600), ("trigger-1", 600, 150)]


def test_several_triggers_get_30_s_bias_then_1_5_s_each_and_5_s_for_the_last() -> None:
    assert spans(Timing(), triggers=3) == [
        ("bias", 0, 900),
        ("trigger-1", 900, 45),
        ("trigger-2", 945, 45),
        ("trigger-3", 990, 150),
    ]


def test_normal_viewing_shows_the_triggers_first_then_the_bias() -> None:
    assert spans(Timing(order="normal"), triggers=2) == [
        ("trigger-1", 0, 45),
        ("trigger-2", 45, 150),
        ("bias", 195, 900),
    ]


@pytest.mark.parametrize("fps", [24, 25, 30, 50, 60])
def test_the_standard_sequence_cuts_on_frame_20_s_times_fps(fps: int) -> None:
    planned = plan(Timing(fps=fps), 1)
    assert spans(Timing(fps=fps)) == [("bias", 0, 20 * fps), ("trigger-1", 20 * fps, 5 * fps)]
    assert planned.timeline.frame_count == 25 * fps
    assert planned.notes == ()


def test_a_duration_that_is_not_whole_frames_rounds_the_cut_and_says_so() -> None:
    # 30 s + 1.5 s at 25 fps is frame 787.5: the cut rounds half up, to 788.
    planned = plan(Timing(fps=25), 2)
    segments = planned.timeline.segments
    assert [(s.first_frame, s.frame_count) for s in segments] == [(0, 750), (750, 38), (788, 125)]
    assert len(planned.notes) == 1
    assert "trigger-1" in planned.notes[0] and "37.5 frames" in planned.notes[0]


def test_cuts_follow_cumulative_time_so_rounding_never_accumulates() -> None:
    timing = Timing(fps=24, bias_seconds=Fraction(1, 10), trigger_seconds=(Fraction(1, 10),) * 9)
    firsts = [s.first_frame for s in plan(timing, 9).timeline.segments]
    # Segment k starts at round(k * 0.1 s * 24): 0, 2.4, 4.8, 7.2, 9.6, 12, 14.4, ...
    assert firsts == [0, 2, 5, 7, 10, 12, 14, 17, 19, 22]


@given(
    fps=st.sampled_from([24, 25, 30, 50, 60]),
    tenths=st.lists(st.integers(1, 400), min_size=2, max_size=6),
)
def test_every_segment_starts_on_round_of_its_cumulative_seconds(
    fps: int, tenths: list[int]
) -> None:
    seconds = [Fraction(t, 10) for t in tenths]
    timing = Timing(fps=fps, bias_seconds=seconds[0], trigger_seconds=tuple(seconds[1:]))
    timeline = plan(timing, len(seconds) - 1).timeline
    elapsed = Fraction(0)
    for segment, duration in zip(timeline.segments, seconds, strict=True):
        assert segment.first_frame == int(elapsed * fps + Fraction(1, 2))
        elapsed += duration
    assert timeline.frame_count == int(elapsed * fps + Fraction(1, 2))


def test_two_trigger_durations_for_three_triggers_mean_first_ones_and_last() -> None:
    timing = Timing(trigger_seconds=(Fraction(1), Fraction(2)))
    assert [s.frame_count for s in plan(timing, 3).timeline.segments] == [900, 30, 30, 60]


def test_playing_twice_repeats_every_segment_back_to_back() -> None:
    assert spans(Timing(plays=2)) == [
        ("bias", 0, 600),
        ("trigger-1", 600, 150),
        ("bias", 750, 600),
        ("trigger-1", 1350, 150),
    ]


def test_seconds_are_parsed_as_exact_decimals() -> None:
    assert parse_seconds("1.5") == Fraction(3, 2)
    assert parse_seconds_list("1.5,5") == (Fraction(3, 2), Fraction(5))
    assert parse_seconds("0.1") * 3 == Fraction(3, 10)


@pytest.mark.parametrize("text", ["", "abc", "-1", "0", "1,,2"])
def test_bad_seconds_are_refused_with_the_value_named(text: str) -> None:
    with pytest.raises(InputError, match="trigger"):
        parse_seconds_list(text)


@pytest.mark.parametrize("fps", [0, -30, 241, 29.97])
def test_frame_rates_must_be_whole_and_in_range(fps: object) -> None:
    with pytest.raises(InputError, match="frame rate"):
        Timing(fps=fps)  # type: ignore[arg-type]


def test_a_segment_shorter_than_a_frame_is_refused() -> None:
    with pytest.raises(InputError, match="less than one frame"):
        plan(Timing(fps=24, trigger_seconds=(Fraction(1, 100),)), 1)


def test_the_wrong_number_of_trigger_durations_is_refused() -> None:
    with pytest.raises(InputError, match="3 values for 2 trigger images"):
        plan(Timing(trigger_seconds=(Fraction(1),) * 3), 2)


@pytest.mark.parametrize(
    ("given", "triggers", "words"),
    [
        (2, 1, "1.5,5: 2 values for 1 trigger image; give one value"),
        (3, 1, "1.5,5,5: 3 values for 1 trigger image; give one value"),
        (3, 2, "1.5,5,5: 3 values for 2 trigger images; give one value (both alike) or two"),
        (4, 3, "4 values for 3 trigger images; give 1 (all alike), 3 (one each) or 2 (the first"),
        (3, 5, "3 values for 5 trigger images; give 1 (all alike), 5 (one each) or 2"),
    ],
)
def test_the_wrong_number_of_trigger_durations_is_worded_for_the_case(
    given: int, triggers: int, words: str
) -> None:
    durations = (Fraction(3, 2), *(Fraction(5),) * (given - 1))
    with pytest.raises(InputError) as caught:
        plan(Timing(trigger_seconds=durations), triggers)
    assert words in str(caught.value)
    if triggers < 3:
        assert "3 or more" not in str(caught.value) and "first ones" not in str(caught.value)


def test_two_durations_for_one_target_on_the_command_line(run_cli, tmp_path: Path) -> None:
    status, _, err = run_cli(
        "render", "--pattern", "solid:2", "--trigger-seconds", "1.5,5", "-o", tmp_path / "x.mp4"
    )
    assert status == 2
    assert the_error_line(err) == (
        "afterimage-video: error: --trigger-seconds: trigger durations 1.5,5: 2 values for"
        " 1 trigger image; give one value"
    )


@pytest.mark.parametrize(
    ("keywords", "words"),
    [
        ({"bias_seconds": Fraction(3601)}, "more than 3600 s (1 hour)"),
        ({"trigger_seconds": (Fraction(1, 1000),)}, "shorter than one frame"),
        ({"plays": 0}, "play 1..65536 times, not 0"),
        ({"plays": 65537}, "play 1..65536 times, not 65537"),
    ],
)
def test_timings_out_of_bounds_are_refused_whoever_makes_them(
    keywords: dict[str, object], words: str
) -> None:
    with pytest.raises(InputError, match=re.escape(words)):
        Timing(**keywords)  # type: ignore[arg-type]


def test_a_plan_longer_than_24_hours_is_refused_before_any_segment_is_made() -> None:
    timing = Timing(bias_seconds=Fraction(3600), trigger_seconds=(Fraction(3600),), plays=13)
    with pytest.raises(InputError, match=r"lasts 93600 s \(26 hours\); 24 hours at most"):
        plan(timing, 1)
    assert plan(replace(timing, plays=12), 1).timeline.seconds == 24 * 3600
