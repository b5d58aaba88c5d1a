// The calibration page's flow: card, distance, gamma, then the paper's tuning procedure
// for one rule set, trial by trial; its arithmetic is calibrate.js (AfterimageCalibrate).
// window.afterimage.state is the screen on show, "loading", "playing", "question", "done",
// or "failed" (the page says why, and what was measured so far stays in localStorage).
"use strict";

(function () {
  /**
   * @typedef {import("./engine.js").Fit} Fit
   * @typedef {import("./engine.js").Onset} Onset
   * @typedef {import("./engine.js").Refresh} Refresh
   * @typedef {import("./engine.js").Segment} Segment
   * @typedef {InstanceType<typeof import("./engine.js").Stage>} Stage
   * @typedef {import("./calibrate.js").Answer} Answer
   * @typedef {import("./calibrate.js").Answered} Answered
   * @typedef {import("./calibrate.js").Display} Display
   * @typedef {import("./calibrate.js").Triple} Triple
   * @typedef {import("./calibrate.js").TunedRules} TunedRules
   * @typedef {CalibrationParameter} Parameter  one parameter's trial maps (pagedata.d.ts)
   * @typedef {{ bias: number, level: number, t: number, parameter: string, value: number,
   *             number: number }} Trial  the trial on show
   * @typedef {Trial & { answer: Answer, onsets: Onset[], one_to_one: boolean }} Logged
   * @typedef {{ name: string, value: number, history: Answered[], tuned_pair: number,
   *             other_pair: [number, number] }} Tuned  one parameter's result
   * @typedef {{ display: Display, rules: TunedRules | null, tuned: Tuned[], trials: Logged[],
   *             timing: CalibrationData["timing"], viewing: CalibrationData["viewing"],
   *             channel_rules?: TunedRules[] }} Results  with --channels, a rule set a primary
   * @typedef {(event: KeyboardEvent) => boolean} KeyHandler  true if it took the key
   */

  const C = window.AfterimageCalibrate;
  const engine = window.AfterimageEngine;
  const data = /** @type {CalibrationData} */ (engine.readData());
  const GAMMAS = [1.6, 1.8, 2.0, 2.2, 2.4, 2.6, 2.8];
  const STORAGE_KEY = "afterimage-calibration";

  const api = Object.assign(window.afterimage || {}, {
    state: "loading",
    /** @type {Trial | null} */
    trial: null,
    /** @type {Logged[]} every trial: parameter, value, the pair shown, the answer */
    log: [],
    results: () => results(),
    /** @type {Refresh | null} */
    refresh: null,
    /** @type {Fit | null} */
    fit: null,
    /** @type {{ offset_px: number, distance_cm: number } | null} */
    blindSpot: null,
  });
  window.afterimage = api;
  /** @param {string} state */
  const setState = (state) => {
    api.state = state;
    document.body.dataset.state = state;
  };

  /** @param {string} id */
  const $ = (id) => engine.byId(id, HTMLElement);
  /** @param {string} id */
  const input = (id) => engine.byId(id, HTMLInputElement);
  /** @param {string} id */
  const canvasById = (id) => engine.byId(id, HTMLCanvasElement);
  const measured = {
    cardCss: C.cardWidthCss(96, 1), // a CSS inch is 96 px: the card's width if that held
    distance: data.viewing.distance_cm,
    gamma: 2.2,
    /** @type {Tuned[]} per parameter: {name, value, history} */
    tuned: [],
  };

  // ---- Screens and keys ----------------------------------------------------------

  /** @type {(() => void) | null} the current screen's "go on" */
  let onSpace = null;
  /** @type {KeyHandler | null} the current screen's other keys */
  let onKey = null;

  /** @param {string} name */
  function show(name) {
    for (const section of document.querySelectorAll(".screen")) {
      section.classList.toggle("shown", section.id === `screen-${name}`);
    }
  }

  /**
   * Show a screen and resolve when Space or its continue button is pressed.
   * @param {string} name
   * @param {KeyHandler} [keys]
   * @returns {Promise<void>}
   */
  function waitOn(name, keys) {
    show(name);
    setState(name);
    return new Promise((resolve) => {
      const button = $(`continue-${name}`);
      const go = () => {
        onSpace = null;
        onKey = null;
        button.onclick = null;
        resolve();
      };
      button.onclick = go;
      onSpace = go;
      onKey = keys || null;
    });
  }

  document.addEventListener("keydown", (event) => {
    if (event.target instanceof HTMLInputElement && event.key !== "Enter") return;
    if ((event.key === " " || event.key === "Enter") && onSpace) {
      event.preventDefault();
      onSpace();
    } else if (onKey && onKey(event)) {
      event.preventDefault();
    }
  });
  // Space is the page's "go on": it must not also press the button that has the focus
  // (a button is pressed when Space is let go).
  document.addEventListener("keyup", (event) => {
    if (event.key === " " && event.target instanceof HTMLButtonElement) event.preventDefault();
  });

  // ---- Geometry ------------------------------------------------------------------

  const dpi = () => C.dpiFromCard(measured.cardCss, window.devicePixelRatio);

  function drawCard() {
    const card = $("card");
    card.style.width = `${measured.cardCss}px`;
    card.style.height = `${(measured.cardCss * C.CARD_MM.height) / C.CARD_MM.width}px`;
    input("card-width").value = String(Math.round(measured.cardCss * 100) / 100);
    $("card-dpi").textContent = dpi().toFixed(1);
  }

  /** @param {number} delta  CSS px */
  function resizeCard(delta) {
    measured.cardCss = Math.min(4000, Math.max(50, measured.cardCss + delta));
    drawCard();
  }

  async function cardScreen() {
    drawCard();
    $("card-smaller").onclick = () => resizeCard(-1);
    $("card-larger").onclick = () => resizeCard(1);
    input("card-width").oninput = () => {
      const value = Number(input("card-width").value);
      if (value >= 50 && value <= 4000) {
        measured.cardCss = value;
        drawCard();
      }
    };
    await waitOn("card", (event) => {
      const step = event.shiftKey ? 10 : 1;
      if (event.key === "ArrowLeft") resizeCard(-step);
      else if (event.key === "ArrowRight") resizeCard(step);
      else return false;
      return true;
    });
  }

  async function distanceScreen() {
    const distance = input("distance");
    distance.value = String(measured.distance);
    distance.oninput = () => {
      const value = Number(distance.value);
      if (value > 0) measured.distance = value;
    };
    $("blind-spot").onclick = () => blindSpot(distance);
    await waitOn("distance");
  }

  /** @param {HTMLCanvasElement} canvas */
  function context2d(canvas) {
    const context = canvas.getContext("2d");
    if (context === null) throw new Error("this browser draws no 2D canvas");
    return context;
  }

  /**
   * The dot moves away from the cross at 2 cm a second; Space where it vanishes.
   * @param {HTMLInputElement} distance  the field that shows the distance found
   */
  function blindSpot(distance) {
    if (document.activeElement instanceof HTMLElement) document.activeElement.blur();
    const area = $("blind-spot-area");
    const canvas = canvasById("blind-spot-canvas");
    const ratio = window.devicePixelRatio;
    const perCm = dpi() / 2.54;
    canvas.width = Math.round(30 * perCm);
    canvas.height = Math.round(3 * perCm);
    canvas.style.width = `${canvas.width / ratio}px`;
    area.hidden = false;
    const context = context2d(canvas);
    const fixation = canvas.width - perCm;
    const started = performance.now();
    let offset = 0;
    let running = true;
    const saved = onSpace;
    onSpace = () => {
      running = false;
      onSpace = saved;
      measured.distance = Math.round(C.distanceFromBlindSpot(offset, dpi()));
      api.blindSpot = { offset_px: offset, distance_cm: measured.distance };
      distance.value = String(measured.distance);
      area.hidden = true;
    };
    /** @param {DOMHighResTimeStamp} now */
    const frame = (now) => {
      if (!running) return;
      offset = ((now - started) / 1000) * 2 * perCm;
      context.fillStyle = "#fff";
      context.fillRect(0, 0, canvas.width, canvas.height);
      context.fillStyle = "#000";
      const y = canvas.height / 2;
      context.fillRect(fixation - perCm / 4, y - 1, perCm / 2, 3);
      context.fillRect(fixation - 1, y - perCm / 4, 3, perCm / 2);
      context.beginPath();
      context.arc(fixation - offset, y, perCm / 4, 0, 2 * Math.PI);
      context.fill();
      if (fixation - offset > 0) requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  }

  // ---- Gamma ---------------------------------------------------------------------

  /** @param {number} gamma */
  function gammaPatch(gamma) {
    const size = 120; // device pixels: the lines are one device pixel each
    const canvas = document.createElement("canvas");
    canvas.width = size;
    canvas.height = size;
    canvas.style.width = `${size / window.devicePixelRatio}px`;
    canvas.dataset.gamma = String(gamma);
    canvas.id = `gamma-${String(gamma).replace(".", "")}`;
    const context = context2d(canvas);
    const pixels = context.createImageData(size, size);
    const g = C.greyForGamma(gamma);
    for (let y = 0; y < size; y += 1) {
      for (let x = 0; x < size; x += 1) {
        const inDisc = (x - size / 2) ** 2 + (y - size / 2) ** 2 < (size / 4) ** 2;
        const value = inDisc ? g : y % 2 === 0 ? 0 : 255;
        pixels.data.set([value, value, value, 255], 4 * (y * size + x));
      }
    }
    context.putImageData(pixels, 0, 0);
    return canvas;
  }

  async function gammaScreen() {
    const patches = $("gamma-patches");
    const canvases = GAMMAS.map(gammaPatch);
    patches.replaceChildren(...canvases);
    /** @param {number} gamma */
    const choose = (gamma) => {
      measured.gamma = gamma;
      for (const patch of canvases) {
        patch.classList.toggle("chosen", Number(patch.dataset.gamma) === gamma);
      }
      $("gamma-chosen").textContent = gamma.toFixed(1);
    };
    for (const patch of canvases) {
      patch.onclick = () => choose(Number(patch.dataset.gamma));
    }
    choose(measured.gamma);
    await waitOn("gamma", (event) => {
      const index = GAMMAS.indexOf(measured.gamma);
      if (event.key === "ArrowLeft") choose(GAMMAS[Math.max(0, index - 1)]);
      else if (event.key === "ArrowRight") choose(GAMMAS[Math.min(GAMMAS.length - 1, index + 1)]);
      else return false;
      return true;
    });
  }

  // ---- Trials --------------------------------------------------------------------

  /**
   * Values packed by calibration.py (`packed`): little-endian, zlib-compressed, base64.
   * @template {Uint8Array | Uint16Array} T
   * @param {string} base64
   * @param {{ new (buffer: ArrayBuffer): T }} Type
   * @returns {Promise<T>}
   */
  async function decode(base64, Type) {
    const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Type(await new Response(stream).arrayBuffer());
  }

  /** @param {Parameter} parameter */
  async function loadMaps(parameter) {
    const maps = parameter.maps;
    try {
      return {
        bias: await decode(maps.bias, Uint16Array),
        trigger: await decode(maps.trigger, Uint16Array),
        codes: await decode(data.crosshair.codes, Uint8Array),
      };
    } catch (error) {
      const reason = error instanceof Error ? ` (${error.message})` : "";
      throw new Error(`the trial images of ${parameter.name} cannot be read${reason}`);
    }
  }

  /**
   * One trial image: the tuned pair's grey in the mask's cells, the other pair's elsewhere.
   * @param {ArrayLike<number>} counts
   * @param {ArrayLike<number>} codes
   * @param {number} area
   * @param {"bias" | "trigger"} side
   * @param {Parameter} parameter
   * @param {readonly Triple[]} pairs
   */
  function trialImage(counts, codes, area, side, parameter, pairs) {
    const [width, height] = data.size;
    const column = side === "bias" ? 0 : 1;
    const other = pairs[parameter.other][column];
    const tuned = pairs[parameter.tuned][column];
    const colours = {
      ...data.crosshair,
      channel: parameter.channel,
      others: data.channels?.others,
    };
    const pixels = C.composeImage(counts, codes, area, other, tuned, colours);
    return new ImageData(pixels, width, height);
  }

  // The engine's stage: images at one device pixel an image pixel, on the surround grey.
  /** @type {Promise<{ stage: Stage, refresh: Refresh }> | null} */
  let shown = null;

  /** @param {ImageData} image */
  function imageCanvas(image) {
    const canvas = document.createElement("canvas");
    canvas.width = image.width;
    canvas.height = image.height;
    context2d(canvas).putImageData(image, 0, 0);
    return canvas;
  }

  /** The stage and the display's refresh, measured on the first trial. */
  function stageReady() {
    if (shown === null) {
      const [width, height] = data.size;
      const stage = new engine.Stage($("stage"), { width, height, surround: data.surround });
      shown = engine.measureRefresh().then((refresh) => {
        api.refresh = refresh;
        return { stage, refresh };
      });
    }
    return shown;
  }

  /**
   * Rest (the surround grey), bias, trigger: counted in display frames by the engine.
   * @param {readonly Segment[]} segments
   * @param {Record<string, HTMLCanvasElement>} images
   */
  async function present(segments, images) {
    document.body.classList.add("playing");
    const { stage, refresh } = await stageReady();
    const fit = stage.layout();
    api.fit = fit;
    // Shown when the trial is over (and kept in the log): the greys and angles are only the
    // package's where the image is drawn 1:1.
    $("status").textContent = fit.problems.map((problem) => `Not shown 1:1: ${problem}.`).join(" ");
    setState("playing");
    const plan = engine.framePlan(segments, refresh.period_ms);
    const playback = engine.play(stage, plan, images, { period_ms: refresh.period_ms });
    const played = await playback.done;
    stage.show({ fill: data.surround });
    document.body.classList.remove("playing");
    return played.log;
  }

  /**
   * @param {Parameter} parameter
   * @returns {Promise<Answer>}
   */
  function question(parameter) {
    show("question");
    $("question-which").textContent = parameter.which;
    setState("question");
    /** @type {Record<string, Answer>} */
    const keys = { l: "lighter", d: "darker", e: "even" };
    return new Promise((resolve) => {
      /** @param {Answer} value */
      const answer = (value) => {
        onKey = null;
        for (const name of C.ANSWERS) $(name).onclick = null;
        resolve(value);
      };
      for (const name of C.ANSWERS) $(name).onclick = () => answer(name);
      onKey = (event) => {
        const key = event.key.toLowerCase();
        if (!Object.hasOwn(keys, key)) return false;
        const chosen = keys[key];
        answer(chosen);
        return true;
      };
    });
  }

  /** @param {Parameter} parameter */
  function specOf(parameter) {
    return {
      start: parameter.start,
      low: parameter.low,
      high: parameter.high,
      step: data.step,
      tolerance: data.tolerance,
      maxTrials: data.max_trials,
    };
  }

  /**
   * The procedure for one parameter; `current` holds every parameter's value so far
   * (the tuned ones tuned, the rest at their start), for the pairs that depend on them.
   * @param {number} index
   * @param {readonly number[]} current
   * @param {boolean} first  the session's first trial, which needs no rest before it
   * @returns {Promise<Tuned>}
   */
  async function tune(index, current, first) {
    const parameter = data.parameters[index];
    setState("loading"); // the trial maps are decoded
    const maps = await loadMaps(parameter);
    const spec = specOf(parameter);
    /** @type {Answered[]} */
    const history = [];
    $("tune-title").textContent = `Tuning ${parameter.name} (${index + 1} of ${data.parameters.length})`;
    $("tune-what").textContent = parameter.what;
    $("tune-trial").textContent = "1";
    await waitOn("tune");
    let value = C.nextValue(spec, history);
    while (value !== null) {
      const values = current.slice();
      values[index] = value;
      const pairs = C.pairsAt(data.rules.form, C.ownValues(values, index, data.channels));
      const [bias, t, level] = pairs[parameter.tuned];
      const number = history.length + 1;
      const trial = { bias, level, t, parameter: parameter.name, value, number };
      api.trial = trial;
      const images = {
        bias: imageCanvas(trialImage(maps.bias, maps.codes, 1, "bias", parameter, pairs)),
        trigger: imageCanvas(
          trialImage(maps.trigger, maps.codes, data.blur * data.blur, "trigger", parameter, pairs),
        ),
      };
      const resting = first && history.length === 0 ? 0 : data.timing.rest_seconds;
      const onsets = await present(
        [
          { image: { fill: data.surround }, name: "rest", seconds: resting },
          { image: "bias", seconds: data.timing.bias_seconds },
          { image: "trigger", seconds: data.timing.trigger_seconds },
        ],
        images,
      );
      const answer = await question(parameter);
      history.push({ value, answer });
      const oneToOne = api.fit !== null && api.fit.one_to_one;
      api.log.push({ ...trial, answer, onsets, one_to_one: oneToOne });
      save();
      value = C.nextValue(spec, history);
      $("tune-trial").textContent = String(history.length + 1);
    }
    api.trial = null;
    const own = C.ownValues(current, index, data.channels);
    const [b0, t0] = C.pairsAt(data.rules.form, own)[parameter.other];
    return {
      name: parameter.name,
      value: C.estimate(spec, history),
      history,
      tuned_pair: parameter.tuned,
      other_pair: [b0, t0],
    };
  }

  // ---- Results -------------------------------------------------------------------

  function displayName() {
    const name = input("display-name").value.trim();
    return name || "my-display";
  }

  /** @returns {Results} */
  function results() {
    const values = measured.tuned.map((entry) => entry.value);
    const complete = values.length === data.parameters.length;
    const name = displayName();
    const display = {
      name,
      dpi: Math.round(dpi() * 10) / 10,
      distance_cm: Math.round(measured.distance * 10) / 10,
      gamma: measured.gamma,
      date: new Date().toISOString().slice(0, 10),
      notes:
        `calibrated with ${data.rules.tunes}: ` +
        measured.tuned.map((t) => `${t.name} = ${t.value} (${t.history.length} trials)`).join(", "),
    };
    const rules = complete
      ? {
          name: `${data.rules.tunes}-${name}`,
          tunes: data.rules.tunes,
          pairs: C.pairsAt(data.rules.form, C.ownValues(values, 0, data.channels)),
        }
      : null;
    const channels =
      complete && data.channels
        ? C.channelRuleSets(data.rules, values, data.channels, name)
        : null;
    return {
      display,
      rules,
      tuned: measured.tuned,
      trials: api.log,
      timing: data.timing,
      viewing: data.viewing,
      ...(channels ? { channel_rules: channels } : {}),
    };
  }

  function save() {
    try {
      localStorage.setItem(STORAGE_KEY, JSON.stringify(results()));
    } catch (error) {
      $("status").textContent = `not kept in this browser: ${error}`;
    }
  }

  /**
   * With --channels, each primary's rule set by the primary's name (the profile's tables).
   * @param {Results} found
   */
  function perPrimary(found) {
    const names = data.channels ? data.channels.names : [];
    return found.channel_rules?.map((rules, index) => ({ primary: names[index], rules }));
  }

  // Once every parameter is tuned: the results with their rule set.
  function doneScreen() {
    show("done");
    const here = { dpi: dpi(), distance_cm: measured.distance };
    $("done-geometry").textContent = C.viewingNote(here, data.viewing);
    const fill = () => {
      const found = results();
      const rules = found.rules;
      if (rules === null) throw new Error("the done screen before every parameter was tuned");
      $("done-display").textContent = C.profileToml(found.display, rules, perPrimary(found));
      $("done-rules").textContent = (found.channel_rules ?? [rules]).map(C.ruleSetToml).join("\n");
      save();
      return { ...found, rules };
    };
    input("display-name").oninput = fill;
    fill();
    $("download-display").onclick = () => {
      const found = fill();
      const text = C.profileToml(found.display, found.rules, perPrimary(found));
      engine.download(`${found.display.name}.toml`, text, "text/plain");
    };
    $("download-rules").onclick = () => {
      const found = fill();
      for (const r of found.channel_rules ?? [found.rules]) {
        engine.download(`${r.name}.toml`, C.ruleSetToml(r), "text/plain");
      }
    };
    $("download-results").onclick = () => {
      const found = fill();
      engine.download(`${found.display.name}-answers.json`, JSON.stringify(found, null, 1), "application/json");
    };
    setState("done");
  }

  async function run() {
    for (const element of document.querySelectorAll(".rules-name")) {
      element.textContent = data.rules.tunes;
    }
    const perTrial = data.timing.bias_seconds + data.timing.trigger_seconds + data.timing.rest_seconds + 5;
    const minutes = (data.parameters.length * data.max_trials * perTrial) / 60;
    $("intro-minutes").textContent = String(Math.ceil(minutes + 3));
    $("tune-bias-seconds").textContent = String(data.timing.bias_seconds);
    $("tune-trigger-seconds").textContent = String(data.timing.trigger_seconds);
    $("tune-rest-seconds").textContent = String(data.timing.rest_seconds);
    await waitOn("intro");
    await cardScreen();
    await distanceScreen();
    await gammaScreen();
    const current = data.parameters.map((parameter) => parameter.start);
    for (const index of data.parameters.keys()) {
      const found = await tune(index, current, index === 0);
      current[index] = found.value;
      measured.tuned.push(found);
      save();
    }
    doneScreen();
  }

  /**
   * What went wrong, on the page itself: the calibration goes no further.
   * @param {unknown} error
   */
  function fail(error) {
    console.error(error);
    onSpace = null;
    onKey = null;
    document.body.classList.remove("playing");
    show("failed"); // no screen: the status line says it
    save();
    const reason = error instanceof Error ? error.message : String(error);
    $("status").textContent =
      `The calibration cannot go on: ${reason.replace(/\.$/, "")}. What was measured so far` +
      ` is kept in this browser (localStorage, ${STORAGE_KEY}).`;
    setState("failed");
  }

  run().catch(fail);
})();
