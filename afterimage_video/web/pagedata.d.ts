// What each page's Python writer puts in its afterimage-data element, as the page scripts
// read it (engine.readData): web/player.py, web/experiment.py and web/calibration.py. For
// tsc --checkJs (tsconfig.json); not shipped.

/** One image on screen for `seconds`: a name of the page's images (segments_data). */
interface ShownSegment {
  image: string;
  seconds: number;
}

/** player.py's player_data. */
interface PlayerData {
  title: string;
  width: number;
  height: number;
  surround: string; // a CSS colour, #rrggbb
  images: Record<string, string>; // name -> PNG data URI
  segments: ShownSegment[];
}

/** xr.py's xr_data: the player's, and where the quads stand (output/scene/geometry.py). */
interface XrData extends PlayerData {
  xr: {
    distance_m: number;
    quad_m: [number, number]; // width, height
    degrees: [number, number];
    size: [number, number]; // px
    viewing: string; // DPI@CM
  };
}

type Condition = "afterimage" | "normal";

/** experiment.py's experiment_data. */
interface ExperimentData {
  title: string;
  question: string;
  texts: { used_to_it: string; stopped: string; end: string };
  width: number;
  height: number;
  surround: string;
  columns: string[]; // of the results' CSV (analysis.py COLUMNS)
  images: Record<string, string>;
  stimuli: Record<string, ExperimentStimulus>;
  blocks: ExperimentBlock[];
}

interface ExperimentStimulus {
  rules: string;
  target: string;
  preset: string;
  segments: Record<Condition, ShownSegment[]>;
}

interface ExperimentBlock {
  name: string;
  kind: "familiarisation" | "trials" | "break";
  title: string;
  instructions: string;
  order: "fixed" | "random";
  stimuli: string[];
}

/** calibration.py's calibration_data. */
interface CalibrationData {
  title: string;
  rules: {
    tunes: string;
    pairs: import("./calibrate.js").Triple[];
    form: import("./calibrate.js").FormRow[];
  };
  parameters: CalibrationParameter[];
  /** calibrate --channels: the primaries tuned in turn, and the grey the others hold. */
  channels?: import("./calibrate.js").Channels;
  crosshair: {
    edge: import("./calibrate.js").RGB;
    hairline: import("./calibrate.js").RGB;
    codes: string; // packed: zlib, base64
  };
  size: [number, number];
  square: number;
  blur: number;
  surround: string;
  seed: number;
  timing: { bias_seconds: number; trigger_seconds: number; rest_seconds: number };
  viewing: { dpi: number; distance_cm: number };
  step: number;
  tolerance: number;
  max_trials: number;
}

/** One parameter of the construction tuned, with its trial maps (parameter_document). */
interface CalibrationParameter {
  name: string;
  what: string;
  which: string;
  level: number;
  tuned: number;
  other: number;
  start: number;
  paper: number;
  low: number;
  high: number;
  maps: { bias: string; trigger: string }; // packed: zlib, base64
  channel?: number; // calibrate --channels: the primary (0 red, 1 green, 2 blue) it tunes
}
