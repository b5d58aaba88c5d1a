/*
 * The player page: one sequence (or several plays of it), shown by the engine.
 *
 * window.afterimage, for scripts and logging:
 *   state      "loading", "ready", "playing", "stopped", "done", or "failed" (the images
 *              would not load or a play went wrong: the page says why and plays no more)
 *   log        the latest play's onsets [{image, onset_ms, frame, planned_frame, frames,
 *              missed, missed_frames}] (see engine.js)
 *   runs       every play so far: {started_at, start_ms, end_ms, stopped, log}
 *   refresh    {period_ms, rate_hz, samples}, measured once loaded
 *   fit        the stage's 1:1 check {one_to_one, dpr, window, problems}
 *   plan       the segments in display frames [{image, seconds, first_frame, frames}]
 *   start()    plays (also what Space, a click and R do); returns a Promise of the run
 *   stop()     stops (Esc)
 *   logDocument()  the JSON the "Download the log" button saves
 */
"use strict";

(function () {
  /**
   * @typedef {import("./engine.js").Fit} Fit
   * @typedef {import("./engine.js").Onset} Onset
   * @typedef {import("./engine.js").Playback} Playback
   * @typedef {import("./engine.js").Refresh} Refresh
   * @typedef {ShownSegment & import("./engine.js").Frames} Planned
   * @typedef {{ started_at: string, fit: Fit, log: Onset[], start_ms?: number | null,
   *             end_ms?: number, stopped?: boolean }} Run
   */

  const engine = window.AfterimageEngine;
  const data = /** @type {PlayerData} */ (engine.readData());
  /** @param {string} id */
  const $ = (id) => engine.byId(id, HTMLElement);
  const body = document.body;
  const intro = $("intro");
  const statusLine = $("status");
  const problemList = $("problems");
  const keys = $("keys");
  $("title").textContent = data.title;
  document.title = data.title;

  const stage = new engine.Stage($("stage"), {
    width: data.width,
    height: data.height,
    surround: data.surround,
  });
  const api = {
    state: "loading",
    /** @type {Onset[]} */
    log: [],
    /** @type {Run[]} */
    runs: [],
    /** @type {Refresh | null} */
    refresh: null,
    fit: stage.lastFit,
    /** @type {(Fit & { at_ms: number })[]} */
    fit_changes: [],
    /** @type {Planned[]} */
    plan: [],
    /** @type {{ at_ms: number, granted: boolean }[]} */
    fullscreen: [],
    start,
    stop,
    logDocument,
  };
  window.afterimage = api;
  /** @type {Record<string, HTMLImageElement> | null} */
  let images = null;
  /** @type {Playback | null} */
  let playback = null;
  let stopAsked = false; // Esc while full screen is being asked for: stop before playing

  /** @param {Fit} fit */
  function showProblems(fit) {
    problemList.replaceChildren(
      ...fit.problems.map((text) => {
        const item = document.createElement("li");
        item.textContent = `Not shown 1:1: ${text}.`;
        return item;
      }),
    );
  }

  stage.onfit = (fit) => {
    api.fit = fit;
    api.fit_changes.push({ at_ms: performance.now(), ...fit });
    showProblems(fit);
  };
  showProblems(stage.lastFit);

  /** @param {string} state */
  function setState(state) {
    api.state = state;
    body.classList.toggle("playing", state === "playing");
    intro.hidden = state === "playing";
    body.dataset.state = state;
  }

  /**
   * What went wrong, where the viewer looks (and in the console): nothing plays after it.
   * @param {unknown} error
   */
  function fail(error) {
    console.error(error);
    if (playback) playback.stop();
    playback = null;
    setState("failed");
    const reason = error instanceof Error ? error.message : String(error);
    statusLine.textContent = `This page cannot play: ${reason.replace(/\.$/, "")}.`;
    if (document.fullscreenElement) document.exitFullscreen().catch(() => {});
  }

  /** @returns {Promise<Run | null>} */
  async function start() {
    if (["loading", "playing", "failed"].includes(api.state)) return null;
    if (images === null || api.refresh === null) return null; // not loaded: the state says
    setState("playing");
    stopAsked = false;
    const granted = await engine.requestFullscreen(document.documentElement);
    api.fullscreen.push({ at_ms: performance.now(), granted });
    /** @type {Run} */
    const run = { started_at: new Date().toISOString(), fit: stage.layout(), log: [] };
    api.runs.push(run);
    api.log = run.log;
    const playing = engine.play(stage, api.plan, images, { period_ms: api.refresh.period_ms });
    playback = playing;
    api.log = run.log = playing.log;
    if (stopAsked) playing.stop();
    const result = await playing.done;
    Object.assign(run, {
      start_ms: result.start_ms,
      end_ms: result.end_ms,
      stopped: Boolean(result.stopped),
    });
    playback = null;
    stage.show({ fill: data.surround });
    setState(result.stopped ? "stopped" : "done");
    statusLine.textContent = result.stopped
      ? "Stopped. R or Space plays it again."
      : "Done. R or Space plays it again.";
    if (document.fullscreenElement) document.exitFullscreen().catch(() => {});
    return run;
  }

  // What Space, R and the clicks do: a failed run is shown on the page, not lost.
  function play() {
    start().catch(fail);
  }

  function stop() {
    if (playback) playback.stop();
    else if (api.state === "playing") stopAsked = true;
  }

  function logDocument() {
    return {
      page: "player",
      title: data.title,
      user_agent: navigator.userAgent,
      size: [data.width, data.height],
      segments: data.segments,
      refresh: api.refresh,
      plan: api.plan,
      fit: api.fit,
      fit_changes: api.fit_changes,
      fullscreen: api.fullscreen,
      runs: api.runs,
    };
  }

  $("download-log").addEventListener("click", (event) => {
    event.stopPropagation();
    // The page's logDocument, which a script after this one may extend (xr.js does).
    const text = JSON.stringify(api.logDocument(), null, 1);
    engine.download("afterimage-log.json", text, "application/json");
  });
  $("play").addEventListener("click", (event) => {
    event.stopPropagation();
    play();
  });
  intro.addEventListener("click", (event) => {
    if (event.target === intro) play();
  });
  $("stage").addEventListener("click", play);

  document.addEventListener("keydown", (event) => {
    if (event.key === " " || event.key === "r" || event.key === "R") {
      event.preventDefault();
      play();
    } else if (event.key === "Escape") {
      stop();
    } else if (event.key === "?") {
      keys.hidden = !keys.hidden;
    }
  });

  Promise.all([engine.loadImages(data.images), engine.measureRefresh()])
    .then(([loaded, refresh]) => {
      images = loaded;
      api.refresh = refresh;
      api.plan = engine.framePlan(data.segments, refresh.period_ms);
      const seconds = api.plan.reduce((sum, segment) => sum + segment.seconds, 0);
      statusLine.textContent =
        `${api.plan.length} images, ${seconds.toFixed(1)} s; display refresh` +
        ` ${refresh.rate_hz.toFixed(2)} Hz. Ready.`;
      setState("ready");
    })
    .catch(fail);
})();
