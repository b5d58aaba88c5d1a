/*
 * The frame-plan rule of the browser pages, as output/timing/timeline.py has it for the videos:
 * segment k starts on display frame round(S_k / period), S_k the seconds of the segments
 * before it, halves rounded up, so that cuts never drift. The pages inline this file as a
 * classic script before engine.js (AfterimageFramePlan, which the engine passes on as
 * AfterimageEngine.framePlan); under Node it is a CommonJS module. Both implementations
 * are tested against one table of cases, tests/cases/frame_plan.json.
 *
 *   framePlan(segments, period_ms) -> [{...segment, first_frame, frames}]
 *       Segments [{image, seconds}] to display frames, exactly: seconds and period_ms are
 *       read as the decimals they are written as (a number as the shortest decimal that
 *       gives it, which is what the page's JSON holds) or as fractions such as "1001/30"
 *       (the period of 29.97 Hz), and counted in whole numbers. An image is a name of the
 *       page's images, or a fill {fill: "#rrggbb"} (a rest, a blank). A segment shorter
 *       than a frame gets 0 frames (the engine skips it). A duration or period that is no
 *       number of 0 or more (a period of 0 neither) is a RangeError naming it.
 *
 *   segmentName(segment) -> text
 *       The name a segment goes by in logs and errors: its image's, or its own (a fill's
 *       `name`, or "fill").
 */
"use strict";

/**
 * @typedef {{ fill: string }} Fill  a solid colour: a rest, a blank
 * @typedef {{ image: string | Fill, seconds: number | string, name?: string }} Segment
 *     one image on screen: a name of the images' map, or a fill (named `name` in the log)
 * @typedef {{ first_frame: number, frames: number }} Frames
 * @typedef {Segment & Frames} Planned  a segment with its display frames
 * @typedef {{ top: bigint, bottom: bigint }} Ratio  top / bottom exactly, in lowest terms
 */

const AfterimageFramePlan = (function () {
  // The frame plan in whole numbers: a floating-point product puts a cut that falls on a
  // half frame (0.50625 s at 240 fps is frame 121.5) either side of the half, and the
  // browser then cuts a frame before the video does.
  const FRACTION = /^(\d+)\/(\d+)$/;
  const DECIMAL = /^(\d*)(?:\.(\d*))?(?:e([+-]?\d+))?$/i;

  /**
   * @param {bigint} a
   * @param {bigint} b
   */
  function gcd(a, b) {
    while (b) [a, b] = [b, a % b];
    return a;
  }

  /**
   * @param {bigint} top
   * @param {bigint} bottom
   * @returns {Ratio}
   */
  function ratio(top, bottom) {
    const divisor = gcd(top, bottom);
    return { top: top / divisor, bottom: bottom / divisor };
  }

  /**
   * @param {Ratio} a
   * @param {Ratio} b
   */
  function add(a, b) {
    return ratio(a.top * b.bottom + b.top * a.bottom, a.bottom * b.bottom);
  }

  /**
   * @param {number | string} value
   * @param {string} what  its name, for the error
   * @returns {Ratio}
   */
  function exactValue(value, what) {
    const text = typeof value === "number" ? String(value) : String(value).trim();
    const fraction = FRACTION.exec(text);
    if (fraction && BigInt(fraction[2]) > 0n) {
      return ratio(BigInt(fraction[1]), BigInt(fraction[2]));
    }
    const decimal = DECIMAL.exec(text);
    if (!decimal || !(decimal[1] || decimal[2])) {
      throw new RangeError(`${what} ${JSON.stringify(value)} is not a number of 0 or more`);
    }
    const [, whole = "", part = "", exponent = "0"] = decimal;
    const digits = BigInt(whole + part);
    const shift = Number(exponent) - part.length;
    return shift >= 0
      ? ratio(digits * 10n ** BigInt(shift), 1n)
      : ratio(digits, 10n ** BigInt(-shift));
  }

  /**
   * round(seconds x 1000 / period in ms), halves up: floor((2 x frames + 1) / 2).
   * @param {Ratio} seconds
   * @param {Ratio} period  in ms
   */
  function frameAt(seconds, period) {
    const twice = 2000n * seconds.top * period.bottom + seconds.bottom * period.top;
    return Number(twice / (2n * seconds.bottom * period.top));
  }

  /** @param {Segment} segment */
  function segmentName(segment) {
    return typeof segment.image === "string" ? segment.image : segment.name || "fill";
  }

  /**
   * @template {Segment} S
   * @param {readonly S[]} segments
   * @param {number | string} periodMs
   * @returns {(S & Frames)[]}
   */
  function framePlan(segments, periodMs) {
    const period = exactValue(periodMs, "period_ms");
    if (period.top === 0n) throw new RangeError("period_ms 0: a frame lasts more than 0 ms");
    let elapsed = ratio(0n, 1n);
    return segments.map((segment) => {
      const first = frameAt(elapsed, period);
      elapsed = add(elapsed, exactValue(segment.seconds, `${segmentName(segment)} seconds`));
      return { ...segment, first_frame: first, frames: frameAt(elapsed, period) - first };
    });
  }

  return { framePlan, segmentName };
})();

// An element id'd "module" would be a global of that name too: hence the exports check.
if (typeof module === "object" && module !== null && "exports" in module) {
  module.exports = AfterimageFramePlan;
} else {
  window.AfterimageFramePlan = AfterimageFramePlan;
}
