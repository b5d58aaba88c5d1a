/*
 * What a trial shows, worked out from its parameters before anything is drawn: the images in
 * the order shown with their seconds (the paper's durations where none are given), the
 * parameters checked with messages that name the parameter, and the surround as a colour.
 * Pure functions, tested under Node (test/sequence.test.mjs) against the table of cases that
 * the videos' timeline (output/timing/timeline.py) is held to, tests/cases/frame_plan.json.
 */

/**
 * @typedef {{ image: string, seconds: number }} Shown  one image on screen for `seconds`
 * @typedef {{ bias_seconds?: number | null, trigger_seconds?: number | number[] | null,
 *             order?: string }} Timing
 */

export const ORDERS = ["afterimage", "normal"];
export const RESPONSES = ["none", "keys", "text"];

// The paper's durations: one trigger 5 s after 20 s of bias (Section 3.2); several
// triggers after 30 s of bias, 1.5 s each but the last, 5 s the last (Section 2.4.4).
const SINGLE_BIAS_SECONDS = 20;
const SINGLE_TRIGGER_SECONDS = 5;
const MULTI_BIAS_SECONDS = 30;
const MULTI_FIRST_TRIGGER_SECONDS = 1.5;
const MULTI_LAST_TRIGGER_SECONDS = 5;

/**
 * @param {unknown} value
 * @param {string} what  the parameter, for the message
 * @returns {number}
 */
function seconds(value, what) {
  if (typeof value !== "number" || !Number.isFinite(value) || value <= 0) {
    throw new RangeError(`afterimage: ${what} ${JSON.stringify(value)} is no number of seconds over 0`);
  }
  return value;
}

/**
 * The bias's seconds: the given ones, or the paper's for one trigger or several.
 * @param {number | null | undefined} given
 * @param {number} triggers
 */
export function biasDuration(given, triggers) {
  if (given === null || given === undefined) {
    return triggers === 1 ? SINGLE_BIAS_SECONDS : MULTI_BIAS_SECONDS;
  }
  return seconds(given, "bias_seconds");
}

/**
 * One duration per trigger, by output/timing/timeline.py's rule: none given, the paper's; one, every
 * trigger gets it; two for three or more triggers, the first for all but the last; else one
 * per trigger.
 * @param {number | readonly number[] | null | undefined} given
 * @param {number} triggers
 * @returns {number[]}
 */
export function triggerDurations(given, triggers) {
  if (given === null || given === undefined) {
    if (triggers === 1) return [SINGLE_TRIGGER_SECONDS];
    return [
      ...Array(triggers - 1).fill(MULTI_FIRST_TRIGGER_SECONDS),
      MULTI_LAST_TRIGGER_SECONDS,
    ];
  }
  const list = Array.isArray(given) ? [...given] : [given];
  list.forEach((value, k) => seconds(value, list.length > 1 ? `trigger_seconds[${k}]` : "trigger_seconds"));
  if (list.length === triggers) return list;
  if (list.length === 1) return Array(triggers).fill(list[0]);
  if (list.length === 2 && triggers > 2) return [...Array(triggers - 1).fill(list[0]), list[1]];
  const right =
    triggers === 1
      ? "give one"
      : triggers === 2
        ? "give one (both alike) or two (one each)"
        : `give 1 (all alike), ${triggers} (one each) or 2 (the first ones, the last)`;
  throw new RangeError(
    `afterimage: trigger_seconds has ${list.length} values for ${triggers} trigger images; ${right}`,
  );
}

/**
 * The images of one showing in the order shown: the bias then the triggers ("afterimage"),
 * or the triggers first, then the bias ("normal" viewing, the paper's control, Section 3.1).
 * @param {Timing} timing
 * @param {number} triggers  how many trigger images, 1 or more
 * @returns {Shown[]}
 */
export function showingSegments(timing, triggers) {
  const order = timing.order ?? "afterimage";
  if (!ORDERS.includes(order)) {
    throw new RangeError(`afterimage: order ${JSON.stringify(order)} is not one of ${ORDERS.join(", ")}`);
  }
  if (!Number.isInteger(triggers) || triggers < 1) {
    throw new RangeError("afterimage: triggers: give at least one trigger image");
  }
  const bias = { image: "bias", seconds: biasDuration(timing.bias_seconds, triggers) };
  const named = triggerDurations(timing.trigger_seconds, triggers).map((value, k) => ({
    image: `trigger-${k + 1}`,
    seconds: value,
  }));
  return order === "normal" ? [...named, bias] : [bias, ...named];
}

/**
 * The surround as a CSS colour: a grey level 0..255, or a colour given as #rrggbb.
 * @param {unknown} surround
 * @returns {string}
 */
export function surroundColour(surround) {
  if (typeof surround === "number" && Number.isInteger(surround) && surround >= 0 && surround <= 255) {
    const hex = surround.toString(16).padStart(2, "0");
    return `#${hex}${hex}${hex}`;
  }
  if (typeof surround === "string" && /^#[0-9a-f]{6}$/i.test(surround)) return surround.toLowerCase();
  throw new RangeError(
    `afterimage: surround ${JSON.stringify(surround)} is no grey level 0..255 (nor a colour #rrggbb)`,
  );
}

/**
 * The image URLs of a trial by the names the log uses: bias, trigger-1, trigger-2 ...
 * @param {unknown} bias
 * @param {unknown} triggers
 * @returns {Record<string, string>}
 */
export function imageUrls(bias, triggers) {
  if (typeof bias !== "string" || !bias) {
    throw new TypeError("afterimage: bias: give the bias image's URL");
  }
  const list = Array.isArray(triggers) ? triggers : [triggers];
  if (!list.length || !list.every((url) => typeof url === "string" && url)) {
    throw new TypeError("afterimage: triggers: give the trigger images' URLs (an array, one or more)");
  }
  /** @type {Record<string, string>} */
  const urls = { bias };
  list.forEach((url, k) => {
    urls[`trigger-${k + 1}`] = /** @type {string} */ (url);
  });
  return urls;
}

/**
 * @param {unknown} response
 * @returns {"none" | "keys" | "text"}
 */
export function responseKind(response) {
  const kind = response ?? "none";
  if (kind === "none" || kind === "keys" || kind === "text") return kind;
  throw new RangeError(
    `afterimage: response ${JSON.stringify(response)} is not one of ${RESPONSES.join(", ")}`,
  );
}
