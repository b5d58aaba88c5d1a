// The globals the page scripts share, for tsc --checkJs (tsconfig.json); not shipped: the
// pages inline the .js files. frameplan.js, engine.js and calibrate.js put their objects
// on the window.
interface Window {
  AfterimageFramePlan: typeof import("./frameplan.js");
  AfterimageEngine: typeof import("./engine.js");
  AfterimageCalibrate: typeof import("./calibrate.js");
  /** three.js, as the xr page inlines it (vendor/three.min.js, built by tools/vendor-three). */
  THREE: typeof import("three");
  /** A page's state and controls, for scripts and the tests (see each page's header). */
  afterimage: object | undefined;
}
