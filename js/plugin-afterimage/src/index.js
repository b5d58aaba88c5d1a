/*
 * jsPsychAfterimage: a bias image, then its trigger image(s), shown at 1:1 device pixels with
 * every duration counted in display frames, so that the viewer's retinal afterimage shows a
 * shape that neither image shows (de Jong & van der Veer 2022). The stage, the scheduler,
 * the refresh measurement and the log are afterimage-video's engine (web/engine.js), bundled
 * in at build time; this file is the jsPsych side: parameters, the trial's screens, its data.
 *
 * The trial's element (.jspsych-afterimage) says where it is in data-state: "loading",
 * "not-one-to-one", "measuring", "playing" (data-image: the image up), "response".
 *
 * A trial: the images are decoded; the display is checked for 1:1 device pixels (with
 * require_one_to_one, a display that cannot show them says why and waits until it can, or
 * until the participant goes on without the showing); the refresh is measured on the spot;
 * the sequence plays on the frames its durations come to; then the response: none, a key
 * (from the first trigger's onset on), or a free answer to a question, with an optional
 * "unsure: show it again" button whose press the data records (repeat: true).
 */
import { ParameterType } from "jspsych";

import engine from "../../../afterimage_video/web/engine.js";
import packageInfo from "../package.json" with { type: "json" };
import { fitsSummary, missedFrames, plannedOnsets, savedOnsets, savedRefresh } from "./data.js";
import { imageUrls, responseKind, showingSegments, surroundColour } from "./sequence.js";

/**
 * @typedef {import("../../../afterimage_video/web/engine.js").Fit} Fit
 * @typedef {import("../../../afterimage_video/web/engine.js").Stage} Stage
 * @typedef {import("../../../afterimage_video/web/engine.js").Onset} Onset
 * @typedef {{ bias: string, triggers: string[] | string, bias_seconds: number | null,
 *             trigger_seconds: number | number[] | null, order: string, surround: number | string,
 *             require_one_to_one: boolean, response: string, choices: string[] | string,
 *             prompt: string | null, question: string, button_label: string,
 *             repeat_label: string | null, skip_label: string, refresh_samples: number,
 *             manifest: object | null }} Trial
 * @typedef {{ response: string | null, rt: number | null, repeat: boolean }} Answer
 * @typedef {{ compareKeys: (a: string | null, b: string | null) => boolean,
 *             getValidKey: (choices: string[] | string) => string,
 *             pressKey: (key: string, delay?: number) => void,
 *             mergeSimulationData: (data: object, options: object) => Record<string, unknown>
 *           }} PluginAPI
 * @typedef {{ pluginAPI: PluginAPI, getDisplayElement: () => HTMLElement,
 *             randomization: { sampleExGaussian: (mean: number, sd: number, rate: number,
 *                                                 positive: boolean) => number } }} JsPsychLike
 */

// A simulated showing's display: 60 Hz, 1:1, full screen.
const SIMULATED_PERIOD_MS = 1000 / 60;

const citations = {
  apa:
    "de Jong, S., & van der Veer, G. (2022). Computational Techniques Enabling the Perception" +
    " of Virtual Images Exclusive to the Retinal Afterimage. Big Data and Cognitive Computing," +
    " 6(3), 97. https://doi.org/10.3390/bdcc6030097 ",
  bibtex:
    "@article{deJong2022afterimage, author = {de Jong, Staas and van der Veer, Gerrit}," +
    " title = {Computational Techniques Enabling the Perception of Virtual Images Exclusive" +
    " to the Retinal Afterimage}, journal = {Big Data and Cognitive Computing}, year = {2022}," +
    " volume = {6}, number = {3}, pages = {97}, doi = {10.3390/bdcc6030097} } ",
};

const info = /** @type {const} */ ({
  name: "afterimage",
  version: packageInfo.version,
  parameters: {
    /** The bias image's URL: the image the participant fixates first (afterimage order). */
    bias: { type: ParameterType.IMAGE, default: undefined },
    /** The trigger images' URLs, in order (one or more). */
    triggers: { type: ParameterType.IMAGE, array: true, default: undefined },
    /** Seconds of bias; null: the paper's, 20 for one trigger, 30 for several. */
    bias_seconds: { type: ParameterType.FLOAT, default: null },
    /** Seconds of each trigger: one number for all, one per trigger, or two for three or
     * more (the first ones, the last); null: the paper's, 5 for one trigger, 1.5 each
     * and 5 for the last for several. */
    trigger_seconds: { type: ParameterType.COMPLEX, default: null },
    /** "afterimage": the bias, then the trigger(s); "normal": the trigger(s) first, then the
     * bias (the paper's control condition, Section 3.1). */
    order: { type: ParameterType.SELECT, options: ["afterimage", "normal"], default: "afterimage" },
    /** The grey level (0..255), or a colour (#rrggbb), around and after the images: best
     * the last trigger's mean (in colour channel by channel), which leaves no new afterimage
     * when the trigger goes. COMPLEX, for either kind of value: jsPsych truncates an INT's
     * value to a whole number (a colour to NaN), and warns of a STRING's that is a number. */
    surround: { type: ParameterType.COMPLEX, default: 128 },
    /** Refuse to show the images unless every image pixel is one device pixel: the
     * display says why not (window too small, page zoom) and the trial waits until it
     * is fixed, or until the participant goes on without the showing (refused: true). */
    require_one_to_one: { type: ParameterType.BOOL, default: true },
    /** "none", "keys" (one of `choices`, from the first trigger's onset on) or "text" (a
     * free answer to `question`). */
    response: { type: ParameterType.SELECT, options: ["none", "keys", "text"], default: "none" },
    /** The keys that count as a response (response "keys"); "ALL_KEYS" for any. */
    choices: { type: ParameterType.KEYS, default: "ALL_KEYS" },
    /** Shown after the showing while a key is still awaited (response "keys"). */
    prompt: { type: ParameterType.HTML_STRING, default: null },
    /** The question (response "text"). */
    question: {
      type: ParameterType.HTML_STRING,
      default: "Did you recognise a pattern? If so, what was it?",
    },
    /** The button that submits the answer (Enter does too). */
    button_label: { type: ParameterType.STRING, default: "Continue (Enter)" },
    /** A second button under the question, e.g. "Unsure: show it again": pressing it ends
     * the trial with repeat: true (a timeline's loop_function can then show it again). */
    repeat_label: { type: ParameterType.STRING, default: null },
    /** The button that goes on without the showing when the display cannot show 1:1. */
    skip_label: { type: ParameterType.STRING, default: "Go on without it (Space)" },
    /** Animation frames the refresh is measured over, before every showing. */
    refresh_samples: { type: ParameterType.INT, default: 40 },
    /** The stimulus' manifest (rule set, seed, target ...), saved with the trial's data. */
    manifest: { type: ParameterType.OBJECT, default: null },
  },
  data: {
    /** One entry per image: image ("bias", "trigger-1" ...), onset_ms (from the first
     * onset, by the frames' timestamps), frame (the display frame it went up on),
     * planned_frame, frames (planned length), missed (frames the browser missed while
     * it was up), skipped (true if it never went up: its every frame passed in a miss). */
    onsets: {
      type: ParameterType.COMPLEX,
      array: true,
      nested: {
        image: { type: ParameterType.STRING },
        onset_ms: { type: ParameterType.FLOAT },
        frame: { type: ParameterType.INT },
        planned_frame: { type: ParameterType.INT },
        frames: { type: ParameterType.INT },
        missed: { type: ParameterType.INT },
        skipped: { type: ParameterType.BOOL },
      },
    },
    /** The display's refresh, measured right before the showing. */
    refresh: {
      type: ParameterType.COMPLEX,
      nested: {
        period_ms: { type: ParameterType.FLOAT },
        rate_hz: { type: ParameterType.FLOAT },
        samples: { type: ParameterType.INT },
      },
    },
    /** window.devicePixelRatio. */
    dpr: { type: ParameterType.FLOAT },
    /** Whether every image pixel was one device pixel from the showing's start to its end. */
    one_to_one: { type: ParameterType.BOOL },
    /** Why not, where not (empty if it was). */
    fit_problems: { type: ParameterType.STRING, array: true },
    /** The window's size in device pixels, [width, height], at the showing's start. */
    window: { type: ParameterType.INT, array: true },
    /** Whether the page was in full screen at the showing's start. */
    fullscreen: { type: ParameterType.BOOL },
    /** Display frames the browser missed during the showing, in all. */
    missed_frames: { type: ParameterType.INT },
    /** The key pressed, or the answer typed; null for response "none". */
    response: { type: ParameterType.STRING },
    /** ms from when a response could first be given (the first trigger's onset for keys,
     * the question's appearance for text) to the response. */
    rt: { type: ParameterType.FLOAT },
    /** true if the participant asked to see it again (repeat_label's button). */
    repeat: { type: ParameterType.BOOL },
    /** true if the display could not show 1:1 and the participant went on without it. */
    refused: { type: ParameterType.BOOL },
    /** The order shown, the surround, the stimulus' manifest, as given. */
    order: { type: ParameterType.STRING },
    surround: { type: ParameterType.COMPLEX },
    manifest: { type: ParameterType.OBJECT },
  },
  citations,
});

/**
 * @param {HTMLElement} parent
 * @param {string} tag
 * @param {string} [className]
 */
function element(parent, tag, className) {
  const made = document.createElement(tag);
  if (className) made.className = className;
  parent.appendChild(made);
  return made;
}

/**
 * Text that reads on the surround: black on light greys, white on dark ones.
 * @param {string} colour  #rrggbb
 */
function inkOn(colour) {
  return parseInt(colour.slice(1, 3), 16) >= 128 ? "#000000" : "#ffffff";
}

/**
 * A panel over the stage, centred: messages, the question.
 * @param {HTMLElement} root
 * @param {string} surround
 */
function panel(root, surround) {
  const made = element(root, "div", "jspsych-afterimage-panel");
  made.style.cssText =
    "position:absolute;left:50%;top:50%;transform:translate(-50%,-50%);max-width:40em;" +
    `text-align:center;color:${inkOn(surround)};cursor:auto;`;
  return made;
}

/**
 * @param {Record<string, HTMLImageElement>} images
 * @returns {{ width: number, height: number }}
 */
function oneSize(images) {
  const sizes = Object.entries(images).map(([name, image]) => [name, image.naturalWidth, image.naturalHeight]);
  const [, width, height] = sizes[0];
  const other = sizes.find(([, w, h]) => w !== width || h !== height);
  if (other) {
    throw new Error(
      `afterimage: the images differ in size: ${sizes[0][0]} is ${width} x ${height} px,` +
        ` ${other[0]} ${other[1]} x ${other[2]}; one stage shows one size`,
    );
  }
  return { width: Number(width), height: Number(height) };
}

class AfterimagePlugin {
  static info = info;
  /** The engine's order seeded by a text (the same text, the same order, in any browser),
   * as the experiment page orders a block's trials by the participant ID. */
  static seededShuffle = engine.seededShuffle;

  /** @param {JsPsychLike} jsPsych */
  constructor(jsPsych) {
    this.jsPsych = jsPsych;
  }

  /**
   * @param {HTMLElement} displayElement
   * @param {Trial} trial
   * @param {() => void} onLoad
   */
  async trial(displayElement, trial, onLoad) {
    const root = element(displayElement, "div", "jspsych-afterimage");
    root.style.cssText = "position:fixed;inset:0;z-index:10;overflow:hidden;cursor:none;";
    onLoad();
    // A parameter that is wrong, or an image that cannot be had, is said on screen too: the
    // participant sees why the study stopped, not a blank page.
    let surround = "#808080";
    try {
      surround = surroundColour(trial.surround);
      root.style.background = surround;
      const urls = imageUrls(trial.bias, trial.triggers);
      const segments = showingSegments(trial, Object.keys(urls).length - 1);
      const kind = responseKind(trial.response);
      if (!Number.isInteger(trial.refresh_samples) || trial.refresh_samples < 2) {
        throw new RangeError(
          `afterimage: refresh_samples ${JSON.stringify(trial.refresh_samples)} is no whole number of 2 or more`,
        );
      }
      return await this.run(root, trial, { urls, segments, kind, surround });
    } catch (error) {
      root.replaceChildren();
      root.style.background = surround;
      const message = panel(root, surround);
      message.textContent = `This trial cannot run: ${error instanceof Error ? error.message : String(error)}`;
      throw error;
    }
  }

  /**
   * @param {HTMLElement} root
   * @param {Trial} trial
   * @param {{ urls: Record<string, string>, segments: import("./sequence.js").Shown[],
   *           kind: "none" | "keys" | "text", surround: string }} plan
   */
  async run(root, trial, { urls, segments, kind, surround }) {
    root.dataset.state = "loading";
    const images = await engine.loadImages(urls);
    const stage = new engine.Stage(root, { ...oneSize(images), surround });
    try {
      const common = { order: trial.order, surround: trial.surround, manifest: trial.manifest ?? null };
      /** @type {import("../../../afterimage_video/web/engine.js").Refresh} */
      let refresh;
      /** @type {Fit[]} */
      let fits;
      // Checked before the measurement and again after it (the window may change meanwhile).
      for (;;) {
        if (!stage.lastFit.one_to_one && trial.require_one_to_one) {
          root.dataset.state = "not-one-to-one";
          const fixed = await this.untilOneToOne(root, stage, trial, surround);
          if (!fixed) return { ...this.refusedData(stage.lastFit), ...common };
        }
        root.dataset.state = "measuring";
        refresh = await engine.measureRefresh(trial.refresh_samples);
        fits = [stage.layout()];
        if (fits[0].one_to_one || !trial.require_one_to_one) break;
      }
      const plan = engine.framePlan(segments, refresh.period_ms);
      stage.onfit = (fit) => fits.push(fit);
      const fullscreen = document.fullscreenElement !== null;
      const keys = kind === "keys" ? this.keyListener(trial) : null;
      const playing = engine.play(stage, plan, images, {
        period_ms: refresh.period_ms,
        onOnset: (entry) => {
          root.dataset.state = "playing";
          root.dataset.image = entry.image;
          if (keys && entry.image.startsWith("trigger-")) keys.open(/** @type {number} */ (entry.onset_ms));
        },
      });
      const played = await playing.done;
      stage.onfit = null;
      stage.show({ fill: surround });
      root.dataset.state = "response";
      delete root.dataset.image;
      /** @type {Answer} */
      let answer = { response: null, rt: null, repeat: false };
      if (keys) answer = await keys.after(root, trial.prompt, surround);
      else if (kind === "text") answer = await this.ask(root, trial, surround);
      return {
        onsets: savedOnsets(played.log),
        refresh: savedRefresh(refresh),
        dpr: fits[0].dpr,
        ...fitsSummary(fits),
        window: fits[0].window,
        fullscreen,
        missed_frames: missedFrames(played.log),
        ...answer,
        refused: false,
        ...common,
      };
    } finally {
      stage.close();
    }
  }

  /**
   * jsPsych's simulation mode. "data-only": the data of a showing on which every frame came
   * as planned at 60 Hz, and a simulated response (a valid key; an empty answer), nothing
   * shown; "visual": the real showing, then the simulated key press or answer.
   * @param {Trial} trial
   * @param {string} mode
   * @param {object} options  jsPsych's simulation_options (its `data` overrides fields)
   * @param {() => void} onLoad
   */
  async simulate(trial, mode, options, onLoad) {
    const api = this.jsPsych.pluginAPI;
    const kind = responseKind(trial.response);
    const rt = this.jsPsych.randomization.sampleExGaussian(1000, 100, 1 / 200, true);
    /** @type {Answer} */
    const answer = {
      response: kind === "keys" ? api.getValidKey(trial.choices) : kind === "text" ? "" : null,
      rt: kind === "none" ? null : rt,
      repeat: false,
    };
    if (mode === "visual") {
      const display = this.jsPsych.getDisplayElement();
      const running = this.trial(display, trial, onLoad);
      if (kind !== "none") this.respondWhenAsked(display, kind, answer);
      return running;
    }
    onLoad();
    const urls = imageUrls(trial.bias, trial.triggers);
    const segments = showingSegments(trial, Object.keys(urls).length - 1);
    const plan = engine.framePlan(segments, SIMULATED_PERIOD_MS);
    const data = {
      onsets: plannedOnsets(plan, SIMULATED_PERIOD_MS),
      refresh: { period_ms: SIMULATED_PERIOD_MS, rate_hz: 60, samples: trial.refresh_samples },
      dpr: 1,
      one_to_one: true,
      fit_problems: [],
      window: [1920, 1080],
      fullscreen: true,
      missed_frames: 0,
      ...answer,
      refused: false,
      order: trial.order,
      surround: trial.surround,
      manifest: trial.manifest ?? null,
    };
    return api.mergeSimulationData(data, options);
  }

  /**
   * The simulated participant's response, once the trial asks for it.
   * @param {HTMLElement} display
   * @param {"keys" | "text"} kind
   * @param {Answer} answer
   */
  respondWhenAsked(display, kind, answer) {
    const look = () => {
      const root = display.querySelector(".jspsych-afterimage");
      if (!(root instanceof HTMLElement) || root.dataset.state !== "response") {
        requestAnimationFrame(look);
        return;
      }
      if (kind === "keys") {
        this.jsPsych.pluginAPI.pressKey(/** @type {string} */ (answer.response));
        return;
      }
      const form = root.querySelector("form");
      const field = root.querySelector("input");
      if (form && field) {
        field.value = /** @type {string} */ (answer.response);
        form.requestSubmit();
      } else requestAnimationFrame(look);
    };
    requestAnimationFrame(look);
  }

  /**
   * @param {Fit} fit
   */
  refusedData(fit) {
    return {
      onsets: [],
      refresh: null,
      dpr: fit.dpr,
      one_to_one: false,
      fit_problems: fit.problems,
      window: fit.window,
      fullscreen: document.fullscreenElement !== null,
      missed_frames: 0,
      response: null,
      rt: null,
      repeat: false,
      refused: true,
    };
  }

  /**
   * The problems on screen until the window is fixed (true) or the participant goes on
   * without the showing (false).
   * @param {HTMLElement} root
   * @param {Stage} stage
   * @param {Trial} trial
   * @param {string} surround
   * @returns {Promise<boolean>}
   */
  untilOneToOne(root, stage, trial, surround) {
    const message = panel(root, surround);
    const list = element(message, "ul");
    const button = /** @type {HTMLButtonElement} */ (element(message, "button", "jspsych-btn"));
    button.type = "button";
    button.textContent = trial.skip_label;
    /** @param {Fit} fit */
    const show = (fit) => {
      list.replaceChildren(
        ...fit.problems.map((text) => {
          const item = document.createElement("li");
          item.textContent = `Not shown 1:1: ${text}.`;
          return item;
        }),
      );
    };
    show(stage.lastFit);
    return new Promise((resolve) => {
      /** @param {KeyboardEvent} event */
      function onKey(event) {
        if (event.key === " ") {
          event.preventDefault();
          end(false);
        }
      }
      /** @param {boolean} fixed */
      function end(fixed) {
        document.removeEventListener("keydown", onKey, true);
        stage.onfit = null;
        message.remove();
        resolve(fixed);
      }
      document.addEventListener("keydown", onKey, true);
      button.addEventListener("click", () => end(false));
      stage.onfit = (fit) => (fit.one_to_one ? end(true) : show(fit));
    });
  }

  /**
   * A key of `choices`, listened for from open(onset) on: on the document, as it captures
   * (jsPsych's simulated keys do not bubble).
   * @param {Trial} trial
   */
  keyListener(trial) {
    const api = this.jsPsych.pluginAPI;
    /** @type {number | null} */
    let from = null;
    /** @type {Answer | null} */
    let given = null;
    /** @type {((answer: Answer) => void) | null} */
    let waiting = null;
    /** @param {string} key */
    const valid = (key) =>
      trial.choices === "ALL_KEYS" ||
      (Array.isArray(trial.choices) && trial.choices.some((choice) => api.compareKeys(key, choice)));
    /** @param {KeyboardEvent} event */
    const onKey = (event) => {
      if (from === null || given !== null || event.repeat || !valid(event.key)) return;
      event.preventDefault();
      given = { response: event.key, rt: event.timeStamp - from, repeat: false };
      document.removeEventListener("keydown", onKey, true);
      if (waiting) waiting(given);
    };
    document.addEventListener("keydown", onKey, true);
    return {
      /** @param {number} onset */
      open(onset) {
        if (from === null) from = onset;
      },
      /**
       * @param {HTMLElement} root
       * @param {string | null} prompt
       * @param {string} surround
       * @returns {Promise<Answer>}
       */
      after(root, prompt, surround) {
        if (given !== null) return Promise.resolve(given);
        const shown = prompt ? panel(root, surround) : null;
        if (shown && prompt) shown.innerHTML = prompt;
        return new Promise((resolve) => {
          waiting = (answer) => {
            if (shown) shown.remove();
            resolve(answer);
          };
        });
      },
    };
  }

  /**
   * The question with a text field; Enter or the button submits, the repeat button (if
   * any) asks to see it again.
   * @param {HTMLElement} root
   * @param {Trial} trial
   * @param {string} surround
   * @returns {Promise<Answer>}
   */
  ask(root, trial, surround) {
    const shown = panel(root, surround);
    const form = /** @type {HTMLFormElement} */ (element(shown, "form", "jspsych-afterimage-question"));
    form.autocomplete = "off";
    const question = element(form, "p");
    question.innerHTML = trial.question;
    const field = /** @type {HTMLInputElement} */ (element(form, "input"));
    field.type = "text";
    field.id = "jspsych-afterimage-answer";
    field.name = "answer";
    field.style.width = "20em";
    field.setAttribute("aria-label", question.textContent || "answer");
    const buttons = element(form, "p");
    const submit = /** @type {HTMLButtonElement} */ (element(buttons, "button", "jspsych-btn"));
    submit.type = "submit";
    submit.id = "jspsych-afterimage-submit";
    submit.textContent = trial.button_label;
    const again = trial.repeat_label
      ? /** @type {HTMLButtonElement} */ (element(buttons, "button", "jspsych-btn"))
      : null;
    if (again) {
      again.type = "button";
      again.id = "jspsych-afterimage-repeat";
      again.textContent = /** @type {string} */ (trial.repeat_label);
    }
    const start = performance.now();
    field.focus();
    return new Promise((resolve) => {
      /** @param {Event} event  @param {boolean} repeat */
      const end = (event, repeat) => {
        event.preventDefault();
        shown.remove();
        resolve({ response: field.value, rt: event.timeStamp - start, repeat });
      };
      form.addEventListener("submit", (event) => end(event, false));
      if (again) again.addEventListener("click", (event) => end(event, true));
    });
  }
}

export default AfterimagePlugin;
