/*
 * The building blocks of a study folder's timeline.js (afterimage-video jspsych, experiment
 * --jspsych): written with the study, not meant to be edited (edit timeline.js instead).
 *
 * afterimageTools:
 *   trial(name, parameters) -> a jsPsychAfterimage trial of the stimulus `name` of study.js
 *       (its images, timing, surround and manifest), `parameters` added or overriding; its
 *       data gets `stimulus: name`. `name` may be a function, called as the trial starts
 *       (jsPsych.evaluateTimelineVariable, in a timeline with timeline_variables).
 *   images() -> every image of study.js, for jsPsychPreload's `images`.
 *   screen(html, {again, button, data}) -> a screen that waits: Space or its button goes on;
 *       with `again` (a label), R or a second button asks for something again, and the
 *       screen's data says again: true.
 *   fullscreen() -> the screen that asks for full screen: Space or its button.
 *   start(jsPsych, timeline) -> runs it (on JATOS once jatos.js has loaded).
 *   finish(jsPsych, name, html) -> the data saved (on JATOS: sent with the study's end;
 *       elsewhere: downloaded as NAME.csv and NAME.json, as jsPsych writes them) and `html`
 *       on screen.
 */
/* global afterimageStudy, jsPsychAfterimage, jsPsychFullscreen, jsPsychSurveyHtmlForm */
/* exported afterimageTools */
"use strict";

const afterimageTools = (function () {
  /** @param {string} name */
  function stimulusOf(name) {
    const stimulus = afterimageStudy.stimuli[name];
    if (!stimulus) throw new Error(`study.js has no stimulus ${JSON.stringify(name)}`);
    return stimulus;
  }

  /**
   * @param {string | (() => string)} name  or a function giving it when the trial starts
   * @param {Record<string, unknown>} [parameters]
   */
  function trial(name, parameters) {
    const pick = typeof name === "function" ? name : () => name;
    const given = parameters || {};
    const then = typeof given.on_finish === "function" ? given.on_finish : () => {};
    const stimulus = () => stimulusOf(pick());
    return {
      type: jsPsychAfterimage,
      bias: () => stimulus().bias,
      triggers: () => stimulus().triggers,
      bias_seconds: () => stimulus().timing.bias_seconds,
      trigger_seconds: () => stimulus().timing.trigger_seconds,
      order: () => stimulus().timing.order,
      surround: () => stimulus().surround,
      manifest: () => stimulus().manifest,
      refresh_samples: afterimageStudy.refresh_samples,
      ...given,
      on_finish: (/** @type {Record<string, unknown>} */ data) => {
        data.stimulus = pick();
        then(data);
      },
    };
  }

  /** Every image of study.js, for jsPsychPreload's `images`. */
  function images() {
    return Object.values(afterimageStudy.stimuli).flatMap((s) => [s.bias, ...s.triggers]);
  }

  /** @param {string} text */
  function escaped(text) {
    const holder = document.createElement("span");
    holder.textContent = text;
    return holder.innerHTML;
  }

  /**
   * Space (or R with `again`) pressed anywhere on the page while `trial` is on screen.
   * @param {(event: KeyboardEvent) => boolean} act  true if it took the key
   */
  function onKeys(act) {
    /** @type {((event: KeyboardEvent) => void) | null} */
    let listener = null;
    return {
      on() {
        listener = (event) => {
          if (!event.repeat && act(event)) event.preventDefault();
        };
        document.addEventListener("keydown", listener);
      },
      off() {
        if (listener) document.removeEventListener("keydown", listener);
        listener = null;
      },
    };
  }

  /**
   * @param {string} html
   * @param {{ again?: string, button?: string, data?: object }} [options]
   */
  function screen(html, options) {
    const { again = null, button = "Continue (Space)", data = {} } = options || {};
    /** @param {string} choice */
    const choose = (choice) => {
      const form = /** @type {HTMLFormElement | null} */ (
        document.getElementById("jspsych-survey-html-form")
      );
      if (!form) return false;
      /** @type {HTMLInputElement} */ (form.elements.namedItem("choice")).value = choice;
      form.requestSubmit();
      return true;
    };
    const keys = onKeys((event) => {
      if (event.key === " ") return choose("continue");
      if (again && (event.key === "r" || event.key === "R")) return choose("again");
      return false;
    });
    const againButton = again
      ? `<p><button type="button" class="jspsych-btn" id="afterimage-again">${escaped(again)} (R)</button></p>`
      : "";
    return {
      type: jsPsychSurveyHtmlForm,
      html: `<div class="afterimage-screen">${html}</div>${againButton}` +
        '<input type="hidden" name="choice" value="continue">',
      button_label: button,
      autofocus: "jspsych-survey-html-form-next",
      data: { screen: true, ...data },
      on_load: () => {
        keys.on();
        const second = document.getElementById("afterimage-again");
        if (second) second.addEventListener("click", () => choose("again"));
      },
      on_finish: (/** @type {{ response: { choice: string }, again?: boolean }} */ result) => {
        keys.off();
        result.again = result.response.choice === "again";
      },
    };
  }

  function fullscreen() {
    const keys = onKeys((event) => {
      const button = document.getElementById("jspsych-fullscreen-btn");
      if (event.key !== " " || !button) return false;
      button.click(); // a key press lets a page ask for full screen, as a click does
      return true;
    });
    return {
      type: jsPsychFullscreen,
      fullscreen_mode: true,
      message:
        "<p>The study runs in full screen, so that every image pixel is one pixel of the" +
        " display.</p>",
      button_label: "Full screen (Space)",
      on_load: keys.on,
      on_finish: keys.off,
    };
  }

  /**
   * @param {JsPsych} jsPsych
   * @param {JsPsychTimeline} timeline
   */
  function start(jsPsych, timeline) {
    /** @type {{ onLoad?: (callback: () => void) => void } | undefined} */
    const jatos = Reflect.get(window, "jatos");
    const run = () => {
      jsPsych.run(timeline).catch((/** @type {unknown} */ error) => console.error(error));
    };
    if (jatos && jatos.onLoad) jatos.onLoad(run);
    else run();
  }

  /**
   * @param {JsPsych} jsPsych
   * @param {string} name
   * @param {string} html
   */
  function finish(jsPsych, name, html) {
    const data = jsPsych.data.get();
    /** @type {{ endStudy?: (data: string) => Promise<void> } | undefined} */
    const jatos = Reflect.get(window, "jatos");
    jsPsych.getDisplayElement().innerHTML = html;
    if (jatos && jatos.endStudy) return jatos.endStudy(data.json());
    data.localSave("csv", `${name}.csv`);
    data.localSave("json", `${name}.json`);
    return Promise.resolve();
  }

  return { trial, images, screen, fullscreen, start, finish, escaped };
})();
