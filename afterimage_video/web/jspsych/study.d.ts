// The globals a study folder's scripts share, for tsc --checkJs (tsconfig.study.json); not
// written into the folders. index.html loads jsPsych's and its plugins' browser builds, which
// set these on the window, then study.js (afterimageStudy, from study.py), study-tools.js
// (afterimageTools) and timeline.js. The types are those of the versions the folders vendor:
// the plugin package's locked jsPsych, and the plugin's own source.
declare const initJsPsych: typeof import("jspsych").initJsPsych;
declare const jsPsychPreload: typeof import("@jspsych/plugin-preload").default;
declare const jsPsychFullscreen: typeof import("@jspsych/plugin-fullscreen").default;
declare const jsPsychSurveyHtmlForm: typeof import("@jspsych/plugin-survey-html-form").default;
declare const jsPsychHtmlKeyboardResponse: typeof import("@jspsych/plugin-html-keyboard-response").default;
declare const jsPsychInstructions: typeof import("@jspsych/plugin-instructions").default;
declare const jsPsychAfterimage: typeof import("../../../js/plugin-afterimage/src/index.js").default;

type JsPsych = import("jspsych").JsPsych;
/** A timeline, as JsPsych.run takes it (jsPsych does not export the type by name). */
type JsPsychTimeline = Parameters<JsPsych["run"]>[0];

/** A stimulus of study.js (study.py's stimulus_files). */
interface AfterimageStimulus {
  bias: string;
  triggers: string[];
  size: [number, number];
  surround: number;
  timing: { bias_seconds: number; trigger_seconds: number[]; order: string };
  manifest: Record<string, unknown>;
}

/** A design's session in study.js (design_study.py's design_data). */
interface AfterimageDesign {
  title: string;
  question: string;
  texts: Record<string, string>;
  timing: Record<string, { bias_seconds: number; trigger_seconds: number[] }>;
  stimuli: Record<string, { rules: string; target: string }>;
  blocks: {
    name: string;
    kind: string;
    title: string;
    instructions: string;
    order: string;
    stimuli: string[];
  }[];
}

/** study.js: window.afterimageStudy (study.py's study_files). */
interface AfterimageStudy {
  title: string;
  written_by: string;
  stimuli: Record<string, AfterimageStimulus>;
  refresh_samples: number;
  design: AfterimageDesign;
}

declare const afterimageStudy: AfterimageStudy;

interface Window {
  /** The study's jsPsych, kept here for scripts and the tests (timeline.js). */
  jsPsych: JsPsych;
  afterimageStudy: AfterimageStudy;
}
