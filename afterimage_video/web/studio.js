/*
 * The studio's page: the settings (a preset's keys) in a form, the images beside them,
 * updated on every change; play (the player page, web/engine.js) and export.
 *
 * window.afterimageStudio, for scripts and tests:
 *   state          "loading", "ready", "updating" or "error"
 *   settings       the preset keys shown (a copy)
 *   set(settings)  shows these settings; a Promise that resolves once their images show
 *                  (or their problem does: see error)
 *   last_update_ms from the change to the new images on screen, the latest update
 *   last_server_ms the server's share of it (render, percepts, audit, PNGs)
 *   last_server_cpu_ms  the processor time the server took for it (all its threads)
 *   error          the message shown (the command line's), or null
 *   audit          the audit of the images shown (`audit --json`), OCR once it is done
 *   export(format) "mp4", "gif", "mov", "glb", "player", "xr" or "preset": a Promise of
 *                  the written file's name in the studio's folder (--out)
 *   play()         plays full screen; a Promise of the player's run
 *   undo(), redo() as Ctrl-Z and Ctrl-Shift-Z
 */
"use strict";

/**
 * @typedef {Record<string, any>} Settings
 * @typedef {{message: string, field: string}} Problem
 * @typedef {{ok: boolean, error?: Problem, images?: Record<string, string>,
 *   diagrams?: Diagram[], audit?: any, notes?: string[], frames?: number, size?: number[],
 *   server_ms?: number, server_cpu_ms?: number, shown_scale?: number,
 *   inline?: Record<string, string>}} Update
 * @typedef {{url: string, caption: string}} Diagram a rule set's, captioned by its channels
 * @typedef {{version: number, resolve: () => void}} Waiter
 */

(function () {
  const dataElement = /** @type {HTMLElement} */ (document.getElementById("studio-data"));
  const data = JSON.parse(dataElement.textContent || "{}");
  const KINDS = ["text", "svg", "image", "grid", "pattern"];
  const UPLOADED = { svg: "svg", image: "image", grid: "grid" };
  const OCR_DELAY_MS = 600;

  /** @param {string} id @returns {any} */
  const $ = (id) => document.getElementById(id);
  /** @param {Settings} value @returns {Settings} */
  const copy = (value) => JSON.parse(JSON.stringify(value));
  /** @param {number} ms @returns {Promise<void>} */
  const sleep = (ms) =>
    new Promise((resolve) => {
      setTimeout(resolve, ms);
    });

  /** @type {Settings} */
  let settings = fromFragment() || copy(data.settings);
  /** @type {string[]} */
  const past = [];
  /** @type {string[]} */
  let future = [];
  let version = 0;
  let shownVersion = 0;
  let busy = false;
  /** @type {number | null} */
  let changedAt = null;
  /** @type {Waiter[]} */
  const waiters = [];
  let lastShownJson = JSON.stringify(settings);

  const api = {
    state: "loading",
    /** @returns {Settings} */
    get settings() {
      return copy(settings);
    },
    set,
    last_update_ms: /** @type {number | null} */ (null),
    last_server_ms: /** @type {number | null | undefined} */ (null),
    last_server_cpu_ms: /** @type {number | null | undefined} */ (null),
    error: /** @type {string | null} */ (null),
    audit: /** @type {any} */ (null),
    exportAs,
    export: exportAs,
    play,
    undo,
    redo,
    player: /** @type {any} */ (null),
  };
  /** @type {any} */ (window).afterimageStudio = api;

  /** @param {string} state */
  function setState(state) {
    api.state = state;
    document.body.dataset.state = state;
    const shown = {
      loading: "Loading...",
      updating: "Updating...",
      ready: "Ready",
      error: "Error",
    };
    $("status").textContent = /** @type {Record<string, string>} */ (shown)[state] || state;
  }

  /** @returns {Settings | null} */
  function fromFragment() {
    if (location.hash.length < 2) return null;
    try {
      const parsed = JSON.parse(decodeURIComponent(location.hash.slice(1)));
      return parsed && typeof parsed === "object" && !Array.isArray(parsed) ? parsed : null;
    } catch (error) {
      return null;
    }
  }

  /** @param {string} url @param {any} body @returns {Promise<any>} */
  async function post(url, body) {
    const isRaw = body instanceof Blob || typeof body === "string";
    const response = await fetch(url, {
      method: "POST",
      credentials: "same-origin",
      headers: { "content-type": isRaw ? "application/octet-stream" : "application/json" },
      body: isRaw ? body : JSON.stringify(body),
    });
    if (!response.ok)
      return { ok: false, error: { message: await response.text(), field: "general" } };
    return response.json();
  }

  // The form: every input writes one key of the settings (empty: the key left out).

  /** @param {string} text @returns {any} */
  function numberOrText(text) {
    const trimmed = text.trim();
    if (/^-?\d+$/.test(trimmed) && Math.abs(Number(trimmed)) <= Number.MAX_SAFE_INTEGER)
      return Number(trimmed);
    if (/^-?\d*\.\d+$/.test(trimmed)) return Number(trimmed);
    return trimmed;
  }

  /** @param {string} text @returns {any} */
  function secondsList(text) {
    const parts = text.split(",").map((part) => numberOrText(part));
    return parts.length === 1 ? parts[0] : parts;
  }

  const FIELDS = [
    { id: "size", key: "size", read: (/** @type {string} */ t) => t.trim() },
    { id: "square", key: "square", read: numberOrText },
    { id: "blur", key: "blur", read: numberOrText },
    { id: "seed", key: "seed", read: numberOrText },
    { id: "viewing", key: "viewing", read: (/** @type {string} */ t) => t.trim() },
    { id: "fps", key: "fps", read: numberOrText },
    { id: "bias-seconds", key: "bias_seconds", read: numberOrText },
    { id: "trigger-seconds", key: "trigger_seconds", read: secondsList },
    { id: "order", key: "order", read: (/** @type {string} */ t) => t },
    { id: "display", key: "display", read: (/** @type {string} */ t) => t },
    { id: "title", key: "title", read: (/** @type {string} */ t) => t },
    // Colour (docs/colour.md): any of these turns it on; rules a channel as --rules takes it.
    { id: "channels", key: "channels", read: (/** @type {string} */ t) => t },
    { id: "text-colour", key: "text_colour", read: (/** @type {string} */ t) => t.trim() },
    {
      id: "background-colour",
      key: "background_colour",
      read: (/** @type {string} */ t) => t.trim(),
    },
  ];

  /** A rule set a channel ("f6,f2,f6", or a preset's list of three), not one of the select's.
   * @param {any} rules @returns {boolean} */
  const perChannel = (rules) =>
    Array.isArray(rules) || (typeof rules === "string" && rules.includes(","));

  /** A target's keys that are lists written A/B: its levels, or its CSS colours. */
  const SLASHED = ["levels", "colours"];

  /** @param {any} value @param {string} [key] @returns {string} */
  function shownValue(value, key) {
    if (value === undefined || value === null) return "";
    if (!Array.isArray(value)) return String(value);
    return value.join(key === "size" ? "x" : SLASHED.includes(key || "") ? "/" : ",");
  }

  function fillSelects() {
    const rules = $("rules");
    const names = [...Object.keys(data.rule_sets || {})];
    const single = perChannel(settings.rules) ? "f6" : settings.rules;
    if (typeof single === "string" && !names.includes(single)) names.push(single);
    rules.replaceChildren(...names.map((name) => new Option(name, name)));
    rules.value = single || "f6";
    const display = $("display");
    const displays = ["", ...(data.displays || [])];
    if (typeof settings.display === "string" && !displays.includes(settings.display))
      displays.push(settings.display);
    display.replaceChildren(...displays.map((name) => new Option(name || "(none)", name)));
  }

  function applyToForm() {
    fillSelects();
    for (const field of FIELDS) $(field.id).value = shownValue(settings[field.key], field.key);
    $("rules").value = perChannel(settings.rules) ? "f6" : settings.rules || "f6";
    $("channel-rules").value = perChannel(settings.rules) ? shownValue(settings.rules) : "";
    renderTargets();
    showPairs();
  }

  function readForm() {
    for (const field of FIELDS) {
      const value = field.read($(field.id).value);
      if (value === "" || (Array.isArray(value) && value.every((v) => v === "")))
        delete settings[field.key];
      else settings[field.key] = value;
    }
    settings.rules = $("channel-rules").value.trim() || $("rules").value;
  }

  // Targets: one row each, editing its table's keys (keys the row does not show are kept).

  /** @param {Settings} entry @returns {string} */
  const kindOf = (entry) => KINDS.find((kind) => kind in entry) || "text";

  /** @param {HTMLElement} row @param {string} label @param {HTMLElement} input */
  function labelled(row, label, input) {
    const element = document.createElement("label");
    element.append(`${label} `, input);
    row.append(element);
  }

  /** @param {Settings} entry @param {string} key @param {string} id @param {string} placeholder */
  function keyInput(entry, key, id, placeholder) {
    const input = document.createElement("input");
    input.id = id;
    input.placeholder = placeholder;
    input.size = 8;
    input.value = shownValue(entry[key], key);
    input.addEventListener("input", () => {
      const parts = input.value.split("/").map((part) => part.trim());
      const value =
        key === "levels"
          ? parts.map(numberOrText)
          : key === "colours"
            ? parts
            : numberOrText(input.value);
      if (input.value.trim() === "") delete entry[key];
      else entry[key] = key === "text" ? input.value : value;
      changed();
    });
    return input;
  }

  /** @param {Settings} entry @param {string} key @param {string} kind @param {string} accept @param {string} id */
  function uploadInput(entry, key, kind, accept, id) {
    const input = document.createElement("input");
    input.type = "file";
    input.accept = accept;
    input.id = id;
    async function upload() {
      const file = input.files && input.files[0];
      if (!file) return;
      const stored = await post(
        `/api/upload?kind=${kind}&name=${encodeURIComponent(file.name)}`,
        file,
      );
      if (!stored.ok) return showProblem(stored.error);
      entry[key] = stored.name;
      changed();
      renderTargets();
    }
    input.addEventListener("change", () => void upload());
    return input;
  }

  /** @param {Settings} entry @param {string} kind @param {string} name @param {string} id */
  function pasteInput(entry, kind, name, id) {
    const area = document.createElement("textarea");
    area.id = id;
    area.rows = 3;
    area.placeholder =
      kind === "grid"
        ? "an ASCII grid: digits 1-9, or legend: r = #ff0000, . = background lines first"
        : "paste an SVG drawing";
    const use = document.createElement("button");
    use.type = "button";
    use.textContent = "Use";
    async function usePasted() {
      const stored = await post(`/api/upload?kind=${kind}&name=${name}`, area.value);
      if (!stored.ok) return showProblem(stored.error);
      entry[kind] = stored.name;
      changed();
      renderTargets();
    }
    use.addEventListener("click", () => void usePasted());
    return [area, use];
  }

  /** @param {Settings} entry @param {number} k @returns {HTMLElement} */
  function targetRow(entry, k) {
    const row = document.createElement("div");
    row.className = "target";
    const kind = kindOf(entry);
    const select = document.createElement("select");
    select.id = `kind-${k}`;
    select.replaceChildren(...KINDS.map((name) => new Option(name, name)));
    select.value = kind;
    select.addEventListener("change", () => {
      const fresh = { text: { text: "hello" }, pattern: { pattern: "checkerboard" } };
      settings.targets[k - 1] = /** @type {any} */ (fresh)[select.value] || {};
      changed();
      renderTargets();
    });
    row.append(`${k}. `, select, " ");
    const suffix = k === 1 ? "" : `-${k}`;
    if (kind === "text") {
      labelled(row, "Word", keyInput(entry, "text", `text${suffix}`, "word"));
      labelled(
        row,
        "Font",
        uploadInput(entry, "font", "font", ".ttf,.otf,.woff,.woff2,.ttc,.otc", `font${suffix}`),
      );
      if (entry.font) {
        const plain = document.createElement("button");
        plain.type = "button";
        plain.textContent = `${entry.font.split("/").pop()}: use the grid font`;
        plain.addEventListener("click", () => {
          delete entry.font;
          changed();
          renderTargets();
        });
        row.append(plain);
      }
      labelled(
        row,
        "Letter height",
        keyInput(entry, "letter_height", `letter-height${suffix}`, "10"),
      );
      labelled(row, "Level", keyInput(entry, "level", `level${suffix}`, "auto"));
    } else if (kind === "pattern") {
      const pattern = document.createElement("select");
      pattern.id = `pattern${suffix}`;
      pattern.replaceChildren(
        ...(data.patterns || ["checkerboard", "stripes", "solid"]).map(
          (/** @type {string} */ n) => new Option(n, n),
        ),
      );
      pattern.value = entry.pattern;
      pattern.addEventListener("change", () => {
        entry.pattern = pattern.value;
        changed();
      });
      row.append(pattern);
      labelled(row, "Period", keyInput(entry, "period", `period${suffix}`, "1"));
      labelled(row, "Levels", keyInput(entry, "levels", `levels${suffix}`, "A/B"));
      labelled(row, "Colours", keyInput(entry, "colours", `colours${suffix}`, "red/cyan"));
    } else {
      const accept = { svg: ".svg", image: "image/*", grid: ".txt" };
      const uploadKind = /** @type {Record<string, string>} */ (UPLOADED)[kind];
      labelled(
        row,
        "File",
        uploadInput(entry, kind, uploadKind, /** @type {any} */ (accept)[kind], `${kind}${suffix}`),
      );
      if (entry[kind]) row.append(` ${String(entry[kind]).split("/").pop()} `);
      if (kind !== "image")
        row.append(
          ...pasteInput(entry, kind, kind === "svg" ? "pasted.svg" : "grid.txt", `paste${suffix}`),
        );
    }
    if (kind !== "pattern")
      labelled(row, "Background", keyInput(entry, "background", `background${suffix}`, "auto"));
    for (const [label, move] of [
      ["\u2191", -1],
      ["\u2193", 1],
      ["Remove", 0],
    ]) {
      const button = document.createElement("button");
      button.type = "button";
      button.textContent = String(label);
      button.addEventListener("click", () => moveTarget(k - 1, Number(move)));
      row.append(" ", button);
    }
    const problem = document.createElement("span");
    problem.className = "problem";
    problem.dataset.problemFor = `target-${k}`;
    row.append(problem);
    return row;
  }

  /** @param {number} index @param {number} move 0 removes */
  function moveTarget(index, move) {
    const targets = settings.targets;
    if (move === 0) {
      if (targets.length > 1) targets.splice(index, 1);
    } else {
      const other = index + move;
      if (other < 0 || other >= targets.length) return;
      [targets[index], targets[other]] = [targets[other], targets[index]];
    }
    changed();
    renderTargets();
  }

  function renderTargets() {
    if (!Array.isArray(settings.targets) || !settings.targets.length)
      settings.targets = [{ text: "hello" }];
    $("targets").replaceChildren(
      ...settings.targets.map((/** @type {Settings} */ entry, /** @type {number} */ index) =>
        targetRow(entry, index + 1),
      ),
    );
  }

  // The custom rule set: a table of pairs, checked by the server as `rules show` checks.

  /** @param {number[][]} [pairs] */
  function showPairs(pairs) {
    const shown = pairs || (data.rule_sets || {})[settings.rules] || data.rule_sets.f6;
    $("pairs").tBodies[0].replaceChildren(
      ...shown.map((/** @type {number[]} */ pair) => pairRow(pair)),
    );
  }

  /** @param {number[]} pair @returns {HTMLTableRowElement} */
  function pairRow(pair) {
    const row = document.createElement("tr");
    for (const value of pair) {
      const cell = document.createElement("td");
      const input = document.createElement("input");
      input.size = 5;
      input.value = String(value);
      cell.append(input);
      row.append(cell);
    }
    const cell = document.createElement("td");
    const remove = document.createElement("button");
    remove.type = "button";
    remove.textContent = "Remove";
    remove.addEventListener("click", () => row.remove());
    cell.append(remove);
    row.append(cell);
    return row;
  }

  async function useRules() {
    const rows = [...$("pairs").tBodies[0].rows];
    const pairs = rows.map((row) =>
      [...row.querySelectorAll("input")].map((input) => numberOrText(input.value)),
    );
    const answer = await post("/api/rules", { name: $("rules-name").value, pairs });
    clearProblems();
    if (!answer.ok) return showProblem({ message: answer.error.message, field: "custom-rules" });
    const report = answer.report;
    const model = report.naive_model;
    $("rules-report").textContent =
      `${report.name}: ${report.levels} levels; ${report.classification}.\n` +
      (model.consistent
        ? "Fits the naive model (Section 2.3)."
        : `Contradicts the naive model: ${model.contradictions[0].message}`);
    settings.rules = answer.rules;
    fillSelects();
    changed();
  }

  // Updates: one request at a time; changes made meanwhile are sent together after it.

  /** @param {boolean} [fromHistory] */
  function changed(fromHistory) {
    const now = JSON.stringify(settings);
    if (!fromHistory && past[past.length - 1] !== lastShownJson) {
      past.push(lastShownJson);
      future = [];
    }
    lastShownJson = now;
    window.history.replaceState(null, "", `#${encodeURIComponent(now)}`);
    version += 1;
    if (changedAt === null) changedAt = performance.now();
    void pump();
  }
  async function pump() {
    if (busy) return;
    busy = true;
    try {
      while (shownVersion < version) {
        const wanted = version;
        const sent = copy(settings);
        const started = changedAt === null ? performance.now() : changedAt;
        changedAt = null;
        setState("updating");
        const have = [...document.querySelectorAll("#images img")].map(
          (img) => /** @type {HTMLElement} */ (img).dataset.url,
        );
        const update = await post("/api/render", { settings: sent, have });
        if (update.ok) await show(update);
        else showProblem(update.error);
        api.last_update_ms = performance.now() - started;
        api.last_server_ms = update.ok ? update.server_ms : null;
        api.last_server_cpu_ms = update.ok ? update.server_cpu_ms : null;
        shownVersion = wanted;
        setState(update.ok ? "ready" : "error");
        for (const waiter of waiters.splice(0)) {
          if (waiter.version <= wanted) waiter.resolve();
          else waiters.push(waiter);
        }
        if (update.ok) scheduleOcr(sent, wanted);
      }
    } finally {
      busy = false;
    }
  }

  /** @param {Update} update */
  async function show(update) {
    clearProblems();
    api.error = null;
    const images = update.images || {};
    const box = $("images");
    const names = Object.keys(images);
    const present = [...box.querySelectorAll("img")].map((img) => img.id);
    if (present.join() !== names.join()) box.replaceChildren(...names.map(figure));
    const loading = [];
    const inline = update.inline || {};
    for (const name of names) {
      const img = $(name);
      if (img.dataset.url !== images[name]) {
        // A new image comes inline with the update (data-url keeps its address).
        img.dataset.url = images[name];
        img.src = inline[name] || images[name];
        loading.push(img.decode().catch(() => {}));
      }
    }
    loading.push(...showDiagrams(update.diagrams || []));
    await Promise.all(loading);
    await new Promise((resolve) => {
      requestAnimationFrame(() => resolve(null));
    });
    showAudit(update.audit);
    const size = update.size || [0, 0];
    const scale = update.shown_scale || 1;
    const shrunk = scale > 1 ? ` (shown at 1/${scale}; Play and the exports are 1:1)` : "";
    $("notes").textContent = [
      `${size[0]} x ${size[1]} px, ${update.frames} frames${shrunk}`,
      ...(update.notes || []),
    ].join("; ");
  }

  /**
   * The rule sets' diagrams: in grey the one, #diagram; in colour one a distinct rule set,
   * #diagram-1, #diagram-2, ..., each captioned by the channels that have it.
   * @param {Diagram[]} diagrams @returns {Promise<void>[]} the new images' decoding
   */
  function showDiagrams(diagrams) {
    const box = $("diagrams");
    const grey = diagrams.length === 1 && !diagrams[0].caption;
    const ids = grey ? ["diagram"] : diagrams.map((_, k) => `diagram-${k + 1}`);
    // The channels' captions say which figures there are: redrawn only when they change.
    const layout = JSON.stringify(diagrams.map((diagram) => diagram.caption));
    if (box.dataset.layout !== layout) {
      box.replaceChildren(...diagrams.map((diagram, k) => diagramFigure(ids[k], diagram.caption)));
      box.dataset.layout = layout;
    }
    const loading = [];
    for (const [k, diagram] of diagrams.entries()) {
      const img = $(ids[k]);
      if (img.getAttribute("src") !== diagram.url) {
        img.src = diagram.url;
        loading.push(img.decode().catch(() => {}));
      }
    }
    return loading;
  }

  /** @param {string} id @param {string} caption @returns {HTMLElement} */
  function diagramFigure(id, caption) {
    const img = document.createElement("img");
    img.id = id;
    img.className = "diagram";
    img.alt = caption ? `the rule set's diagram: ${caption}` : "the rule set's diagram";
    if (!caption) return img; // grey: the one diagram, as it always was
    const element = document.createElement("figure");
    const said = document.createElement("figcaption");
    said.textContent = caption;
    element.append(img, said);
    return element;
  }

  const CAPTIONS = {
    bias: "bias",
    trigger: "trigger",
    target: "target",
    preview: "predicted afterimage",
  };

  /** @param {string} name @returns {HTMLElement} */
  function figure(name) {
    const element = document.createElement("figure");
    const img = document.createElement("img");
    img.id = name;
    img.alt = name;
    const caption = document.createElement("figcaption");
    const [kind, k] = name.split("-");
    caption.textContent = `${/** @type {Record<string, string>} */ (CAPTIONS)[kind] || kind}${k ? ` ${k}` : ""}`;
    element.append(img, caption);
    return element;
  }

  /** @param {any} audit */
  function showAudit(audit) {
    api.audit = audit;
    if (!audit) return;
    const rows = audit.targets.map((/** @type {any} */ target) => {
      const verdict = target.exclusive
        ? "exclusive"
        : target.leaking.length
          ? "leaks"
          : "not-shown";
      const said = {
        exclusive: "exclusive to the afterimage",
        leaks: `LEAKS: ${target.leaking.join(", ")}`,
        "not-shown": "NOT SHOWN",
      };
      const cells = ["bias", "trigger", "afterimage"].map((name) => {
        const image = target[name];
        // In colour the strongest view's score and reading, and the view named.
        const read = image.ocr === null ? "" : ` (${JSON.stringify(image.ocr)})`;
        return `${image.score.toFixed(2)}${read}${image.view ? ` in ${image.view}` : ""}`;
      });
      const row = document.createElement("tr");
      row.className = verdict;
      for (const text of [target.target, /** @type {any} */ (said)[verdict], ...cells]) {
        const cell = document.createElement("td");
        cell.textContent = text;
        row.append(cell);
      }
      return row;
    });
    const table = document.createElement("table");
    table.className = "audit";
    const head = document.createElement("tr");
    for (const text of ["target", "verdict", "bias", "trigger", "afterimage"]) {
      const cell = document.createElement("th");
      cell.textContent = text;
      head.append(cell);
    }
    table.append(head, ...rows);
    const note = document.createElement("p");
    note.textContent = `Scores: recognisable from ${audit.threshold}; OCR ${audit.ocr}.`;
    $("audit").replaceChildren(table, note);
  }

  /** @type {number | undefined} */
  let ocrTimer;
  // OCR (tesseract) takes longer than an update: it starts once the settings rest a moment,
  // so that it never holds a core while the next change renders.
  /** @param {Settings} sent @param {number} wanted */
  function scheduleOcr(sent, wanted) {
    clearTimeout(ocrTimer);
    ocrTimer = setTimeout(() => {
      if (version === wanted) void auditWithOcr(sent, wanted);
    }, OCR_DELAY_MS);
  }

  /** @param {Settings} sent @param {number} wanted */
  async function auditWithOcr(sent, wanted) {
    const answer = await post("/api/audit", { settings: sent });
    if (answer.ok && !answer.stale && shownVersion === wanted && version === wanted)
      showAudit(answer.audit);
  }

  function clearProblems() {
    for (const slot of document.querySelectorAll("[data-problem-for]")) slot.textContent = "";
    $("error").textContent = "";
  }

  /** @param {Problem} problem */
  function showProblem(problem) {
    clearProblems();
    api.error = problem.message;
    const slot = document.querySelector(`[data-problem-for="${CSS.escape(problem.field)}"]`);
    (slot || $("error")).textContent = problem.message;
    setState("error");
  }

  /** @param {Settings} next @returns {Promise<void>} */
  function set(next) {
    settings = copy(next);
    applyToForm();
    changed();
    const wanted = version;
    return new Promise((resolve) => {
      waiters.push({ version: wanted, resolve });
    });
  }

  function undo() {
    const previous = past.pop();
    if (previous === undefined) return;
    future.push(JSON.stringify(settings));
    settings = JSON.parse(previous);
    applyToForm();
    changed(true);
  }

  function redo() {
    const next = future.pop();
    if (next === undefined) return;
    past.push(JSON.stringify(settings));
    settings = JSON.parse(next);
    applyToForm();
    changed(true);
  }

  // Play: the player page (web/player.html and web/engine.js) full screen in a frame.

  async function play() {
    const overlay = $("player-overlay");
    const frame = $("player-frame");
    overlay.hidden = false;
    const fullscreen = overlay.requestFullscreen
      ? overlay.requestFullscreen().catch(() => null)
      : null;
    const answer = await post("/api/player", { settings });
    if (!answer.ok) {
      overlay.hidden = true;
      if (document.fullscreenElement) document.exitFullscreen().catch(() => {});
      showProblem(answer.error);
      return null;
    }
    await new Promise((resolve) => {
      frame.addEventListener("load", resolve, { once: true });
      frame.src = answer.url;
    });
    await fullscreen;
    const player = frame.contentWindow.afterimage;
    api.player = player;
    while (player.state === "loading") await sleep(20);
    frame.focus();
    const run = player.state === "failed" ? null : await player.start();
    overlay.hidden = true;
    if (document.fullscreenElement) document.exitFullscreen().catch(() => {});
    if (run === null) {
      const said = frame.contentDocument.getElementById("status");
      showProblem({ message: `Play: ${said ? said.textContent : player.state}`, field: "general" });
    } else {
      offerLog(player.logDocument(), run);
    }
    return run;
  }

  /**
   * The player's log of the run (its download, as the player page offers it), listed with
   * the exports.
   * @param {any} log @param {any} run
   */
  function offerLog(log, run) {
    const link = document.createElement("a");
    link.href = URL.createObjectURL(
      new Blob([JSON.stringify(log, null, 1)], { type: "application/json" }),
    );
    link.download = "afterimage-log.json";
    link.textContent = "the play's log";
    const missed = run.log.reduce(
      (/** @type {number} */ sum, /** @type {any} */ entry) => sum + entry.missed,
      0,
    );
    const item = document.createElement("li");
    item.append(link, ` (${run.stopped ? "stopped" : "played"}; ${missed} frames missed)`);
    $("exports").prepend(item);
  }

  document.addEventListener("fullscreenchange", () => {
    if (!document.fullscreenElement && api.player && api.player.state === "playing")
      api.player.stop();
  });

  // Export: a job on the server, its stage shown until the file is offered for download.

  /** @param {string} format @returns {Promise<string>} */
  async function exportAs(format) {
    const item = document.createElement("li");
    item.textContent = `${format}: starting...`;
    $("exports").prepend(item);
    const answer = await post("/api/export", { settings, format });
    if (!answer.ok) {
      item.textContent = `${format}: ${answer.error.message}`;
      throw new Error(answer.error.message);
    }
    let job = answer.job;
    while (job.state === "running") {
      item.textContent = `${format}: ${job.stage} (${job.seconds.toFixed(1)} s)...`;
      await sleep(150);
      const response = await fetch(`/api/jobs/${job.id}`, { credentials: "same-origin" });
      job = await response.json();
    }
    if (job.state !== "done") {
      item.textContent = `${format}: ${job.error}`;
      throw new Error(job.error);
    }
    const link = document.createElement("a");
    link.href = job.download;
    link.download = job.file;
    link.textContent = job.file;
    item.replaceChildren(
      link,
      ` (${job.seconds.toFixed(1)} s)${job.notes.length ? `; ${job.notes.join("; ")}` : ""}`,
    );
    return job.file;
  }

  async function openPreset() {
    const input = $("open-preset");
    const file = input.files && input.files[0];
    if (!file) return;
    const answer = await post("/api/open", await file.text());
    input.value = "";
    if (!answer.ok) return showProblem(answer.error);
    await set(answer.settings);
  }

  // Wiring.
  $("controls").addEventListener("input", (/** @type {Event} */ event) => {
    const target = /** @type {HTMLElement} */ (event.target);
    if (
      target.closest("#targets") ||
      target.closest("#custom-rules") ||
      target.id === "open-preset"
    )
      return;
    readForm();
    changed();
  });
  $("add-target").addEventListener("click", () => {
    settings.targets.push({ text: "light" });
    changed();
    renderTargets();
  });
  $("new-seed").addEventListener("click", () => {
    $("seed").value = String(Math.floor(Math.random() * 2 ** 31));
    readForm();
    changed();
  });
  $("add-pair").addEventListener("click", () => $("pairs").tBodies[0].append(pairRow([0, 0.5, 1])));
  $("use-rules").addEventListener("click", () => void useRules());
  $("undo").addEventListener("click", undo);
  $("redo").addEventListener("click", redo);
  $("play").addEventListener("click", () => void play());
  $("open-preset").addEventListener("change", () => void openPreset());
  for (const format of ["mp4", "gif", "mov", "glb", "player", "xr", "preset"]) {
    $(`export-${format}`).addEventListener("click", () => exportAs(format).catch(() => {}));
  }
  document.addEventListener("keydown", (event) => {
    if ((event.ctrlKey || event.metaKey) && event.key.toLowerCase() === "z") {
      event.preventDefault();
      if (event.shiftKey) redo();
      else undo();
    }
  });

  applyToForm();
  changed(true);
})();
