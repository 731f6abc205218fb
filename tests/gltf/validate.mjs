// Validates glTF files with the Khronos glTF validator (npm gltf-validator).
//   node validate.mjs FILE...   → one JSON line: [{file, numErrors, numWarnings, numInfos, messages}]
// The validator module is found through NODE_PATH (scripts/test.sh installs it
// into build/node/node_modules).
import { createRequire } from 'module';
import { readFile } from 'fs/promises';
import path from 'path';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

const out = [];
for (const file of process.argv.slice(2)) {
  const data = await readFile(file);
  const report = await validator.validateBytes(new Uint8Array(data), {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      readFile(path.join(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const i = report.issues;
  out.push({
    file, numErrors: i.numErrors, numWarnings: i.numWarnings, numInfos: i.numInfos, numHints: i.numHints,
    messages: i.messages.filter((m) => m.severity <= 1)
      .map((m) => ({ code: m.code, severity: m.severity, message: m.message, pointer: m.pointer })),
  });
}
process.stdout.write(JSON.stringify(out) + '\n');
