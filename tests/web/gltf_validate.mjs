// The Khronos glTF Validator (npm gltf-validator, locked in package-lock.json) on each file
// named: prints one JSON report a line, {file, numErrors, numWarnings, numInfos, numHints,
// messages: [{code, severity, message, pointer}]}. tests/output/test_scene_validator.py
// runs it.
import { readFile } from "node:fs/promises";

import validator from "gltf-validator";

for (const file of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, { maxIssues: 0, writeTimestamp: false });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  console.log(JSON.stringify({ file, numErrors, numWarnings, numInfos, numHints, messages }));
}
