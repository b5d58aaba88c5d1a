/*
 * afterimage engine: shows still images at 1:1 device pixels with timing counted in
 * display frames, and logs when each image was on screen. Shared by the player, the
 * experiment and the calibration pages; it touches no page element but the ones given.
 *
 * API: one object, `AfterimageEngine`: the window's in a page (which inlines this file as
 * a classic script after frameplan.js), the module's exports under Node (the tests
 * require or import it).
 *
 *   readData(id = "afterimage-data") -> object
 *       The JSON the Python writer put in <script type="application/json" id=...>.
 *
 *   byId(id, type) -> the page's element #id, which must be a `type` (HTMLElement,
 *       HTMLInputElement ...): a page that lacks it fails at once, saying which.
 *
 *   loadImages({name: url}) -> Promise<{name: HTMLImageElement}>
 *       Every image decoded before anything plays, so no onset waits for a decoder; one
 *       that cannot be decoded rejects it, naming the image.
 *
 *   measureRefresh(samples = 40, requestFrame = requestAnimationFrame)
 *           -> Promise<{period_ms, rate_hz, samples}>
 *       The display's refresh interval over `samples` frame intervals (refreshFromStamps
 *       of their timestamps). `requestFrame` is where the frames come from: the window's
 *       by default, an XR session's in a headset (xr.js).
 *
 *   refreshFromStamps(stamps) -> {period_ms, rate_hz, samples}
 *       The refresh interval that animation-frame timestamps show: the slope of the
 *       least-squares line through (frame, timestamp), every interval counted as the
 *       whole number of typical (median) intervals nearest it, so that a frame missed
 *       while measuring counts as the frames it skipped. Not the median interval itself:
 *       browsers coarsen timestamps (Chromium to 0.1 ms, others to 1 ms), and at 144 Hz
 *       a median of 6.9 or 7.0 ms is 144.9 or 142.9 Hz; the line over 40 frames is
 *       within a few hundredths of a hertz.
 *
 *   framePlan(segments, period_ms) -> [{image, seconds, first_frame, frames}]
 *       Segments to display frames by the videos' rule: frameplan.js's, passed on.
 *
 *   new Stage(container, {width, height, surround})
 *       A canvas of width x height device pixels (CSS size = pixels / devicePixelRatio),
 *       centred on whole device pixels in `container` (filled with the surround grey),
 *       drawn without scaling or smoothing. Re-laid out when the window changes.
 *       stage.fit() -> {one_to_one, dpr, window: [w, h] device px, problems: [text]}
 *           Whether the image is shown 1:1; `problems` say why not (window too small,
 *           a pinch zoom, a canvas that does not land on whole device pixels).
 *       stage.show(image)   draws an image element or a {fill} at once.
 *       stage.onfit = fit => ...   called after every re-layout.
 *       stage.close()   removes the canvas and stops following the window (a page that
 *           makes a stage per trial, as the jsPsych plugin does, closes each).
 *
 *   play(stage, plan, images, {period_ms, onOnset, requestFrame}) -> Playback
 *       Plays the frame plan from the next animation frame (of `requestFrame`, the
 *       window's by default; any object with show(image) is a stage: the XR page's quads
 *       are one). Frames are counted, not
 *       timed: every requestAnimationFrame callback is one frame, plus the frames an
 *       interval over 1.5 periods skipped (each such interval is a miss, logged). An
 *       image goes up on the first callback whose frame index reaches its first frame.
 *       playback.log: [{image, onset_ms, frame, planned_frame, frames, missed,
 *                       missed_frames: [frame...], skipped}]
 *           onset_ms: the performance.now() timestamp of the frame it was drawn in;
 *           frame: the frame index it went up on (planned_frame if on time); frames:
 *           planned length; missed: frames missed while it was up. An image whose every
 *           frame passed during a miss never goes up: its entry says skipped: true (and
 *           onset_ms, frame null), so that every planned image has its entry.
 *       playback.done: Promise<{log, start_ms, end_ms, frames, period_ms}>
 *           resolves on the frame after the last image's last frame (nothing is drawn
 *           then: the caller decides what follows) or when stopped (stopped: true);
 *           rejects, and the playback stops, if a frame fails (an image that cannot be
 *           drawn, an onOnset that throws).
 *       playback.stop()
 *
 *   requestFullscreen(element) -> Promise<boolean>
 *       Asks for full screen; a browser may refuse (no gesture, a policy): false then,
 *       and the page goes on in the window. Never waits more than a second.
 *
 *   download(filename, text, type)   saves text as a file (an <a download> click).
 *
 *   csvField(value) -> text
 *       One cell of a CSV download: an object as its JSON, anything else as text. A cell
 *       that a spreadsheet would run as a formula (starting with =, +, -, @, a tab or a
 *       CR: OWASP's list) gets a leading apostrophe, as does one that starts with an
 *       apostrophe, so that the analysis (web/analysis.py as_typed) can take it off again
 *       and give back the value as typed. A cell holding a comma, a semicolon (the
 *       separator of many spreadsheets), a tab, a quote or a line break is quoted.
 *
 *   seededShuffle(items, seedText) -> new array
 *       The same text gives the same order in every browser: FNV-1a of the text seeds a
 *       mulberry32 generator driving a Fisher-Yates shuffle.
 */
"use strict";

/**
 * The types of the API above, for tsc --checkJs (tsconfig.json) and the pages' JSDoc.
 * @typedef {import("./frameplan.js").Fill} Fill
 * @typedef {import("./frameplan.js").Segment} Segment
 * @typedef {import("./frameplan.js").Frames} Frames
 * @typedef {import("./frameplan.js").Planned} Planned
 * @typedef {HTMLImageElement | HTMLCanvasElement} Picture  an image Stage.show draws
 * @typedef {{ period_ms: number, rate_hz: number, samples: number }} Refresh
 * @typedef {{ one_to_one: boolean, dpr: number, window: [number, number],
 *             problems: string[] }} Fit
 * @typedef {{ width: number, height: number, surround?: string }} StageOptions
 * @typedef {{ image: string, onset_ms: number | null, frame: number | null,
 *             planned_frame: number, frames: number, missed: number,
 *             missed_frames: number[], skipped: boolean }} Onset  one entry of a log
 * @typedef {{ log: Onset[], start_ms: number | null, end_ms: number, frames: number,
 *             period_ms: number, stopped?: boolean }} Played
 * @typedef {{ log: Onset[], done: Promise<Played>, stop: () => void }} Playback
 * @typedef {(callback: (now: DOMHighResTimeStamp) => void) => unknown} RequestFrame
 *     what gives the frames: the window's requestAnimationFrame, or an XR session's
 * @typedef {{ show: (image: Picture | Fill) => void }} Shows  what play draws on
 * @typedef {{ period_ms: number, onOnset?: (entry: Onset) => void,
 *             requestFrame?: RequestFrame }} PlayOptions
 */

const AfterimageEngine = (function () {
  const { framePlan, segmentName } =
    typeof module === "object" && module !== null && "exports" in module
      ? require("./frameplan.js")
      : window.AfterimageFramePlan;
  const MISS_FACTOR = 1.5; // an interval over 1.5 periods skipped at least one frame

  /**
   * @param {string} [id]
   * @returns {unknown} the page's data, whose shape the page knows
   */
  function readData(id) {
    const wanted = id || "afterimage-data";
    const element = document.getElementById(wanted);
    if (element === null || element.textContent === null) {
      throw new Error(`the page has no data element #${wanted}`);
    }
    return JSON.parse(element.textContent);
  }

  /**
   * @template {Element} E
   * @param {string} id
   * @param {{ new (): E, prototype: E }} type
   * @returns {E}
   */
  function byId(id, type) {
    const found = document.getElementById(id);
    if (found instanceof type) return found;
    throw new Error(`the page has no ${type.name} #${id}`);
  }

  /**
   * @param {Record<string, string>} urls
   * @returns {Promise<Record<string, HTMLImageElement>>}
   */
  function loadImages(urls) {
    const names = Object.keys(urls);
    return Promise.all(
      names.map((name) => {
        const image = new Image();
        image.src = urls[name];
        return image.decode().then(
          () => /** @type {const} */ ([name, image]),
          (/** @type {unknown} */ error) => {
            const reason = error instanceof Error ? `: ${error.message}` : "";
            throw new Error(`the image ${name} cannot be decoded${reason.replace(/\.$/, "")}`);
          },
        );
      }),
    ).then((pairs) => Object.fromEntries(pairs));
  }

  /** @param {readonly number[]} values */
  function median(values) {
    const sorted = [...values].sort((a, b) => a - b);
    const middle = sorted.length >> 1;
    return sorted.length % 2 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
  }

  /**
   * @param {readonly number[]} stamps  two or more, in order
   * @returns {Refresh}
   */
  function refreshFromStamps(stamps) {
    const intervals = stamps.slice(1).map((t, i) => t - stamps[i]);
    if (!intervals.length) throw new RangeError("a refresh needs two frames' timestamps or more");
    const typical = median(intervals);
    if (!(typical > 0)) throw new RangeError("the frames' timestamps do not advance");
    /** @type {number[]} */
    const frames = [0];
    for (const interval of intervals) {
      frames.push(frames[frames.length - 1] + Math.max(1, Math.round(interval / typical)));
    }
    // Least squares of timestamp on frame, about the means (no large sums to cancel).
    const meanFrame = frames.reduce((sum, f) => sum + f, 0) / frames.length;
    const meanStamp = stamps.reduce((sum, t) => sum + t, 0) / stamps.length;
    let across = 0;
    let spread = 0;
    frames.forEach((f, i) => {
      across += (f - meanFrame) * (stamps[i] - meanStamp);
      spread += (f - meanFrame) ** 2;
    });
    const period = across / spread;
    return { period_ms: period, rate_hz: 1000 / period, samples: intervals.length };
  }

  /**
   * @param {number} [samples]
   * @param {RequestFrame} [requestFrame]
   * @returns {Promise<Refresh>}
   */
  function measureRefresh(samples, requestFrame) {
    const wanted = samples || 40;
    const nextFrame = requestFrame || requestAnimationFrame;
    return new Promise((resolve) => {
      /** @type {number[]} */
      const stamps = [];
      /** @param {DOMHighResTimeStamp} now */
      function tick(now) {
        stamps.push(now);
        if (stamps.length <= wanted) {
          nextFrame(tick);
          return;
        }
        resolve(refreshFromStamps(stamps));
      }
      nextFrame(tick);
    });
  }

  class Stage {
    /**
     * @param {HTMLElement} container
     * @param {StageOptions} options
     */
    constructor(container, options) {
      this.container = container;
      this.width = options.width;
      this.height = options.height;
      this.surround = options.surround || "#808080";
      /** @type {((fit: Fit) => void) | null} */
      this.onfit = null;
      container.style.background = this.surround;
      this.canvas = document.createElement("canvas");
      this.canvas.width = this.width;
      this.canvas.height = this.height;
      this.canvas.style.position = "absolute";
      // Should anything scale it after all, show the pixels rather than a blend of them.
      this.canvas.style.imageRendering = "pixelated";
      container.appendChild(this.canvas);
      const context = this.canvas.getContext("2d", { alpha: false, colorSpace: "srgb" });
      if (context === null) throw new Error("this browser draws no 2D canvas");
      this.context = context;
      this.context.imageSmoothingEnabled = false;
      this.context.fillStyle = this.surround;
      this.context.fillRect(0, 0, this.width, this.height);
      /** @type {Fit} */
      this.lastFit = this.layout();
      this.relayout = () => {
        const fit = this.layout();
        if (this.onfit) this.onfit(fit);
      };
      window.addEventListener("resize", this.relayout);
      if (window.visualViewport) window.visualViewport.addEventListener("resize", this.relayout);
    }

    close() {
      window.removeEventListener("resize", this.relayout);
      if (window.visualViewport) window.visualViewport.removeEventListener("resize", this.relayout);
      this.onfit = null;
      this.canvas.remove();
    }

    /** Centres the canvas on whole device pixels; returns (and keeps) its fit. */
    layout() {
      const dpr = window.devicePixelRatio || 1;
      const box = this.container.getBoundingClientRect();
      const deviceWidth = Math.round(box.width * dpr);
      const deviceHeight = Math.round(box.height * dpr);
      // Offsets in whole device pixels, so every image pixel covers exactly one of them.
      const left = Math.max(0, Math.floor((deviceWidth - this.width) / 2));
      const top = Math.max(0, Math.floor((deviceHeight - this.height) / 2));
      const style = this.canvas.style;
      style.width = `${this.width / dpr}px`;
      style.height = `${this.height / dpr}px`;
      style.left = `${left / dpr}px`;
      style.top = `${top / dpr}px`;
      this.lastFit = this.fit();
      return this.lastFit;
    }

    /** @returns {Fit} */
    fit() {
      const dpr = window.devicePixelRatio || 1;
      const box = this.container.getBoundingClientRect();
      const rect = this.canvas.getBoundingClientRect();
      /** @type {[number, number]} */
      const windowPixels = [Math.round(box.width * dpr), Math.round(box.height * dpr)];
      /** @type {string[]} */
      const problems = [];
      if (windowPixels[0] < this.width || windowPixels[1] < this.height) {
        problems.push(
          `the window is ${windowPixels[0]} x ${windowPixels[1]} device pixels, smaller than` +
            ` the image (${this.width} x ${this.height}): enlarge it or go full screen`,
        );
      }
      const pinch = window.visualViewport ? window.visualViewport.scale : 1;
      if (Math.abs(pinch - 1) > 1e-6) {
        problems.push(`the page is zoomed in by ${pinch.toFixed(2)} (pinch zoom): undo it`);
      }
      /** @param {number} value */
      const onWhole = (value) => Math.abs(value * dpr - Math.round(value * dpr)) < 0.01;
      const shownWidth = rect.width * dpr;
      const shownHeight = rect.height * dpr;
      if (
        Math.abs(shownWidth - this.width) > 0.01 ||
        Math.abs(shownHeight - this.height) > 0.01 ||
        !onWhole(rect.left) ||
        !onWhole(rect.top)
      ) {
        problems.push(
          `at a device pixel ratio of ${dpr} the canvas covers ${shownWidth.toFixed(2)} x` +
            ` ${shownHeight.toFixed(2)} device pixels at (${(rect.left * dpr).toFixed(2)},` +
            ` ${(rect.top * dpr).toFixed(2)}), not whole ones: reset the page zoom (Ctrl+0)`,
        );
      }
      return { one_to_one: problems.length === 0, dpr, window: windowPixels, problems };
    }

    /** @param {Picture | Fill} image */
    show(image) {
      if ("fill" in image) {
        this.context.fillStyle = image.fill;
        this.context.fillRect(0, 0, this.width, this.height);
      } else {
        this.context.drawImage(image, 0, 0);
      }
    }
  }

  /**
   * @param {Shows} stage
   * @param {readonly Planned[]} plan
   * @param {Readonly<Record<string, Picture>>} images
   * @param {PlayOptions} options
   * @returns {Playback}
   */
  function play(stage, plan, images, options) {
    const period = options.period_ms;
    const onOnset = options.onOnset || (() => {});
    const nextFrame = options.requestFrame || requestAnimationFrame;
    const segments = plan.filter((segment) => segment.frames > 0);
    /** @type {Onset[]} */
    const log = [];
    const total = segments.length
      ? segments[segments.length - 1].first_frame + segments[segments.length - 1].frames
      : 0;
    let stopped = false;
    /** @type {(result: Played) => void} */
    let finish = () => {};
    /** @type {(error: unknown) => void} */
    let fail = () => {};
    /** @type {Promise<Played>} */
    const done = new Promise((resolve, reject) => {
      finish = resolve;
      fail = reject;
    });
    let frame = -1;
    /** @type {number | null} */
    let last = null;
    let next = 0;
    /** @type {number | null} */
    let startMs = null;

    /** @param {string | Fill} image */
    function lookup(image) {
      if (typeof image !== "string") return image;
      if (Object.hasOwn(images, image)) return images[image];
      throw new Error(`the plan shows ${image}, which is none of the images given`);
    }

    /** @param {Planned} segment */
    function logSkipped(segment) {
      log.push({
        image: segmentName(segment),
        onset_ms: null,
        frame: null,
        planned_frame: segment.first_frame,
        frames: segment.frames,
        missed: segment.frames,
        missed_frames: [],
        skipped: true,
      });
    }

    // An error in a frame callback would reach no one: it stops the playback and rejects
    // `done`, so that the page can say what went wrong instead of waiting for ever.
    /** @param {DOMHighResTimeStamp} now */
    function tick(now) {
      if (stopped) return;
      try {
        advance(now);
      } catch (error) {
        stopped = true;
        fail(error);
      }
    }

    /** @param {DOMHighResTimeStamp} now */
    function advance(now) {
      if (last === null) {
        frame = 0;
        startMs = now;
      } else {
        const interval = now - last;
        const skipped = interval > MISS_FACTOR * period ? Math.round(interval / period) - 1 : 0;
        if (skipped > 0 && log.length) {
          const current = log[log.length - 1];
          current.missed += skipped;
          current.missed_frames.push(frame + 1);
        }
        frame += 1 + Math.max(skipped, 0);
      }
      last = now;
      // A miss can carry the count past a boundary: the image due last goes up, and those
      // whose every frame passed during the miss are logged as skipped.
      /** @type {Planned | null} */
      let due = null;
      while (next < segments.length && segments[next].first_frame <= frame) {
        if (due !== null) logSkipped(due);
        due = segments[next];
        next += 1;
      }
      if (frame >= total) {
        if (due !== null) logSkipped(due);
        finish({ log, start_ms: startMs, end_ms: now, frames: frame, period_ms: period });
        return;
      }
      if (due !== null) {
        stage.show(lookup(due.image));
        /** @type {Onset} */
        const entry = {
          image: segmentName(due),
          onset_ms: now,
          frame,
          planned_frame: due.first_frame,
          frames: due.frames,
          missed: 0,
          missed_frames: [],
          skipped: false,
        };
        log.push(entry);
        onOnset(entry);
      }
      nextFrame(tick);
    }

    nextFrame(tick);
    return {
      log,
      done,
      stop() {
        if (stopped) return;
        stopped = true;
        finish({
          log,
          start_ms: startMs,
          end_ms: performance.now(),
          frames: frame,
          period_ms: period,
          stopped: true,
        });
      },
    };
  }

  /**
   * @param {Element} [element]
   * @returns {Promise<boolean>}
   */
  function requestFullscreen(element) {
    const target = element || document.documentElement;
    // Not every browser has it (an iPhone's Safari has none).
    if (!("requestFullscreen" in target)) return Promise.resolve(false);
    let asked;
    try {
      asked = target.requestFullscreen();
    } catch {
      return Promise.resolve(false);
    }
    const answered = Promise.resolve(asked).then(
      () => true,
      () => false,
    );
    /** @type {Promise<boolean>} */
    const late = new Promise((resolve) => {
      setTimeout(() => resolve(false), 1000);
    });
    return Promise.race([answered, late]);
  }

  /**
   * @param {string} filename
   * @param {string} text
   * @param {string} [type]
   */
  function download(filename, text, type) {
    const blob = new Blob([text], { type: type || "application/octet-stream" });
    const link = document.createElement("a");
    link.href = URL.createObjectURL(blob);
    link.download = filename;
    document.body.appendChild(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(link.href), 60000);
  }

  const FORMULA_STARTS = "=+-@\t\r";
  const GUARD = "'";

  /** @param {string | number | boolean | object | null | undefined} value */
  function csvField(value) {
    let text = typeof value === "object" && value !== null ? JSON.stringify(value) : String(value);
    if (text && (FORMULA_STARTS + GUARD).includes(text[0])) text = GUARD + text;
    return /[",;\t\r\n]/.test(text) ? `"${text.replace(/"/g, '""')}"` : text;
  }

  /** @param {string} text */
  function fnv1a(text) {
    let hash = 0x811c9dc5;
    for (const byte of new TextEncoder().encode(text)) {
      hash ^= byte;
      hash = Math.imul(hash, 0x01000193) >>> 0;
    }
    return hash;
  }

  /**
   * @param {number} seed
   * @returns {() => number} in [0, 1)
   */
  function mulberry32(seed) {
    let state = seed >>> 0;
    return function () {
      state = (state + 0x6d2b79f5) >>> 0;
      let t = state;
      t = Math.imul(t ^ (t >>> 15), t | 1);
      t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
      return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
    };
  }

  /**
   * @template T
   * @param {readonly T[]} items
   * @param {string} seedText
   * @returns {T[]}
   */
  function seededShuffle(items, seedText) {
    const random = mulberry32(fnv1a(seedText));
    const shuffled = [...items];
    for (let i = shuffled.length - 1; i > 0; i -= 1) {
      const j = Math.floor(random() * (i + 1));
      [shuffled[i], shuffled[j]] = [shuffled[j], shuffled[i]];
    }
    return shuffled;
  }

  return {
    readData,
    byId,
    loadImages,
    measureRefresh,
    refreshFromStamps,
    framePlan,
    Stage,
    play,
    requestFullscreen,
    download,
    csvField,
    seededShuffle,
  };
})();

// An element id'd "module" would be a global of that name too: hence the exports check.
if (typeof module === "object" && module !== null && "exports" in module) {
  module.exports = AfterimageEngine;
} else {
  window.AfterimageEngine = AfterimageEngine;
}
