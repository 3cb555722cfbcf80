// Validates a .glb with Khronos' glTF-Validator (npm package gltf-validator) and prints its issue counts and
// messages as one JSON line. Usage: node validate.js <node_modules dir> <file.glb>
const path = require('path');
const fs = require('fs');
const validator = require(path.join(process.argv[2], 'gltf-validator'));
const file = process.argv[3];
validator
  .validateBytes(new Uint8Array(fs.readFileSync(file)), {maxIssues: 100})
  .then((report) => {
    const messages = report.issues.messages.map((m) => `${m.severity} ${m.code} ${m.pointer || ''}: ${m.message}`);
    console.log(JSON.stringify({
      numErrors: report.issues.numErrors,
      numWarnings: report.issues.numWarnings,
      numInfos: report.issues.numInfos,
      validatorVersion: report.validatorVersion,
      messages,
    }));
  })
  .catch((e) => {
    console.error('validator failed: ' + e);
    process.exit(1);
  });
