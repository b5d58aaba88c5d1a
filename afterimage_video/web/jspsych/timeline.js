// The study's timeline: edit it as any jsPsych timeline (add a consent form, a
// questionnaire, other tasks), as long as the page keeps its jsPsych at window.jsPsych.
// study.js holds the stimuli (afterimageStudy.stimuli: images, timing, surround, manifest);
// study-tools.js the building blocks used here (afterimageTools); jspsych/ the jsPsych
// files, so that the folder runs from disk or any static server without the network.
/* global afterimageStudy, afterimageTools, initJsPsych, jsPsychPreload */
"use strict";

const jsPsych = initJsPsych({
  on_finish: () =>
    afterimageTools.finish(jsPsych, "afterimage-data", "<p>Thank you. The study is complete.</p>"),
});
window.jsPsych = jsPsych;

const timeline = [
  { type: jsPsychPreload, images: afterimageTools.images() },
  afterimageTools.fullscreen(),
  afterimageTools.screen(
    "<p>Each image pair starts with a pattern of squares. Look at the centre of the green" +
      " cross and keep looking at it until the images are gone.</p>",
  ),
  // One trial a stimulus, each followed by the question (response "text"); see the plugin's
  // parameters for keys instead, or none.
  ...Object.keys(afterimageStudy.stimuli).map((name) =>
    afterimageTools.trial(name, {
      response: "text",
      question: "Did you recognise a pattern? If so, what was it?",
    }),
  ),
];

afterimageTools.start(jsPsych, timeline);
