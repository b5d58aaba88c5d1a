/*
 * The xr page: the player's sequence in a VR headset, head-locked at the visual angle it
 * was made for, timed in the headset's own frames. In a browser without immersive VR the
 * page is the player (player.js) and nothing here plays.
 *
 * In a session, three.js (vendored, web/vendor/three.min.js) draws one quad an image,
 * data.xr.distance_m straight ahead of the head, data.xr.quad_m wide and high: each frame
 * the quads take the viewer's pose, the point between the eyes that the session reports
 * (three.js's own camera follows the left eye), so wherever the head turns the image
 * stays centred on the line of sight, as a screen a viewer fixates does. Only one quad is shown at a time; the engine (engine.js) switches
 * them on the session's frames (session.requestAnimationFrame, through three.js's
 * animation loop) by the same frame plan and with the same log as the player.
 *
 * window.afterimage.xr, for scripts and logging:
 *   state      "checking", "unsupported" (no immersive VR here: the 2D player is the page),
 *              "idle" (VR is there, no session), "starting", "measuring", "ready" (in VR,
 *              waiting for the trigger or Space), "playing", "stopped", "done", "failed"
 *   reason     why not supported, or what failed
 *   refresh    {period_ms, rate_hz, samples, device_rate_hz}: measured on the session's
 *              frames once it starts, and the rate the device says it runs at (or null)
 *   plan       the segments in XR frames [{image, seconds, first_frame, frames}]
 *   log, runs  as the player's (engine.js play's log; one run a play)
 *   views      the last frame's viewer pose (the XR device's, head centre, metres), the
 *              eyes' places (one a view) and the corners of the quad on show in the same
 *              space, or null with none shown: {time_ms, position: [x, y, z],
 *              orientation: [x, y, z, w], eyes: [[x, y, z]...], corners: [[x, y, z] x 4] | null}
 *   enter()    asks for the session (the "Enter VR" button: a user gesture in a headset)
 *   start()    plays in VR (Space, R, the trigger); returns a Promise of the run
 *   stop()     stops (Esc, the grip)
 *   exit()     ends the session (Esc when not playing)
 * and window.afterimage.logDocument() (the "Download the log" button) holds all of it
 * under `xr`.
 */
"use strict";

(function () {
  /**
   * @typedef {import("./engine.js").Onset} Onset
   * @typedef {import("./engine.js").Playback} Playback
   * @typedef {import("./engine.js").Refresh} Refresh
   * @typedef {import("./engine.js").Fill} Fill
   * @typedef {import("./engine.js").Picture} Picture
   * @typedef {ShownSegment & import("./engine.js").Frames} Planned
   * @typedef {Refresh & { device_rate_hz: number | null }} XrRefresh
   * @typedef {{ started_at: string, log: Onset[], start_ms?: number | null,
   *             end_ms?: number, stopped?: boolean }} Run
   * @typedef {{ time_ms: number, position: number[], orientation: number[],
   *             eyes: number[][], corners: number[][] | null }} Views
   * @typedef {{ logDocument: () => object }} PlayerApi
   */

  const engine = window.AfterimageEngine;
  const THREE = window.THREE;
  const data = /** @type {XrData} */ (engine.readData());
  const player = /** @type {PlayerApi | undefined} */ (window.afterimage);
  if (player === undefined) throw new Error("the xr page needs the player (player.js) first");
  /** @param {string} id */
  const $ = (id) => engine.byId(id, HTMLElement);
  const enterButton = engine.byId("enter-vr", HTMLButtonElement);
  const xrStatus = $("xr-status");
  const MODE = "immersive-vr";
  const NEAR_M = 0.05;
  const FAR_M = 250; // beyond the farthest quad, 100 m

  const api = {
    state: "checking",
    /** @type {string | null} */
    reason: null,
    /** @type {XrRefresh | null} */
    refresh: null,
    /** @type {Planned[]} */
    plan: [],
    /** @type {Onset[]} */
    log: [],
    /** @type {Run[]} */
    runs: [],
    /** @type {Views | null} */
    views: null,
    enter,
    start,
    stop,
    exit,
  };
  Object.assign(player, { xr: api });
  const playerDocument = player.logDocument;
  player.logDocument = () => ({
    ...playerDocument(),
    page: "xr",
    xr: {
      geometry: data.xr,
      state: api.state,
      reason: api.reason,
      refresh: api.refresh,
      plan: api.plan,
      runs: api.runs,
    },
  });

  /** @type {XRSession | null} */
  let session = null;
  /** @type {Playback | null} */
  let playback = null;
  /** @type {((now: DOMHighResTimeStamp) => void)[]} */
  let queued = [];
  /** @type {Scene | null} */
  let scene = null;
  /** @type {Record<string, HTMLImageElement> | null} */
  let images = null;

  /** @param {string} state */
  function setState(state) {
    api.state = state;
    document.body.dataset.xrState = state;
  }

  /** @param {string} text */
  function say(text) {
    xrStatus.textContent = text;
  }

  /** @param {unknown} error */
  function fail(error) {
    console.error(error);
    if (playback) playback.stop();
    playback = null;
    const reason = error instanceof Error ? error.message : String(error);
    api.reason = reason;
    setState("failed");
    say(`VR cannot play: ${reason.replace(/\.$/, "")}.`);
    if (session) session.end().catch(() => {});
  }

  /**
   * The next XR frame: the engine's frames are the session's, run in three.js's animation
   * loop before it draws, so that an image switched in a frame is the one drawn in it.
   * @param {(now: DOMHighResTimeStamp) => void} callback
   */
  function requestXrFrame(callback) {
    queued.push(callback);
  }

  /**
   * What the renderer draws: the surround, one quad an image (all hidden), the prompt,
   * all in front of the head.
   * @typedef {{ renderer: import("three").WebGLRenderer,
   *             scene: import("three").Scene,
   *             camera: import("three").PerspectiveCamera,
   *             head: import("three").Group,
   *             quads: Map<Picture, import("three").Mesh>,
   *             prompt: import("three").Mesh,
   *             show: (image: Picture | Fill) => void }} Scene
   */

  /**
   * @param {Record<string, HTMLImageElement>} loaded
   * @returns {Scene}
   */
  function buildScene(loaded) {
    const renderer = new THREE.WebGLRenderer({ antialias: false, alpha: false });
    renderer.xr.enabled = true;
    renderer.xr.setReferenceSpaceType("local");
    renderer.outputColorSpace = THREE.SRGBColorSpace;
    renderer.domElement.id = "xr-canvas";
    renderer.domElement.hidden = true;
    document.body.appendChild(renderer.domElement);
    const world = new THREE.Scene();
    world.background = new THREE.Color(data.surround);
    const camera = new THREE.PerspectiveCamera(70, 1, NEAR_M, FAR_M);
    const head = new THREE.Group(); // takes the viewer's pose every frame: head-locked
    head.matrixAutoUpdate = false;
    world.add(camera, head);
    const [width, height] = data.xr.quad_m;
    const plane = new THREE.PlaneGeometry(width, height);
    /** @type {Map<Picture, import("three").Mesh>} */
    const quads = new Map();
    for (const [name, image] of Object.entries(loaded)) {
      const quad = new THREE.Mesh(plane, new THREE.MeshBasicMaterial({ map: exactTexture(image) }));
      quad.name = name;
      quad.position.set(0, 0, -data.xr.distance_m);
      quad.visible = false;
      head.add(quad);
      quads.set(image, quad);
    }
    const prompt = promptQuad(width, height);
    head.add(prompt);
    for (const quad of [...quads.values(), prompt]) {
      const material = /** @type {import("three").MeshBasicMaterial} */ (quad.material);
      if (material.map) renderer.initTexture(material.map); // uploaded now, not at an onset
    }
    /** @param {Picture | Fill} image */
    function show(image) {
      for (const quad of quads.values()) quad.visible = false;
      prompt.visible = false;
      if ("fill" in image) {
        world.background = new THREE.Color(image.fill);
        return;
      }
      const quad = quads.get(image);
      if (quad === undefined) throw new Error("the plan shows an image the scene lacks");
      quad.visible = true;
    }
    return { renderer, scene: world, camera, head, quads, prompt, show };
  }

  /**
   * A texture that shows each texel as it is: the stills' sRGB greys, no mipmaps, no blend
   * of neighbours.
   * @param {HTMLImageElement | HTMLCanvasElement} image
   */
  function exactTexture(image) {
    const texture = new THREE.Texture(image);
    texture.colorSpace = THREE.SRGBColorSpace;
    texture.magFilter = THREE.NearestFilter;
    texture.minFilter = THREE.NearestFilter;
    texture.generateMipmaps = false;
    texture.needsUpdate = true;
    return texture;
  }

  /**
   * What to press, where the images will be, while none plays.
   * @param {number} width
   * @param {number} height
   */
  function promptQuad(width, height) {
    const canvas = document.createElement("canvas");
    canvas.width = 1024;
    canvas.height = Math.round((1024 * height) / width);
    const context = canvas.getContext("2d");
    if (context === null) throw new Error("this browser draws no 2D canvas");
    context.fillStyle = data.surround;
    context.fillRect(0, 0, canvas.width, canvas.height);
    context.fillStyle = "#000000";
    context.font = `${Math.round(canvas.height / 14)}px sans-serif`;
    context.textAlign = "center";
    const lines = ["Trigger or Space: start", "Grip or Esc: stop", "Fixate the cross throughout"];
    lines.forEach((line, k) => {
      context.fillText(line, canvas.width / 2, canvas.height * (0.4 + 0.13 * k));
    });
    const material = new THREE.MeshBasicMaterial({ map: exactTexture(canvas) });
    const prompt = new THREE.Mesh(new THREE.PlaneGeometry(width, height), material);
    prompt.name = "prompt";
    prompt.position.set(0, 0, -data.xr.distance_m);
    return prompt;
  }

  /**
   * One XR frame: the engine's callbacks, the quads put in front of the head, the
   * drawing, and what was drawn where.
   * @param {Scene} built
   * @param {DOMHighResTimeStamp} time
   * @param {XRFrame | undefined} frame
   */
  function onXrFrame(built, time, frame) {
    if (frame === undefined) return; // a window frame before the session began: not ours
    const due = queued;
    queued = [];
    for (const callback of due) callback(time);
    const space = built.renderer.xr.getReferenceSpace();
    const pose = space ? frame.getViewerPose(space) : undefined;
    if (pose) {
      built.head.matrix.fromArray(pose.transform.matrix);
      built.head.matrixWorldNeedsUpdate = true;
    }
    built.renderer.render(built.scene, built.camera);
    if (pose) recordViews(built, time, pose);
  }

  /**
   * @param {Scene} built
   * @param {DOMHighResTimeStamp} time
   * @param {XRViewerPose} pose
   */
  function recordViews(built, time, pose) {
    const { position: p, orientation: o } = pose.transform;
    const shown = [...built.quads.values()].find((quad) => quad.visible);
    api.views = {
      time_ms: time,
      position: [p.x, p.y, p.z],
      orientation: [o.x, o.y, o.z, o.w],
      eyes: Array.from(pose.views, (view) => {
        const eye = view.transform.position;
        return [eye.x, eye.y, eye.z];
      }),
      corners: shown ? corners(shown) : null,
    };
  }

  /**
   * The quad's corners in the reference space, as drawn in this frame.
   * @param {import("three").Mesh} quad
   */
  function corners(quad) {
    const [width, height] = data.xr.quad_m;
    return [
      [-1, -1],
      [1, -1],
      [1, 1],
      [-1, 1],
    ].map(([x, y]) => {
      const corner = new THREE.Vector3((x * width) / 2, (y * height) / 2, 0);
      return corner.applyMatrix4(quad.matrixWorld).toArray();
    });
  }

  /** @returns {Promise<void>} */
  async function enter() {
    if (api.state !== "idle" || images === null || navigator.xr === undefined) return;
    setState("starting");
    const built = scene || (scene = buildScene(images));
    /** @type {XRSession} */
    let asked;
    try {
      asked = await navigator.xr.requestSession(MODE, { optionalFeatures: ["local"] });
    } catch (error) {
      // Declined, or the headset is busy: nothing is broken, the button is there again.
      setState("idle");
      say(`VR was not started: ${error instanceof Error ? error.message : String(error)}`);
      return;
    }
    session = asked;
    asked.addEventListener("end", onSessionEnd);
    asked.addEventListener("select", () => play());
    asked.addEventListener("squeeze", () => stop());
    // The loop first, then the session: three.js then runs it on the session's frames only
    // (set during a session, it would run on the window's frames too).
    built.renderer.setAnimationLoop((time, frame) => onXrFrame(built, time, frame));
    await built.renderer.xr.setSession(asked);
    built.renderer.domElement.hidden = false;
    setState("measuring");
    say("In VR: measuring the headset's refresh...");
    const measured = await engine.measureRefresh(40, requestXrFrame);
    const reported = asked.frameRate;
    api.refresh = { ...measured, device_rate_hz: typeof reported === "number" ? reported : null };
    api.plan = engine.framePlan(data.segments, measured.period_ms);
    built.show({ fill: data.surround });
    built.prompt.visible = true;
    setState("ready");
    say(`In VR at ${measured.rate_hz.toFixed(2)} Hz: the trigger or Space starts.`);
  }

  function onSessionEnd() {
    if (playback) playback.stop();
    playback = null;
    session = null;
    queued = [];
    if (scene) {
      scene.renderer.setAnimationLoop(null);
      scene.renderer.domElement.hidden = true;
    }
    if (api.state !== "failed") {
      setState("idle");
      say("Left VR. Enter VR to go back.");
    }
  }

  /** @returns {Promise<Run | null>} */
  async function start() {
    if (!["ready", "stopped", "done"].includes(api.state)) return null;
    if (scene === null || images === null || api.refresh === null) return null;
    const built = scene;
    setState("playing");
    /** @type {Run} */
    const run = { started_at: new Date().toISOString(), log: [] };
    api.runs.push(run);
    const playing = engine.play(built, api.plan, images, {
      period_ms: api.refresh.period_ms,
      requestFrame: requestXrFrame,
    });
    playback = playing;
    api.log = run.log = playing.log;
    const result = await playing.done;
    Object.assign(run, {
      start_ms: result.start_ms,
      end_ms: result.end_ms,
      stopped: Boolean(result.stopped),
    });
    playback = null;
    if (api.state !== "playing") return run; // the session ended meanwhile
    built.show({ fill: data.surround });
    built.prompt.visible = true;
    setState(result.stopped ? "stopped" : "done");
    say(result.stopped ? "Stopped. The trigger plays it again." : "Done. The trigger plays it again.");
    return run;
  }

  function play() {
    start().catch(fail);
  }

  function stop() {
    if (playback) playback.stop();
  }

  function exit() {
    if (session) session.end().catch(fail);
  }

  // In VR the keys are the session's: the player (player.js, listening on the document)
  // must not start a 2D run behind the headset.
  window.addEventListener(
    "keydown",
    (event) => {
      if (session === null) return;
      event.stopPropagation();
      if (event.key === " " || event.key === "r" || event.key === "R") {
        event.preventDefault();
        play();
      } else if (event.key === "Escape") {
        if (playback) stop();
        else exit();
      }
    },
    true,
  );

  enterButton.addEventListener("click", (event) => {
    event.stopPropagation();
    enter().catch(fail);
  });

  /** @returns {Promise<string | null>} why immersive VR cannot be had, or null */
  async function unsupportedReason() {
    if (!window.isSecureContext) return "the page is not opened from a secure origin";
    if (navigator.xr === undefined) return "this browser has no WebXR";
    const supported = await navigator.xr.isSessionSupported(MODE).catch(() => false);
    return supported ? null : "no VR headset is connected";
  }

  Promise.all([unsupportedReason(), engine.loadImages(data.images)])
    .then(([reason, loaded]) => {
      images = loaded;
      if (reason !== null) {
        api.reason = reason;
        setState("unsupported");
        say(`No VR here (${reason}): the page plays in the browser.`);
        return;
      }
      setState("idle");
      enterButton.hidden = false;
      say("A VR headset is there: Enter VR shows the sequence in it.");
    })
    .catch(fail);
})();
