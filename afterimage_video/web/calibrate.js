// The calibration's arithmetic, free of the page: the adaptive tuning procedure, the
// credit-card and blind-spot geometry, the gamma match, trial images from their maps,
// and the TOML the page downloads. Pure functions of plain values, so that they are
// tested on their own in the browser (tests/web/test_calibrate_js.py).
"use strict";

/**
 * @typedef {"lighter" | "darker" | "even"} Answer
 * @typedef {{ value: number, answer: Answer }} Answered  one trial of the procedure
 * @typedef {{ start: number, low: number, high: number, step: number, tolerance: number,
 *             maxTrials: number }} Spec  the procedure's settings
 * @typedef {{ darker: number | null, lighter: number | null, evens: number[] }} Bracket
 * @typedef {{ history: Answered[], value: number }} Tuning
 * @typedef {{ base: number, slope: number, of: number | null }} Linear
 *     base + slope x values[of]; a constant where `of` is null
 * @typedef {[Linear, Linear, number]} FormRow  a pair's bias and trigger, and its rank
 * @typedef {[number, number, number]} Triple  a pair's bias and trigger intensity, its rank
 * @typedef {{ name: string, pairs: Triple[] }} RuleSet
 * @typedef {RuleSet & { tunes: string }} TunedRules
 * @typedef {{ name: string, dpi: number, distance_cm: number, gamma: number, date: string,
 *             notes: string }} Display
 * @typedef {readonly [number, number, number]} RGB
 * @typedef {{ dpi: number, distance_cm: number }} Viewing  device pixels an inch, distance
 * @typedef {{ edge: RGB, hairline: RGB, channel?: number | undefined,
 *             others?: number | undefined }} Colours
 *     of the crosshair; with `channel` (0 red, 1 green, 2 blue), the trial's greys are that
 *     primary's alone, the other two held at the grey `others` (calibrate --channels)
 * @typedef {{ names: string[], others: number }} Channels  the primaries tuned in turn
 */

const AfterimageCalibrate = (function () {
  // ISO/IEC 7810 ID-1, the size of every credit card and most identity cards.
  const CARD_MM = { width: 85.6, height: 53.98 };
  const MM_PER_INCH = 25.4;
  // The blind spot's centre lies about 13.5 degrees to the temporal side of fixation
  // (Li, Joo, Yeatman & Reinecke 2020, "Controlling for participants' viewing distance
  // in large-scale, psychophysical online experiments using a virtual chinrest",
  // Scientific Reports 10:904).
  const BLIND_SPOT_DEGREES = 13.5;
  /** @type {readonly Answer[]} */
  const ANSWERS = ["lighter", "darker", "even"];

  // ---- The tuning procedure ------------------------------------------------------
  //
  // One parameter p of a rule set (a trigger intensity, or f3's d) is tuned by asking,
  // trial after trial, whether the tuned pair's squares looked lighter, darker or even
  // against the other pair's. Raising p lightens the tuned pair's afterimage (Section
  // 2.3: f rises with t), so "lighter" means p is too high, "darker" too low.
  //
  // The procedure is a bracketing search followed by bisection:
  // - the first trial shows the model's prediction (spec.start);
  // - while only one kind of answer has come ("darker", or "even"), the next value steps
  //   away from the furthest value so answered, the step doubling each time (spec.step,
  //   2 x, 4 x, ...), clamped to [spec.low, spec.high];
  // - once both "lighter" and "darker" have come, the values between the highest
  //   "darker" and the lowest "lighter" hold the even point; the answers "even" split
  //   that bracket into the even range and the gaps at its two edges, and the next
  //   value halves the widest gap;
  // - it stops when every gap is at most spec.tolerance wide, when a step would leave
  //   the range, or after spec.maxTrials trials (8).
  // The tuned value is the middle of the bracket, or of the even range between the
  // midpoints of its edge gaps: where "lighter" and "darker" are equally far.

  /**
   * @param {Partial<Spec>} spec
   * @returns {Spec}
   */
  function tuningSpec(spec) {
    const filled = Object.assign(
      { low: 0, high: 1, step: 0.04, tolerance: 0.03, maxTrials: 8 },
      spec,
    );
    if (!(filled.low < filled.high) || !(filled.step > 0) || !(filled.maxTrials >= 1)) {
      const given = JSON.stringify(spec);
      throw new Error(`tuning spec ${given}: need low < high, step > 0, maxTrials >= 1`);
    }
    const start = filled.start ?? (filled.low + filled.high) / 2;
    return { ...filled, start: clamp(start, filled.low, filled.high) };
  }

  /**
   * @param {number} value
   * @param {number} low
   * @param {number} high
   */
  function clamp(value, low, high) {
    return Math.min(high, Math.max(low, value));
  }

  /**
   * @param {number} value
   * @param {number} places
   */
  function roundTo(value, places) {
    const scale = 10 ** places;
    return Math.round(value * scale) / scale;
  }

  /** @param {readonly Answered[]} history  checked all the same: a caller's typo throws */
  function checkHistory(history) {
    for (const entry of history) {
      if (!ANSWERS.includes(entry.answer)) {
        throw new Error(`answer ${JSON.stringify(entry.answer)}: one of ${ANSWERS.join(", ")}`);
      }
    }
  }

  // What the answers so far tell: the bracket's edges (null while unseen) and the evens.
  /**
   * @param {readonly Answered[]} history
   * @returns {Bracket}
   */
  function bracket(history) {
    checkHistory(history);
    /** @type {number | null} */
    let darker = null;
    /** @type {number | null} */
    let lighter = null;
    /** @type {number[]} */
    const evens = [];
    for (const { value, answer } of history) {
      if (answer === "darker") darker = darker === null ? value : Math.max(darker, value);
      if (answer === "lighter") lighter = lighter === null ? value : Math.min(lighter, value);
      if (answer === "even") evens.push(value);
    }
    evens.sort((a, b) => a - b);
    return { darker, lighter, evens };
  }

  /**
   * The gaps in which an edge of the even range lies, once both edges are bracketed.
   * @param {number} darker
   * @param {number} lighter
   * @param {readonly number[]} evens
   * @returns {[number, number][]}
   */
  function gaps(darker, lighter, evens) {
    const inside = evens.filter((v) => v > darker && v < lighter);
    if (inside.length === 0) return [[darker, lighter]];
    return [
      [darker, inside[0]],
      [inside[inside.length - 1], lighter],
    ];
  }

  /**
   * The next value to show, or null when the procedure has ended.
   * @param {Partial<Spec>} specIn
   * @param {readonly Answered[]} history
   * @returns {number | null}
   */
  function nextValue(specIn, history) {
    const spec = tuningSpec(specIn);
    if (history.length === 0) return roundTo(spec.start, 4);
    if (history.length >= spec.maxTrials) return null;
    const found = bracket(history);
    if (found.darker !== null && found.lighter !== null) {
      const widest = gaps(found.darker, found.lighter, found.evens).reduce((a, b) =>
        Math.abs(b[1] - b[0]) > Math.abs(a[1] - a[0]) ? b : a,
      );
      if (Math.abs(widest[1] - widest[0]) <= spec.tolerance) return null;
      return roundTo((widest[0] + widest[1]) / 2, 4);
    }
    // One side still open: step beyond the furthest value on the seen side.
    const upward = found.lighter === null; // no "lighter" yet: the even point is higher
    const seen = history.filter((e) => (upward ? e.answer !== "lighter" : e.answer !== "darker"));
    const values = seen.map((e) => e.value);
    const frontier = upward ? Math.max(...values) : Math.min(...values);
    const bound = upward ? spec.high : spec.low;
    if (frontier === bound) return null; // the range's end answered: nothing further
    const step = spec.step * 2 ** (seen.length - 1);
    return roundTo(clamp(frontier + (upward ? step : -step), spec.low, spec.high), 4);
  }

  /**
   * The value the answers point to: see the procedure's description above.
   * @param {Partial<Spec>} specIn
   * @param {readonly Answered[]} history
   */
  function estimate(specIn, history) {
    const spec = tuningSpec(specIn);
    if (history.length === 0) return spec.start;
    const found = bracket(history);
    if (found.darker !== null && found.lighter !== null) {
      const edges = gaps(found.darker, found.lighter, found.evens).map(([a, b]) => (a + b) / 2);
      return roundTo((edges[0] + edges[edges.length - 1]) / 2, 4);
    }
    if (found.evens.length > 0) {
      return roundTo((found.evens[0] + found.evens[found.evens.length - 1]) / 2, 4);
    }
    const last = history[history.length - 1].value;
    return roundTo(last, 4);
  }

  /**
   * The whole procedure against an answering function, for tests and dry runs.
   * @param {Partial<Spec>} specIn
   * @param {(value: number) => Answer} answer
   * @returns {Tuning}
   */
  function runTuning(specIn, answer) {
    /** @type {Answered[]} */
    const history = [];
    for (;;) {
      const value = nextValue(specIn, history);
      if (value === null) break;
      history.push({ value, answer: answer(value) });
    }
    return { history, value: estimate(specIn, history) };
  }

  // ---- Geometry ------------------------------------------------------------------

  /**
   * Device pixels per inch from a rectangle matched to a card's width on screen.
   * @param {number} widthCssPx
   * @param {number} devicePixelRatio
   */
  function dpiFromCard(widthCssPx, devicePixelRatio) {
    return (widthCssPx * devicePixelRatio) / (CARD_MM.width / MM_PER_INCH);
  }

  /**
   * The CSS width a card has on a screen of `dpi` device pixels per inch.
   * @param {number} dpi
   * @param {number} devicePixelRatio
   */
  function cardWidthCss(dpi, devicePixelRatio) {
    return (dpi * (CARD_MM.width / MM_PER_INCH)) / devicePixelRatio;
  }

  // The viewing distance (cm) from where the blind spot swallowed a marker, `offsetPx`
  // device pixels from the fixation point, on a screen of `dpi`.
  /**
   * @param {number} offsetPx
   * @param {number} dpi
   */
  function distanceFromBlindSpot(offsetPx, dpi) {
    const offsetCm = (offsetPx / dpi) * 2.54;
    return offsetCm / Math.tan((BLIND_SPOT_DEGREES * Math.PI) / 180);
  }

  /**
   * What the done screen says of the viewing. The trials were drawn for `drawnFor` (the
   * page's --viewing); far from what was measured `here`, the squares subtend other angles
   * than the paper's: the note then says how to make a page for this screen.
   * @param {Viewing} here
   * @param {Viewing} drawnFor
   */
  function viewingNote(here, drawnFor) {
    /** @param {Viewing} viewing */
    const scale = (viewing) => (viewing.dpi / 98) * (viewing.distance_cm / 60);
    const ratio = scale(here) / scale(drawnFor);
    const text = `${Math.round(here.dpi)}@${Math.round(here.distance_cm)}`;
    const measuredLine = `This screen, as measured: --viewing ${text}.`;
    if (Math.abs(ratio - 1) <= 0.15) return measuredLine;
    return (
      `${measuredLine} The trials were drawn for ${drawnFor.dpi}@` +
      `${drawnFor.distance_cm}; for the paper's visual angles, make the page again with` +
      ` afterimage-video calibrate --viewing ${text}.`
    );
  }

  // ---- Gamma ---------------------------------------------------------------------
  //
  // Alternate lines of black and white give half the light of white, whatever the
  // display. A solid grey g that looks the same gives (g / 255) ** gamma = 1 / 2.

  /** @param {number} gamma */
  function greyForGamma(gamma) {
    return Math.round(255 * 0.5 ** (1 / gamma));
  }

  /** @param {number} matched  the solid grey that matched the lines */
  function gammaFromGrey(matched) {
    if (!(matched > 0 && matched < 255)) {
      throw new Error(`grey ${matched}: a match lies within 1..254`);
    }
    return Math.log(0.5) / Math.log(matched / 255);
  }

  // ---- Trial images --------------------------------------------------------------
  //
  // A trial image shows two pairs, the tuned one in the cells of a mask, the other
  // elsewhere. The page is given, per image, the count k of mask pixels in each
  // pixel's blur window (of `area` pixels; area 1 for the unblurred bias) and a code
  // per pixel for the crosshair (0 none, 1 edge, 2 hairline), both made by the
  // package's own image code. The blur of Section 2.2 is the window's mean grey, so
  // a pixel is (g_other x (area - k) + g_tuned x k) / area, rounded half up in whole
  // numbers exactly as the package's box blur rounds: the page's images are the
  // stills the package would write.

  /** @param {number} intensity  0..1 */
  function grey(intensity) {
    return Math.floor(intensity * 255 + 0.5);
  }

  /**
   * @param {number} otherGrey
   * @param {number} tunedGrey
   * @param {number} k
   * @param {number} area
   */
  function blendedGrey(otherGrey, tunedGrey, k, area) {
    const sum = otherGrey * (area - k) + tunedGrey * k;
    return Math.floor((2 * sum + area) / (2 * area));
  }

  /**
   * RGBA pixels (for ImageData) of one trial image.
   * @param {ArrayLike<number>} counts  mask pixels in each pixel's blur window
   * @param {ArrayLike<number>} codes  0 image, 1 the crosshair's edge, 2 its hairlines
   * @param {number} area
   * @param {number} otherIntensity
   * @param {number} tunedIntensity
   * @param {Colours} colours
   */
  function composeImage(counts, codes, area, otherIntensity, tunedIntensity, colours) {
    const out = new Uint8ClampedArray(counts.length * 4);
    const g0 = grey(otherIntensity);
    const g1 = grey(tunedIntensity);
    for (let i = 0; i < counts.length; i += 1) {
      const code = codes[i];
      let rgb;
      if (code === 1) rgb = colours.edge;
      else if (code === 2) rgb = colours.hairline;
      else {
        const g = blendedGrey(g0, g1, counts[i], area);
        rgb = [g, g, g];
        if (colours.channel !== undefined) {
          const held = colours.others ?? 0;
          rgb = [held, held, held];
          rgb[colours.channel] = g;
        }
      }
      out[4 * i] = rgb[0];
      out[4 * i + 1] = rgb[1];
      out[4 * i + 2] = rgb[2];
      out[4 * i + 3] = 255;
    }
    return out;
  }

  // A rule set's pairs [bias, trigger, level] for parameter values: each intensity is
  // {base, slope, of}, base + slope x values[of] (a constant where `of` is null), as
  // rules/tuning.py writes a construction.
  /**
   * @param {Linear} linear
   * @param {readonly number[]} values
   */
  function intensityAt(linear, values) {
    if (linear.of === null) return linear.base;
    return roundTo(linear.base + linear.slope * values[linear.of], 4);
  }

  /**
   * @param {readonly FormRow[]} form
   * @param {readonly number[]} values
   * @returns {Triple[]}
   */
  function pairsAt(form, values) {
    return form.map(([bias, trigger, rank]) => [
      intensityAt(bias, values),
      intensityAt(trigger, values),
      rank,
    ]);
  }

  // ---- Results -------------------------------------------------------------------

  /** @param {string} text */
  function tomlString(text) {
    return JSON.stringify(String(text)); // a JSON string is a TOML basic string
  }

  /** @param {number} value */
  function tomlNumber(value) {
    if (!Number.isFinite(value)) throw new Error(`${value} is not a finite number`);
    return Number.isInteger(value) ? String(value) : String(roundTo(value, 6));
  }

  /** @param {readonly Triple[]} pairs */
  function pairsToml(pairs) {
    const rows = pairs.map((p) => `[${tomlNumber(p[0])}, ${tomlNumber(p[1])}, ${p[2]}]`);
    return `pairs = [${rows.join(", ")}]\n`;
  }

  /**
   * A rule-set file, as `rules show` and `--rules FILE` read it.
   * @param {RuleSet} rules
   */
  function ruleSetToml(rules) {
    return `name = ${tomlString(rules.name)}\n${pairsToml(rules.pairs)}`;
  }

  /**
   * A display profile, as `render --display` reads it, with the tuned rule set in it; with
   * --channels, each primary's own instead ([primaries.red.rules.f6] ...: the greys were not
   * tuned, so the profile claims no grey tuning).
   * @param {Display} display
   * @param {TunedRules | null} rules
   * @param {{ primary: string, rules: TunedRules }[]} [perPrimary]
   */
  function profileToml(display, rules, perPrimary) {
    const lines = [
      "# A display profile written by afterimage-video's calibration page.",
      `name = ${tomlString(display.name)}`,
      `dpi = ${tomlNumber(roundTo(display.dpi, 1))}`,
      `distance_cm = ${tomlNumber(roundTo(display.distance_cm, 1))}`,
      `gamma = ${tomlNumber(roundTo(display.gamma, 2))}`,
      `date = ${tomlString(display.date)}`,
      `notes = ${tomlString(display.notes)}`,
    ];
    let text = `${lines.join("\n")}\n`;
    /** @type {[string, TunedRules][]} */
    const tables = perPrimary
      ? perPrimary.map((each) => [`primaries.${each.primary}.rules.${each.rules.tunes}`, each.rules])
      : rules
        ? [[`rules.${rules.tunes}`, rules]]
        : [];
    for (const [table, tuned] of tables) {
      text += `\n[${table}]\nname = ${tomlString(tuned.name)}\n${pairsToml(tuned.pairs)}`;
    }
    return text;
  }

  // calibrate --channels: every parameter is tuned once per primary, the values in that
  // order (all of red's, then green's, then blue's); each primary gets a rule set of its own.
  /**
   * @param {{ tunes: string, form: FormRow[] }} rules
   * @param {readonly number[]} values  every primary's, in turn
   * @param {Channels} channels
   * @param {string} display
   * @returns {TunedRules[]}
   */
  function channelRuleSets(rules, values, channels, display) {
    const count = values.length / channels.names.length;
    return channels.names.map((name, index) => ({
      name: `${rules.tunes}-${name}-${display}`,
      tunes: rules.tunes,
      pairs: pairsAt(rules.form, values.slice(index * count, (index + 1) * count)),
    }));
  }

  /**
   * The values of the primary that parameter `index` belongs to (all of them without
   * channels): the construction's own parameters, for its pairs.
   * @param {readonly number[]} values
   * @param {number} index
   * @param {Channels | undefined} channels
   */
  function ownValues(values, index, channels) {
    if (channels === undefined) return values;
    const count = values.length / channels.names.length;
    const start = Math.floor(index / count) * count;
    return values.slice(start, start + count);
  }

  return Object.freeze({
    ANSWERS,
    BLIND_SPOT_DEGREES,
    CARD_MM,
    blendedGrey,
    bracket,
    cardWidthCss,
    channelRuleSets,
    composeImage,
    distanceFromBlindSpot,
    dpiFromCard,
    estimate,
    gammaFromGrey,
    grey,
    greyForGamma,
    nextValue,
    ownValues,
    pairsAt,
    profileToml,
    ruleSetToml,
    runTuning,
    tuningSpec,
    viewingNote,
  });
})();

// An element id'd "module" would be a global of that name too: hence the exports check.
if (typeof module === "object" && module !== null && "exports" in module) {
  module.exports = AfterimageCalibrate;
} else {
  window.AfterimageCalibrate = AfterimageCalibrate;
}
