// The trial's sequence from its parameters, against the table of cases that the videos'
// timeline (output/timing/timeline.py) and the pages' frame plan (web/frameplan.js) are held to:
// the same durations, order and display frames for every case a single play can show.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";

import engine from "../../../afterimage_video/web/engine.js";
import {
  biasDuration,
  imageUrls,
  responseKind,
  showingSegments,
  surroundColour,
  triggerDurations,
} from "../src/sequence.js";

const CASES = JSON.parse(
  readFileSync(new URL("../../../tests/cases/frame_plan.json", import.meta.url), "utf8"),
);
// A trial shows one play: no card, no rest, no duration to fill.
const SINGLE = CASES.filter(
  ({ timing }) => timing.card_seconds === null && timing.rest_seconds === null && timing.duration === null,
);

const number = (text) => (text === null ? null : Number(text));

// One display frame of `fps` frames a second ("30000/1001", "25"), in ms, as exact text.
function periodText(fps) {
  const [frames, seconds = "1"] = fps.split("/");
  return `${1000n * BigInt(seconds)}/${frames}`;
}

test("the table has cases a trial can show", () => {
  assert.ok(SINGLE.length >= 8, `${SINGLE.length} cases`);
});

for (const entry of SINGLE) {
  test(`${entry.name}: the segments and frames of the table`, () => {
    const { timing } = entry;
    const given = {
      bias_seconds: number(timing.bias_seconds),
      trigger_seconds: timing.trigger_seconds === null ? null : timing.trigger_seconds.map(Number),
      order: timing.order,
    };
    const segments = showingSegments(given, timing.triggers);
    const onePlay = entry.segments.slice(0, timing.triggers + 1);
    assert.deepEqual(
      segments.map((s) => [s.image, s.seconds]),
      onePlay.map((s) => [s.image, Number(s.seconds)]),
    );
    const plan = engine.framePlan(segments, periodText(entry.fps));
    assert.deepEqual(
      plan.map((s) => [s.image, s.first_frame, s.frames]),
      entry.expected.slice(0, timing.triggers + 1).map((s) => [s.image, s.first_frame, s.frames]),
    );
  });
}

test("the paper's durations where none are given", () => {
  assert.equal(biasDuration(null, 1), 20);
  assert.equal(biasDuration(undefined, 3), 30);
  assert.deepEqual(triggerDurations(null, 1), [5]);
  assert.deepEqual(triggerDurations(null, 3), [1.5, 1.5, 5]);
  assert.deepEqual(triggerDurations(2, 3), [2, 2, 2]);
  assert.deepEqual(triggerDurations([1, 4], 4), [1, 1, 1, 4]);
});

test("durations that do not fit the triggers are refused, naming the parameter", () => {
  assert.throws(() => triggerDurations([1, 2], 1), /trigger_seconds has 2 values for 1 trigger images; give one/);
  assert.throws(() => triggerDurations([1, 2, 3], 2), /give one \(both alike\) or two \(one each\)/);
  assert.throws(() => triggerDurations([1, -2], 2), /trigger_seconds\[1\] -2 is no number of seconds over 0/);
  assert.throws(() => biasDuration(0, 1), /bias_seconds 0 is no number of seconds over 0/);
  assert.throws(() => showingSegments({ order: "reverse" }, 1), /order "reverse" is not one of afterimage, normal/);
});

test("normal viewing shows the triggers first, then the bias", () => {
  const segments = showingSegments({ order: "normal", bias_seconds: 20, trigger_seconds: 20 }, 2);
  assert.deepEqual(segments.map((s) => s.image), ["trigger-1", "trigger-2", "bias"]);
});

test("the surround is a grey level", () => {
  assert.equal(surroundColour(0), "#000000");
  assert.equal(surroundColour(108), "#6c6c6c");
  assert.equal(surroundColour(255), "#ffffff");
  for (const wrong of [256, -1, 1.5, "128", null]) {
    assert.throws(() => surroundColour(wrong), /surround .* is no grey level 0\.\.255/);
  }
});

test("the images by the names the log uses, and what is missing said", () => {
  assert.deepEqual(imageUrls("b.png", ["t1.png", "t2.png"]), {
    bias: "b.png",
    "trigger-1": "t1.png",
    "trigger-2": "t2.png",
  });
  assert.throws(() => imageUrls("", ["t.png"]), /bias: give the bias image's URL/);
  assert.throws(() => imageUrls("b.png", []), /triggers: give the trigger images' URLs/);
});

test("the response kinds", () => {
  assert.equal(responseKind(undefined), "none");
  assert.equal(responseKind("keys"), "keys");
  assert.throws(() => responseKind("mouse"), /response "mouse" is not one of none, keys, text/);
});
