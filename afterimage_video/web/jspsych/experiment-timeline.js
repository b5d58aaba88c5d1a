// The study's timeline: a design's session (by default the paper's, Section 3.2) as a
// jsPsych timeline. Edit it as any jsPsych timeline, as long as the page keeps its jsPsych at
// window.jsPsych. study.js holds the stimuli and the design (afterimageStudy.design: texts,
// timing per condition, blocks); study-tools.js the building blocks (afterimageTools).
//
// The participant ID and the condition come from the address (?participant=P07&condition=
// afterimage; Prolific's PROLIFIC_PID counts as the ID); where either is missing, the first
// screen asks for them. Then the design's blocks in turn:
//   familiarisation  each stimulus shown until the participant is used to it (R: again);
//   trials           each stimulus shown, then the question: a free answer, or "Unsure: show
//                    it again", which shows it again (each showing is a row of the data,
//                    repeat: true on all but the last); in the design's order or, for order
//                    "random", in one seeded by the participant ID and the block's name, as
//                    the experiment page orders them (the same ID, the same order);
//   break            a screen that waits.
// Under normal viewing the design's "normal" timing applies, the trigger image(s) first.
// Every showing is a row with trial_type "afterimage", block, stimulus, trial, rules,
// target, the plugin's data (response: the answer), and the participant and condition;
// `afterimage-video experiment analyse` reads the data as jsPsych saves it (CSV or JSON).
/* global afterimageStudy, afterimageTools, initJsPsych, jsPsychAfterimage, jsPsychPreload,
   jsPsychSurveyHtmlForm */
"use strict";

const design = afterimageStudy.design;
const CONDITIONS = ["afterimage", "normal"];
const REPEAT_LABEL = "Unsure: show it again";

// From the address: ?participant=P07&condition=afterimage (PROLIFIC_PID counts as the ID).
const address = new URLSearchParams(window.location.search);
const given = (/** @type {string} */ name) => (address.get(name) || "").trim();
const session = {
  participant: given("participant") || given("PROLIFIC_PID"),
  condition: given("condition"),
};

const jsPsych = initJsPsych({
  on_finish: () => {
    const safe = (/** @type {string} */ text) => text.replace(/[^\w.-]+/g, "_");
    const name = `afterimage-results-${safe(session.participant)}-${session.condition}`;
    const html = "<p>The session is complete.</p>";
    return afterimageTools.finish(jsPsych, name, html);
  },
});
window.jsPsych = jsPsych;

const sessionKnown = () => session.participant !== "" && CONDITIONS.includes(session.condition);
if (sessionKnown()) jsPsych.data.addProperties({ ...session });

const setup = {
  timeline: [
    {
      type: jsPsychSurveyHtmlForm,
      preamble: `<h1>${afterimageTools.escaped(design.title)}</h1>`,
      html:
        '<p><label>Participant ID <input name="participant" id="afterimage-participant"' +
        ` required value="${afterimageTools.escaped(session.participant)}"></label></p>` +
        '<p><label>Condition <select name="condition">' +
        '<option value="afterimage">afterimage viewing</option>' +
        '<option value="normal">normal viewing</option></select></label></p>',
      button_label: "Start the session (Enter)",
      autofocus: "afterimage-participant",
      data: { screen: true },
      on_finish: (/** @type {{ response: { participant: string, condition: string } }} */ data) => {
        session.participant = data.response.participant.trim();
        session.condition = data.response.condition;
        jsPsych.data.addProperties({ ...session });
      },
    },
  ],
  conditional_function: () => !sessionKnown(),
};

/** The paragraphs of a design's text, as HTML. */
function paragraphs(/** @type {string} */ title, /** @type {string} */ text) {
  const parts = String(text || "")
    .split(/\n\s*\n/)
    .filter((part) => part.trim())
    .map((part) => `<p>${afterimageTools.escaped(part.trim())}</p>`);
  return (title ? `<h1>${afterimageTools.escaped(title)}</h1>` : "") + parts.join("");
}

/** One showing of `name` (or of the name a function gives) under the session's condition. */
function showing(/** @type {string | (() => string)} */ name, /** @type {object} */ parameters) {
  const timing = () => design.timing[session.condition];
  return afterimageTools.trial(name, {
    order: () => session.condition,
    bias_seconds: () => timing().bias_seconds,
    trigger_seconds: () => timing().trigger_seconds,
    ...parameters,
  });
}

/** @param {{ name: string, stimuli: string[] }} block */
function familiarisation(block) {
  return block.stimuli.map((name) => ({
    timeline: [
      showing(name, { data: { block: block.name } }),
      afterimageTools.screen(paragraphs("", design.texts.used_to_it), { again: "Show it again" }),
    ],
    loop_function: (/** @type {{ values: () => { again?: boolean }[] }} */ data) =>
      data.values().some((row) => row.again === true),
  }));
}

/** @param {{ name: string, order: string, stimuli: string[] }} block */
function trials(block) {
  /** @type {string[]} */
  let order = [...block.stimuli];
  return {
    timeline: [
      {
        timeline: [
          showing(() => jsPsych.evaluateTimelineVariable("stimulus"), {
            response: "text",
            question: afterimageTools.escaped(design.question),
            repeat_label: REPEAT_LABEL,
            data: { block: block.name },
            on_finish: (/** @type {Record<string, unknown>} */ data) => {
              const name = /** @type {string} */ (data.stimulus);
              const stimulus = design.stimuli[name];
              data.trial = order.indexOf(name) + 1;
              data.rules = stimulus.rules;
              data.target = stimulus.target;
            },
          }),
        ],
        loop_function: (/** @type {{ values: () => { repeat?: boolean }[] }} */ data) =>
          data.values().some((row) => row.repeat === true),
      },
    ],
    timeline_variables: block.stimuli.map((name) => ({ stimulus: name })),
    sample: {
      type: /** @type {const} */ ("custom"),
      fn: (/** @type {number[]} */ indices) => {
        order =
          block.order === "random"
            ? jsPsychAfterimage.seededShuffle(block.stimuli, `${session.participant}\n${block.name}`)
            : [...block.stimuli];
        return order.map((name) => indices[block.stimuli.indexOf(name)]);
      },
    },
  };
}

/** @type {JsPsychTimeline} */
const timeline = [
  setup,
  { type: jsPsychPreload, images: afterimageTools.images() },
  afterimageTools.fullscreen(),
];
for (const block of design.blocks) {
  if (block.kind === "break" || block.instructions) {
    timeline.push(
      afterimageTools.screen(paragraphs(block.title, block.instructions), {
        data: { block: block.name },
      }),
    );
  }
  if (block.kind === "familiarisation") timeline.push(...familiarisation(block));
  else if (block.kind === "trials") timeline.push(trials(block));
}

afterimageTools.start(jsPsych, timeline);
