"""The frame-plan rule's table of cases, tests/cases/frame_plan.json, from the rule itself.

The rule: segment k starts on frame round(S_k x fps), S_k being the seconds of every
segment before it, halves rounded up, in exact rational arithmetic (the NTSC rates are
N x 1000/1001 exactly). A sequence is played as the video and the pages lay it out: the
card (if any), the bias and the triggers (the triggers first under normal viewing), the
rest (if any); all of that `plays` times, or as many whole times as reach `duration`.
The paper's durations stand where none are given: 20 s of bias and 5 s for a single
trigger; 30 s of bias, 1.5 s for every trigger but the last and 5 s for the last.

The expected frames are worked out here from those words alone, with fractions: neither
output/timing/timeline.py nor web/frameplan.js is run. tests/test_frame_plan.py checks
output/timing/timeline.py against the table (and that the table is this script's output);
tests/web/frameplan.test.mjs checks frameplan.js's framePlan against it under Node.

After changing a case: python3 tests/cases/make_frame_plan.py
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

TABLE = Path(__file__).with_name("frame_plan.json")


@dataclass(frozen=True)
class Case:
    """One sequence at one rate. Seconds and rates are text, exact as written ("0.05005",
    "30000/1001"); None is the paper's duration. `triggers` is the number of trigger
    images; `trigger_seconds` as the command line takes them (one for all, two for the
    first ones and the last, or one each)."""

    name: str
    why: str
    fps: str
    triggers: int = 1
    bias_seconds: str | None = None
    trigger_seconds: tuple[str, ...] | None = None
    order: str = "afterimage"
    plays: int = 1
    card_seconds: str | None = None
    rest_seconds: str | None = None
    duration: str | None = None


def exact(text: str | None) -> Fraction | None:
    return None if text is None else Fraction(text)


def trigger_seconds(case: Case) -> list[Fraction]:
    count = case.triggers
    if case.trigger_seconds is None:
        if count == 1:
            return [Fraction(5)]
        return [Fraction(3, 2)] * (count - 1) + [Fraction(5)]
    given = [Fraction(text) for text in case.trigger_seconds]
    if len(given) == 1:
        return given * count
    if len(given) == 2 and count > 2:
        return [given[0]] * (count - 1) + [given[1]]
    assert len(given) == count, case.name
    return given


def one_play(case: Case) -> list[tuple[str, Fraction]]:
    """(image, seconds) of one play, in the order shown."""
    bias = exact(case.bias_seconds)
    if bias is None:
        bias = Fraction(20) if case.triggers == 1 else Fraction(30)
    triggers = [(f"trigger-{k}", s) for k, s in enumerate(trigger_seconds(case), 1)]
    shown = [*triggers, ("bias", bias)] if case.order == "normal" else [("bias", bias), *triggers]
    card, rest = exact(case.card_seconds), exact(case.rest_seconds)
    return [*([("card", card)] if card else []), *shown, *([("rest", rest)] if rest else [])]


def plays(case: Case, play: Sequence[tuple[str, Fraction]]) -> int:
    duration = exact(case.duration)
    if duration is None:
        return case.plays
    return max(1, math.ceil(duration / sum(seconds for _, seconds in play)))


def first_frame(seconds: Fraction, fps: Fraction) -> int:
    """round(seconds x fps), halves up: floor(x + 1/2), exactly."""
    return math.floor(seconds * fps + Fraction(1, 2))


def expected(case: Case) -> dict[str, Any]:
    fps = Fraction(case.fps)
    play = one_play(case)
    times = plays(case, play)
    segments = []
    elapsed = Fraction(0)
    for image, seconds in play * times:
        first = first_frame(elapsed, fps)
        elapsed += seconds
        segments.append(
            {"image": image, "first_frame": first, "frames": first_frame(elapsed, fps) - first}
        )
    return {
        "name": case.name,
        "why": case.why,
        "fps": case.fps,
        "timing": {
            "triggers": case.triggers,
            "bias_seconds": case.bias_seconds,
            "trigger_seconds": None if case.trigger_seconds is None else list(case.trigger_seconds),
            "order": case.order,
            "plays": case.plays,
            "card_seconds": case.card_seconds,
            "rest_seconds": case.rest_seconds,
            "duration": case.duration,
        },
        # What the pages get: one play's segments (seconds as exact text) and how many plays.
        "segments": [{"image": image, "seconds": _text(seconds)} for image, seconds in play],
        "plays": times,
        "expected": segments,
        "frames": first_frame(elapsed, fps),
    }


def _text(seconds: Fraction) -> str:
    """A duration as the decimal it was written as (every case's durations are decimals)."""
    places = 0
    while (seconds * 10**places).denominator != 1:
        places += 1
    assert places <= 12, seconds
    scaled = seconds * 10**places
    whole, part = divmod(int(scaled), 10**places)
    return f"{whole}.{part:0{places}d}" if places else str(whole)


# 0.05005 s is 1.5 frames at 30000/1001 fps (0.05005 x 30000/1001 = 1501.5/1001), and
# 3597.54395 s is 71879 x 0.05005 s, 107818.5 frames: cuts that land exactly on a half
# frame hours into a loop, where a floating-point product can fall either side of it.
CASES = (
    Case("paper single trigger, 30 fps", "the paper's 20 s + 5 s (Section 3.2)", "30"),
    Case(
        "paper three triggers, 25 fps",
        "30 s bias, 1.5 s, 1.5 s, 5 s (Section 2.4.4): 37.5 frames rounds the first cut up",
        "25",
        triggers=3,
    ),
    Case("23.976 fps single trigger", "20 s is 479.52 frames at 24000/1001", "24000/1001"),
    Case(
        "29.97 fps, every cut on a half frame",
        "0.05005 s is 1.5 frames: the cuts at 1.5, 3, 4.5, 6 frames go up, stay, up, stay",
        "30000/1001",
        triggers=3,
        bias_seconds="0.05005",
        trigger_seconds=("0.05005",),
        plays=2,
    ),
    Case(
        "59.94 fps with card and rest, three plays",
        "an exhibition loop at 60000/1001; 1.5015 s is 90 frames exactly",
        "60000/1001",
        triggers=2,
        bias_seconds="12.5",
        trigger_seconds=("1.5015", "5"),
        plays=3,
        card_seconds="4",
        rest_seconds="7.2",
    ),
    Case(
        "1 fps, halves",
        "2.5 s and 1.5 s at 1 fps: every other cut falls on a half second",
        "1",
        bias_seconds="2.5",
        trigger_seconds=("1.5",),
        plays=3,
    ),
    Case(
        "240 fps, halves",
        "0.00625 s is 1.5 frames at 240 fps, the shortest segments the rule makes",
        "240",
        triggers=4,
        bias_seconds="0.5",
        trigger_seconds=("0.00625", "0.0125"),
        rest_seconds="0.00625",
        plays=2,
    ),
    Case(
        "120 fps, two durations for four triggers",
        "the first value for all triggers but the last, the second for the last",
        "120",
        triggers=4,
        bias_seconds="30",
        trigger_seconds=("0.3", "5"),
    ),
    Case(
        "50 fps normal viewing",
        "the control order: the triggers first, then the bias (Section 3.1)",
        "50",
        triggers=2,
        order="normal",
    ),
    Case(
        "25 fps exhibition loop by duration",
        "whole plays until 100 s is reached: 39 s a play, so 3 plays",
        "25",
        bias_seconds="20",
        trigger_seconds=("5",),
        card_seconds="4",
        rest_seconds="10",
        duration="100",
    ),
    Case(
        "29.97 fps, 20 hours of half-frame cuts",
        "3597.54395 s (107818.5 frames) and 0.05005 s (1.5 frames), 20 plays: every cut"
        " on a half or a whole frame, up to 2.16 million frames in",
        "30000/1001",
        bias_seconds="3597.54395",
        trigger_seconds=("0.05005",),
        plays=20,
    ),
    Case(
        "23.976 fps, a 10-hour loop",
        "an hour's bias and 1.5 s triggers with card and rest for 10 hours: taken as"
        " 23.976 fps the cuts would drift off 24000/1001's",
        "24000/1001",
        triggers=3,
        bias_seconds="3600",
        trigger_seconds=("1.5", "5"),
        card_seconds="4",
        rest_seconds="10",
        duration="36000",
    ),
    Case(
        "59.94 fps, an hour of short plays",
        "a 48 s play 75 times: 375 cuts at 60000/1001",
        "60000/1001",
        triggers=3,
        rest_seconds="10",
        bias_seconds="30",
        duration="3600",
    ),
    Case(
        "24 fps, a trigger shorter than a frame",
        "0.01 s at 24 fps is 0.24 frames and rounds to none: a video refuses it, the pages skip it",
        "24",
        trigger_seconds=("0.01",),
    ),
)


def table_text() -> str:
    """The table as JSON: a case's fields, then each segment on a line of its own."""
    blocks = []
    for case in CASES:
        found = expected(case)
        lists = {key: found.pop(key) for key in ("segments", "expected")}
        head = json.dumps(found, indent=2)[:-2]
        for key, rows in lists.items():
            lines = ",\n".join(f"    {json.dumps(row)}" for row in rows)
            head += f',\n  "{key}": [\n{lines}\n  ]'
        blocks.append(f"{head}\n}}".replace("\n", "\n  "))
    return "[\n  " + ",\n  ".join(blocks) + "\n]\n"


if __name__ == "__main__":
    TABLE.write_text(table_text(), encoding="utf-8")
