// What a trial saves, from an engine log with a miss in it.
import assert from "node:assert/strict";
import { test } from "node:test";

import { fitsSummary, missedFrames, savedOnsets } from "../src/data.js";

const LOG = [
  { image: "bias", onset_ms: 1000, frame: 0, planned_frame: 0, frames: 6, missed: 2, missed_frames: [4], skipped: false },
  // All of trigger-1's frames passed during the miss: it never went up.
  { image: "trigger-1", onset_ms: null, frame: null, planned_frame: 6, frames: 1, missed: 1, missed_frames: [], skipped: true },
  { image: "trigger-2", onset_ms: 1116.7, frame: 7, planned_frame: 7, frames: 3, missed: 0, missed_frames: [], skipped: false },
];

test("onsets count from the first image's, and keep what the engine logged", () => {
  assert.deepEqual(
    savedOnsets(LOG).map((o) => [o.image, o.onset_ms === null ? null : Math.round(o.onset_ms * 10) / 10, o.frame, o.planned_frame, o.missed, o.skipped]),
    [
      ["bias", 0, 0, 0, 2, false],
      ["trigger-1", null, null, 6, 1, true],
      ["trigger-2", 116.7, 7, 7, 0, false],
    ],
  );
  assert.deepEqual(Object.keys(savedOnsets(LOG)[0]), ["image", "onset_ms", "frame", "planned_frame", "frames", "missed", "skipped"]);
});

test("a frame missed is counted once, on the image that was up", () => {
  assert.equal(missedFrames(LOG), 2);
  assert.equal(missedFrames([]), 0);
});

test("1:1 only if every fit of the showing was, with every reason once", () => {
  const good = { one_to_one: true, dpr: 2, window: [2000, 1520], problems: [] };
  const small = { one_to_one: false, dpr: 1, window: [640, 480], problems: ["the window is small"] };
  assert.deepEqual(fitsSummary([good, good]), { one_to_one: true, fit_problems: [] });
  assert.deepEqual(fitsSummary([good, small, small]), { one_to_one: false, fit_problems: ["the window is small"] });
  assert.deepEqual(fitsSummary([]), { one_to_one: false, fit_problems: [] });
});
