// The plugin's builds, by esbuild, into dist/:
//   index.js             an ES module (import jsPsychAfterimage from "@jspsych-contrib/...")
//   index.cjs            CommonJS (require)
//   index.browser.js     a classic script: the global jsPsychAfterimage, on jsPsychModule
//   index.browser.min.js the same, minified: what a <script> tag loads
// Each bundles afterimage-video's engine (afterimage_video/web/engine.js, frameplan.js) as it
// is in this repository: one engine for the pages and the plugin, never a copy to keep in
// step. jspsych itself is left out: the modules import it, the browser builds take it from
// the global that jsPsych's own browser build defines (jsPsychModule).
//
// node build.mjs --vendor        also copies what a study folder needs into the Python
//                                package (afterimage_video/web/jspsych/vendor/): this build,
//                                and jsPsych and the plugins the written studies use, from
//                                node_modules at the versions package-lock.json pins.
// node build.mjs --check-vendor  builds, and fails naming every vendored file that is not
//                                what --vendor would write (the tests run it).
import { readFileSync, writeFileSync, mkdirSync, existsSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

import * as esbuild from "esbuild";

const HERE = dirname(fileURLToPath(import.meta.url));
const PACKAGE = JSON.parse(readFileSync(join(HERE, "package.json"), "utf8"));
const VENDOR = join(HERE, "..", "..", "afterimage_video", "web", "jspsych", "vendor");
const BANNER =
  `/*! ${PACKAGE.name} ${PACKAGE.version} | MIT | the afterimage engine of afterimage-video` +
  " (web/engine.js) inside */";

// package.json's version only, not the whole file, goes into the build.
const versionOnly = {
  name: "version-only",
  setup(build) {
    build.onLoad({ filter: /[\\/]package\.json$/ }, () => ({
      contents: `export default ${JSON.stringify({ version: PACKAGE.version })};`,
      loader: "js",
    }));
  },
};

// import { ParameterType } from "jspsych" -> jsPsychModule.ParameterType in a classic script.
const jspsychGlobal = {
  name: "jspsych-global",
  setup(build) {
    build.onResolve({ filter: /^jspsych$/ }, () => ({ path: "jspsych", namespace: "global" }));
    build.onLoad({ filter: /.*/, namespace: "global" }, () => ({
      contents: "module.exports = jsPsychModule;",
      loader: "js",
    }));
  },
};

const COMMON = {
  entryPoints: [join(HERE, "src", "index.js")],
  bundle: true,
  write: false,
  target: "es2022",
  banner: { js: BANNER },
  legalComments: "none",
  charset: "utf8",
  logLevel: "warning",
};

async function builds() {
  const module = { ...COMMON, external: ["jspsych"], plugins: [versionOnly] };
  const browser = {
    ...COMMON,
    format: "iife",
    globalName: "jsPsychAfterimage",
    // The global is the plugin class itself, as every jsPsych plugin's is.
    footer: { js: "jsPsychAfterimage = jsPsychAfterimage.default;" },
    plugins: [versionOnly, jspsychGlobal],
  };
  const outputs = {
    "index.js": { ...module, format: "esm" },
    "index.cjs": { ...module, format: "cjs" },
    "index.browser.js": browser,
    "index.browser.min.js": { ...browser, minify: true },
  };
  const built = {};
  for (const [name, options] of Object.entries(outputs)) {
    const result = await esbuild.build(options);
    built[name] = result.outputFiles[0].text;
  }
  return built;
}

// What a study folder gets: minified browser builds, without their source-map comments (a
// browser's developer tools would fetch the maps from the network).
const JSPSYCH_PLUGINS = [
  "fullscreen",
  "html-keyboard-response",
  "instructions",
  "preload",
  "survey-html-form",
];

function withoutSourceMap(text) {
  return text.replace(/\n?\/\/# sourceMappingURL=\S+\s*$/, "\n");
}

// jspsych.css embeds Open Sans in every subset and weight as data URIs (470 KB of its
// 476): without them the page falls back to the CSS's own next choices (Arial, sans-serif).
function withoutFonts(css) {
  return css
    .replace(/\/\*![^]*?\*\/\s*/g, "")
    .replace(/\/\* open-sans-[\w-]+\s*\*\/\s*@font-face\s*\{[^}]*\}\s*/g, "");
}

function installed(name) {
  return JSON.parse(readFileSync(join(HERE, "node_modules", name, "package.json"), "utf8")).version;
}

function vendored(built) {
  const read = (path) => readFileSync(join(HERE, "node_modules", path), "utf8");
  const files = {
    "jspsych.js": withoutSourceMap(read("jspsych/dist/index.browser.min.js")),
    "jspsych.css": withoutFonts(read("jspsych/css/jspsych.css")),
    "plugin-afterimage.js": built["index.browser.min.js"],
  };
  const versions = { jspsych: installed("jspsych"), [PACKAGE.name]: PACKAGE.version };
  for (const plugin of JSPSYCH_PLUGINS) {
    const name = `@jspsych/plugin-${plugin}`;
    files[`plugin-${plugin}.js`] = withoutSourceMap(read(`${name}/dist/index.browser.min.js`));
    versions[name] = installed(name);
  }
  files["versions.json"] = JSON.stringify(versions, null, 2) + "\n";
  return files;
}

async function main() {
  const built = await builds();
  mkdirSync(join(HERE, "dist"), { recursive: true });
  for (const [name, text] of Object.entries(built)) writeFileSync(join(HERE, "dist", name), text);
  const mode = process.argv[2];
  if (mode === "--vendor") {
    for (const [name, text] of Object.entries(vendored(built))) writeFileSync(join(VENDOR, name), text);
  } else if (mode === "--check-vendor") {
    const stale = Object.entries(vendored(built))
      .filter(([name, text]) => !existsSync(join(VENDOR, name)) || readFileSync(join(VENDOR, name), "utf8") !== text)
      .map(([name]) => name);
    if (stale.length) {
      console.error(`not as built from package-lock.json's versions: ${stale.join(", ")}; run npm run vendor`);
      process.exit(1);
    }
  } else if (mode !== undefined) {
    console.error(`unknown option ${mode}; give --vendor, --check-vendor or nothing`);
    process.exit(2);
  }
}

await main();
