/*
 * The data a trial saves, made from what the engine logged: pure functions, tested under
 * Node (test/data.test.mjs).
 */

/**
 * @typedef {import("../../../afterimage_video/web/engine.js").Onset} Onset
 * @typedef {import("../../../afterimage_video/web/engine.js").Played} Played
 * @typedef {import("../../../afterimage_video/web/engine.js").Refresh} Refresh
 * @typedef {import("../../../afterimage_video/web/engine.js").Fit} Fit
 * @typedef {{ image: string, onset_ms: number | null, frame: number | null,
 *             planned_frame: number, frames: number, missed: number,
 *             skipped: boolean }} SavedOnset
 */

/**
 * The onsets as saved: onset_ms counted from the first image's onset (so that it reads
 * against frame x period_ms), every other field as the engine logged it.
 * @param {readonly Onset[]} log
 * @returns {SavedOnset[]}
 */
export function savedOnsets(log) {
  const first = log.find((entry) => entry.onset_ms !== null);
  const start = first ? /** @type {number} */ (first.onset_ms) : 0;
  return log.map((entry) => ({
    image: entry.image,
    onset_ms: entry.onset_ms === null ? null : entry.onset_ms - start,
    frame: entry.frame,
    planned_frame: entry.planned_frame,
    frames: entry.frames,
    missed: entry.missed,
    skipped: entry.skipped,
  }));
}

/**
 * Frames missed during the showing: each is counted once, on the image that was up when the
 * browser missed it (an image skipped during the miss holds no frame of its own).
 * @param {readonly Onset[]} log
 */
export function missedFrames(log) {
  return log.filter((entry) => !entry.skipped).reduce((sum, entry) => sum + entry.missed, 0);
}

/**
 * Whether every fit from the showing's start to its end was 1:1, and why not where not.
 * @param {readonly Fit[]} fits
 * @returns {{ one_to_one: boolean, fit_problems: string[] }}
 */
export function fitsSummary(fits) {
  const problems = [...new Set(fits.flatMap((fit) => fit.problems))];
  return { one_to_one: fits.length > 0 && problems.length === 0, fit_problems: problems };
}

/**
 * @param {Refresh} refresh
 * @returns {Refresh}
 */
export function savedRefresh(refresh) {
  return { period_ms: refresh.period_ms, rate_hz: refresh.rate_hz, samples: refresh.samples };
}

/**
 * The onsets of a showing on which every frame came as planned (jsPsych's data-only
 * simulation): each image up on its planned frame, at frame x period.
 * @param {readonly import("../../../afterimage_video/web/engine.js").Planned[]} plan
 * @param {number} periodMs
 * @returns {SavedOnset[]}
 */
export function plannedOnsets(plan, periodMs) {
  return plan
    .filter((segment) => segment.frames > 0)
    .map((segment) => ({
      image: typeof segment.image === "string" ? segment.image : "fill",
      onset_ms: segment.first_frame * periodMs,
      frame: segment.first_frame,
      planned_frame: segment.first_frame,
      frames: segment.frames,
      missed: 0,
      skipped: false,
    }));
}
