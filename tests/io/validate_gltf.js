// Validates a .glb or .gltf file with the Khronos glTF-Validator (the npm package gltf-validator,
// its validateBytes call) and prints the report: one line of counts, then one line per message.
//
//   node validate_gltf.js VALIDATOR_DIR FILE [--ignore CODE]...
//
// VALIDATOR_DIR is the installed package (node_modules/gltf-validator). Exit 0 when the report has
// no error and no warning other than the ignored codes, 1 otherwise, 2 when the package or the file
// cannot be read.
'use strict';
const fs = require('fs');
const path = require('path');

const args = process.argv.slice(2);
const ignored = new Set();
for (let i = args.indexOf('--ignore'); i >= 0; i = args.indexOf('--ignore')) ignored.add(args.splice(i, 2)[1]);
if (args.length !== 2) {
  console.error('usage: node validate_gltf.js VALIDATOR_DIR FILE [--ignore CODE]...');
  process.exit(2);
}
const [validatorDir, file] = args;

let validator, bytes;
try {
  validator = require(path.resolve(validatorDir));
} catch (e) {
  console.error(`validate_gltf: cannot load gltf-validator from ${validatorDir}: ${e.message}`);
  process.exit(2);
}
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.error(`validate_gltf: cannot read ${file}: ${e.message}`);
  process.exit(2);
}

const severities = ['error', 'warning', 'info', 'hint'];
validator
  .validateBytes(bytes, {uri: path.basename(file), maxIssues: 0, externalResourceFunction: () => Promise.reject()})
  .then((report) => {
    const issues = report.issues;
    console.log(`${report.validatorVersion}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
                `${issues.numInfos} infos, ${issues.numHints} hints`);
    let failing = 0;
    for (const m of issues.messages) {
      const serious = m.severity <= 1, excused = serious && ignored.has(m.code);
      if (serious && !excused) ++failing;
      console.log(`${severities[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}${excused ? ' (ignored)' : ''}`);
    }
    process.exit(failing > 0 ? 1 : 0);
  })
  .catch((e) => {
    console.error(`validate_gltf: ${e}`);
    process.exit(2);
  });
