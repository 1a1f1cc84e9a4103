// Runs the Khronos glTF Validator on each file given and prints one JSON line per file:
// {"file", "errors", "warnings", "infos", "hints", "messages"}. Exit 0 when every file was read and
// validated (the caller judges the counts), 2 when one could not be read.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';

const validator = createRequire(import.meta.url)('gltf-validator');
let status = 0;
for (const file of process.argv.slice(2)) {
  try {
    const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
      uri: file, maxIssues: 0, writeTimestamp: false,
    });
    const i = report.issues;
    console.log(JSON.stringify({
      file, errors: i.numErrors, warnings: i.numWarnings, infos: i.numInfos, hints: i.numHints,
      messages: i.messages.map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`),
    }));
  } catch (e) {
    console.error(`${file}: ${e.message ?? e}`);
    status = 2;
  }
}
process.exit(status);
