// web/engine.js's refresh measurement under Node, on animation-frame timestamps as browsers
// give them: vsync times coarsened to 0.1 ms (Chromium) or 1 ms (Firefox, Safari), with a
// frame missed now and then. The rate must come out right at 60, 120 and 144 Hz (and
// 59.94), where the median interval is off by the coarsening.
import assert from "node:assert/strict";
import { afterEach, test } from "node:test";

import engine from "../../afterimage_video/web/engine.js";

/**
 * Timestamps of `count` + 1 frames at `rate_hz`, starting at `start`, each floored to a
 * multiple of `coarse` ms; the frames in `missed` are not called back (the browser drew
 * none then), so the interval over them is two periods or more.
 */
function stamps(rateHz, count, { coarse = 0.1, start = 12345.678, missed = [] } = {}) {
  const period = 1000 / rateHz;
  const result = [];
  for (let frame = 0; result.length <= count; frame += 1) {
    if (missed.includes(frame)) continue;
    result.push(Math.floor((start + frame * period) / coarse) * coarse);
  }
  return result;
}

const RATES = [60, 120, 144, 60000 / 1001];

for (const rate of RATES) {
  test(`${rate.toFixed(2)} Hz measured right from 0.1 ms timestamps`, () => {
    const refresh = engine.refreshFromStamps(stamps(rate, 40));
    assert.ok(Math.abs(refresh.rate_hz - rate) < 0.02, `${refresh.rate_hz} Hz`);
    assert.ok(Math.abs(refresh.period_ms - 1000 / rate) < 0.001, `${refresh.period_ms} ms`);
    assert.equal(refresh.samples, 40);
  });

  test(`${rate.toFixed(2)} Hz measured right from 1 ms timestamps`, () => {
    const refresh = engine.refreshFromStamps(stamps(rate, 40, { coarse: 1 }));
    assert.ok(Math.abs(refresh.rate_hz - rate) < 0.1, `${refresh.rate_hz} Hz`);
  });

  test(`${rate.toFixed(2)} Hz measured right past missed frames`, () => {
    // One frame missed, then two in a row: the intervals over them count 2 and 3 frames.
    const given = stamps(rate, 40, { missed: [7, 20, 21] });
    const refresh = engine.refreshFromStamps(given);
    assert.ok(Math.abs(refresh.rate_hz - rate) < 0.02, `${refresh.rate_hz} Hz`);
  });
}

test("the median interval alone is off at 144 Hz: the reason for the line", () => {
  const given = stamps(144, 40);
  const intervals = given.slice(1).map((t, i) => t - given[i]).sort((a, b) => a - b);
  const median = intervals[20];
  assert.ok(Math.abs(1000 / median - 144) > 0.5, `${1000 / median} Hz`);
  assert.ok(Math.abs(engine.refreshFromStamps(given).rate_hz - 144) < 0.02);
});

test("timestamps that do not advance, or too few, are a RangeError", () => {
  assert.throws(() => engine.refreshFromStamps([5]), RangeError);
  assert.throws(() => engine.refreshFromStamps([5, 5, 5]), RangeError);
});

// measureRefresh itself, on a stand-in for the browser's animation frames.
afterEach(() => {
  delete globalThis.requestAnimationFrame;
});

test("measureRefresh reads the given number of intervals off animation frames", async () => {
  const given = stamps(144, 10);
  let next = 0;
  globalThis.requestAnimationFrame = (callback) => {
    const now = given[next];
    next += 1;
    setTimeout(() => callback(now), 0);
    return next;
  };
  const refresh = await engine.measureRefresh(10);
  assert.equal(next, 11);
  assert.equal(refresh.samples, 10);
  assert.ok(Math.abs(refresh.rate_hz - 144) < 0.1, `${refresh.rate_hz} Hz`);
});
