// The plugin as jsPsych sees it: a class with a static info of name, version, parameters
// and data, as every jsPsych 8 plugin has, whose parameters and data are the ones the
// README documents, and whose citation is the paper of CITATION.cff.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";

// jsPsych's module sets window.jsPsych when it loads: a bare stand-in window will do here.
globalThis.window ??= globalThis;
const { ParameterType } = await import("jspsych");
const { default: AfterimagePlugin } = await import("../src/index.js");

const read = (name) => readFileSync(new URL(`../${name}`, import.meta.url), "utf8");
const { info } = AfterimagePlugin;

const PARAMETERS = [
  "bias", "triggers", "bias_seconds", "trigger_seconds", "order", "surround",
  "require_one_to_one", "response", "choices", "prompt", "question", "button_label",
  "repeat_label", "skip_label", "refresh_samples", "manifest",
];
const DATA = [
  "onsets", "refresh", "dpr", "one_to_one", "fit_problems", "window", "fullscreen",
  "missed_frames", "response", "rt", "repeat", "refused", "order", "surround", "manifest",
];

test("info: the name, the package's version, the parameters and the data", () => {
  assert.equal(info.name, "afterimage");
  assert.equal(info.version, JSON.parse(read("package.json")).version);
  assert.deepEqual(Object.keys(info.parameters), PARAMETERS);
  assert.deepEqual(Object.keys(info.data), DATA);
  assert.equal(info.parameters.bias.type, ParameterType.IMAGE);
  assert.equal(info.parameters.triggers.array, true);
  assert.equal(info.parameters.bias.default, undefined); // jsPsych then requires it
  assert.equal(info.parameters.require_one_to_one.default, true);
  assert.deepEqual(info.parameters.order.options, ["afterimage", "normal"]);
  assert.deepEqual(info.parameters.response.options, ["none", "keys", "text"]);
  assert.deepEqual(Object.keys(info.data.onsets.nested), ["image", "onset_ms", "frame", "planned_frame", "frames", "missed", "skipped"]);
  assert.deepEqual(Object.keys(info.data.refresh.nested), ["period_ms", "rate_hz", "samples"]);
  assert.equal(typeof AfterimagePlugin.prototype.trial, "function");
});

test("the docs' tables name every parameter and every data field", () => {
  // The package's own page, and afterimage-video's docs/jspsych.md.
  for (const page of ["docs/afterimage.md", "../../docs/jspsych.md"]) {
    const docs = read(page);
    for (const name of [...PARAMETERS, ...DATA]) {
      assert.match(docs, new RegExp(`^\\| ${name} \\|`, "m"), `${page}: ${name}`);
    }
  }
});

test("the citation is the paper's, as CITATION.cff has it", () => {
  const cff = read("CITATION.cff");
  for (const citation of Object.values(info.citations)) {
    assert.match(citation, /10\.3390\/bdcc6030097/);
    assert.match(citation, /Computational Techniques Enabling the Perception of Virtual Images Exclusive to the Retinal Afterimage/);
  }
  assert.match(cff, /10\.3390\/bdcc6030097/);
  assert.match(cff, /Computational Techniques Enabling the Perception of Virtual Images Exclusive to the Retinal Afterimage/);
});

test("the seeded order is the experiment page's: the same text, the same order", () => {
  const once = AfterimagePlugin.seededShuffle(["light", "hello", "red", "low"], "P07\nexperiment");
  const again = AfterimagePlugin.seededShuffle(["light", "hello", "red", "low"], "P07\nexperiment");
  assert.deepEqual(once, again);
  assert.deepEqual([...once].sort(), ["hello", "light", "low", "red"]);
});

/** A trial as jsPsych hands it to the plugin: every parameter, defaults filled in. */
function withDefaults(given) {
  const defaults = Object.fromEntries(
    Object.entries(info.parameters).map(([name, { default: value }]) => [name, value]),
  );
  return { ...defaults, ...given };
}

const SIMULATING = {
  pluginAPI: {
    getValidKey: (choices) => (Array.isArray(choices) ? choices[0] : "a"),
    mergeSimulationData: (data, options) => ({ ...data, ...(options.data || {}) }),
    compareKeys: (a, b) => a === b,
  },
  randomization: { sampleExGaussian: () => 1234 },
};

test("jsPsych's data-only simulation: the planned showing at 60 Hz and a response", async () => {
  const plugin = new AfterimagePlugin(SIMULATING);
  let loaded = 0;
  const trial = withDefaults({
    bias: "b.png",
    triggers: ["t1.png", "t2.png"],
    order: "normal",
    response: "keys",
    choices: ["f", "j"],
    manifest: { seed: 1 },
  });
  const data = await plugin.simulate(trial, "data-only", { data: { fullscreen: false } }, () => {
    loaded += 1;
  });
  assert.equal(loaded, 1);
  // The paper's several-trigger timing, triggers first: 1.5 s, 5 s, then 30 s of bias.
  assert.deepEqual(
    data.onsets.map((o) => [o.image, o.frame, o.planned_frame, o.frames, o.missed]),
    [
      ["trigger-1", 0, 0, 90, 0],
      ["trigger-2", 90, 90, 300, 0],
      ["bias", 390, 390, 1800, 0],
    ],
  );
  assert.deepEqual(Object.keys(data), DATA);
  assert.equal(data.response, "f");
  assert.equal(data.rt, 1234);
  assert.equal(data.fullscreen, false); // simulation_options.data has the last word
  assert.deepEqual(data.manifest, { seed: 1 });
  const none = await plugin.simulate(withDefaults({ bias: "b", triggers: ["t"] }), "data-only", {}, () => {});
  assert.deepEqual([none.response, none.rt], [null, null]);
});
