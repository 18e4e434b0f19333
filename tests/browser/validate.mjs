// The Khronos glTF validator (npm gltf-validator) on one .glb: prints its issues as JSON,
// exits 1 when it finds an error.  Usage: node validate.mjs FILE.glb
import { readFileSync } from 'node:fs';
import validator from 'gltf-validator';

const file = process.argv[2];
const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 200 });
const issues = report.issues;
console.log(JSON.stringify({
  file,
  errors: issues.numErrors,
  warnings: issues.numWarnings,
  infos: issues.numInfos,
  messages: issues.messages.filter((m) => m.severity <= 1).slice(0, 40),
  info: report.info,
}, null, 1));
process.exit(issues.numErrors > 0 ? 1 : 0);
