// The frame-plan rule in the browser's code: web/frameplan.js's framePlan, under Node, against
// the table of cases that output/timing/timeline.py is held to as well (tests/cases/frame_plan.json,
// its frames worked out in fractions by tests/cases/make_frame_plan.py; the Python side is
// tests/test_frame_plan.py). Run by `make test` as `node --test`.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";

import engine from "../../afterimage_video/web/engine.js";
import framePlans from "../../afterimage_video/web/frameplan.js";

const TABLE = new URL("../cases/frame_plan.json", import.meta.url);
const CASES = JSON.parse(readFileSync(TABLE, "utf8"));

// One display frame of `fps` frames a second ("30000/1001", "25"), in ms, as exact text.
function periodText(fps) {
  const [frames, seconds = "1"] = fps.split("/");
  return `${1000n * BigInt(seconds)}/${frames}`;
}

// The segments a page is given: every play of the case, seconds as the page's JSON numbers.
function pageSegments(testCase, seconds = Number) {
  const play = testCase.segments.map(({ image, seconds: text }) => ({ image, seconds: seconds(text) }));
  return Array.from({ length: testCase.plays }, () => play).flat();
}

function spans(plan) {
  return plan.map(({ image, first_frame, frames }) => ({ image, first_frame, frames }));
}

test("the engine passes frameplan.js's framePlan on to the pages", () => {
  assert.equal(engine.framePlan, framePlans.framePlan);
});

test("the table holds cases, long ones among them", () => {
  assert.ok(CASES.length >= 10);
  assert.ok(CASES.some((testCase) => testCase.expected.length > 300));
});

for (const testCase of CASES) {
  test(`framePlan: ${testCase.name}`, () => {
    const segments = pageSegments(testCase);
    const plan = framePlans.framePlan(segments, periodText(testCase.fps));
    assert.deepEqual(spans(plan), testCase.expected);
    // The segments' own fields are kept: the player logs them.
    assert.deepEqual(
      plan.map(({ image, seconds }) => ({ image, seconds })),
      segments,
    );
    const last = plan[plan.length - 1];
    assert.equal(last.first_frame + last.frames, testCase.frames);
  });
}

test("durations given as exact text plan as the numbers do", () => {
  for (const testCase of CASES) {
    const plan = framePlans.framePlan(pageSegments(testCase, String), periodText(testCase.fps));
    assert.deepEqual(spans(plan), testCase.expected, testCase.name);
  }
});

test("a period given as a number is taken as the decimal it is written as", () => {
  // 1000, 40 and 20 ms: 1, 25 and 50 fps, whose periods a number holds exactly.
  const whole = CASES.filter((testCase) => ["1", "25", "50"].includes(testCase.fps));
  assert.deepEqual(new Set(whole.map((testCase) => testCase.fps)), new Set(["1", "25", "50"]));
  for (const testCase of whole) {
    const plan = framePlans.framePlan(pageSegments(testCase), 1000 / Number(testCase.fps));
    assert.deepEqual(spans(plan), testCase.expected, testCase.name);
  }
  // A measured 16.7 ms is 59.880... Hz: 20 s is 1197.6 frames, the cut on frame 1198.
  const measured = framePlans.framePlan([{ image: "bias", seconds: 20 }, { image: "t", seconds: 5 }], 16.7);
  assert.deepEqual(spans(measured), [
    { image: "bias", first_frame: 0, frames: 1198 },
    { image: "t", first_frame: 1198, frames: 299 },
  ]);
});

test("a segment of 0 s gets no frame and the next starts where it would have", () => {
  // The calibration's first trial: a rest of 0 s before the bias.
  const rest = { image: { fill: "#808080" }, name: "rest", seconds: 0 };
  const plan = framePlans.framePlan([rest, { image: "bias", seconds: 0.05005 }], "1001/30");
  assert.deepEqual(spans(plan), [
    { image: rest.image, first_frame: 0, frames: 0 },
    { image: "bias", first_frame: 0, frames: 2 },
  ]);
});

test("a duration or period that is no number of 0 or more is refused, by name", () => {
  for (const seconds of [-1, Number.NaN, Infinity, "1,5", "", "1/0"]) {
    assert.throws(
      () => framePlans.framePlan([{ image: "trigger-1", seconds }], 40),
      (error) => error instanceof RangeError && error.message.startsWith("trigger-1 seconds "),
      String(seconds),
    );
  }
  assert.throws(() => framePlans.framePlan([{ image: "bias", seconds: 1 }], 0), RangeError);
  assert.throws(() => framePlans.framePlan([{ image: "bias", seconds: 1 }], -16.7), RangeError);
});

test("a fill's bad duration is refused under the fill's name", () => {
  const rest = { image: { fill: "#808080" }, name: "rest", seconds: -1 };
  assert.throws(() => framePlans.framePlan([rest], 40), /^RangeError: rest seconds -1 is not/);
});
