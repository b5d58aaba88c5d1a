// ESLint on the browser pages' JavaScript (afterimage_video/web/*.js), the jsPsych plugin
// (js/plugin-afterimage) and the study folders' scripts, and their Node tests;
// `make test` runs it (CONTRIBUTING.md). ESLint's recommended rules, the rules of its own
// that catch bugs the recommended set lets through, and typescript-eslint's rules that
// need the types (tsc reads them from the JSDoc, tsconfig.json): promises nobody waits
// on, objects printed as "[object Object]".
import { dirname } from "node:path";
import { fileURLToPath } from "node:url";

import js from "@eslint/js";
import globals from "globals";
import tseslint from "typescript-eslint";

const HERE = dirname(fileURLToPath(import.meta.url)); // import.meta.dirname: Node 20.11

// Window properties a forgotten declaration or parameter silently refers to instead.
const CONFUSING_GLOBALS = [
  "blur", "close", "closed", "event", "external", "find", "focus", "frames", "history",
  "length", "name", "open", "opener", "origin", "parent", "print", "screen", "scroll",
  "self", "status", "stop", "top",
];

const BUGS = {
  "array-callback-return": "error",
  "default-param-last": "error",
  eqeqeq: ["error", "always"],
  "no-constructor-return": "error",
  "no-eval": "error",
  "no-implied-eval": "error",
  "no-loop-func": "error",
  "no-new-func": "error",
  "no-new-wrappers": "error",
  "no-promise-executor-return": "error",
  "no-return-assign": "error",
  "no-self-compare": "error",
  "no-sequences": "error",
  "no-shadow": ["error", { builtinGlobals: false }],
  "no-template-curly-in-string": "error",
  "no-throw-literal": "error",
  "no-unmodified-loop-condition": "error",
  "no-unreachable-loop": "error",
  "no-unused-expressions": "error",
  "no-unused-vars": ["error", { args: "all", argsIgnorePattern: "^_", caughtErrors: "none" }],
  "no-use-before-define": ["error", { functions: false, classes: true, variables: true }],
  "no-var": "error",
  "prefer-const": "error",
  radix: "error",
};

const TYPED = {
  "@typescript-eslint/await-thenable": "error",
  "@typescript-eslint/no-base-to-string": "error",
  "@typescript-eslint/no-floating-promises": "error",
  "@typescript-eslint/no-misused-promises": "error",
  "@typescript-eslint/only-throw-error": "error",
  "@typescript-eslint/prefer-promise-reject-errors": "error",
  "@typescript-eslint/restrict-plus-operands": "error",
};

export default [
  // Only what is named here is linted (the virtualenvs hold other projects' JavaScript).
  {
    ignores: [
      "**/node_modules/", ".venv*/", ".tools/", "build/", "videos/",
      // jsPsych's own builds and the plugin's, as vendored (js/plugin-afterimage/build.mjs).
      "afterimage_video/web/jspsych/vendor/", "js/plugin-afterimage/dist/",
      // three.js as built for the xr page (tools/vendor-three): npm code, not ours to lint.
      "afterimage_video/web/vendor/",
    ],
  },
  js.configs.recommended,
  {
    files: ["afterimage_video/web/*.js"],
    plugins: { "@typescript-eslint": tseslint.plugin },
    languageOptions: {
      ecmaVersion: 2022,
      // Classic scripts, inlined into the pages; frameplan.js, engine.js and calibrate.js
      // also load under Node as CommonJS modules (module.exports) for the tests.
      sourceType: "script",
      globals: { ...globals.browser, module: "readonly", require: "readonly" },
      parser: tseslint.parser,
      parserOptions: { project: "./tsconfig.json", tsconfigRootDir: HERE },
    },
    rules: {
      ...BUGS,
      ...TYPED,
      strict: ["error", "global"],
      "no-restricted-globals": ["error", ...CONFUSING_GLOBALS],
    },
  },
  {
    // The jsPsych plugin: ES modules for the browser, bundled by esbuild.
    files: ["js/plugin-afterimage/src/*.js"],
    plugins: { "@typescript-eslint": tseslint.plugin },
    languageOptions: {
      ecmaVersion: 2022,
      sourceType: "module",
      globals: globals.browser,
      parser: tseslint.parser,
      parserOptions: { project: "./js/plugin-afterimage/tsconfig.json", tsconfigRootDir: HERE },
    },
    rules: { ...BUGS, ...TYPED, "no-restricted-globals": ["error", ...CONFUSING_GLOBALS] },
  },
  {
    // A study folder's scripts (web/jspsych/): classic scripts after jsPsych's, whose
    // globals they use (study.d.ts); timeline.js is the researcher's to edit. Typed as the
    // pages' are, by the two programs a folder can be (tsconfig.study*.json).
    files: ["afterimage_video/web/jspsych/*.js"],
    plugins: { "@typescript-eslint": tseslint.plugin },
    languageOptions: {
      ecmaVersion: 2022,
      sourceType: "script",
      globals: globals.browser,
      parser: tseslint.parser,
      parserOptions: {
        project: [
          "./tsconfig.study.json",
          "./tsconfig.study-experiment.json",
        ],
        tsconfigRootDir: HERE,
      },
    },
    rules: {
      ...BUGS,
      ...TYPED,
      strict: ["error", "global"],
      "no-restricted-globals": ["error", ...CONFUSING_GLOBALS],
    },
  },
  {
    files: [
      "tests/web/*.mjs",
      "eslint.config.mjs",
      "js/plugin-afterimage/build.mjs",
      "js/plugin-afterimage/test/*.mjs",
    ],
    languageOptions: { ecmaVersion: 2022, sourceType: "module", globals: globals.node },
    rules: BUGS,
  },
  // Test scripts that run in Chromium, not Node (tests/web/test_scene_in_three.py, the
  // xr page's test clock).
  {
    files: ["tests/web/*.browser.mjs", "tests/web/*.browser.js"],
    languageOptions: { globals: globals.browser },
    rules: BUGS,
  },
  { files: ["tests/web/*.browser.js"], languageOptions: { sourceType: "script" } },
];
