#!/usr/bin/env node
// Runs the Khronos glTF validator (npm gltf-validator) on one .gltf/.glb file.
// Prints one JSON line {"file", "errors", "warnings", "infos", "messages": [...]}
// and exits 0 when the file has no error, 1 when it has errors, 2 on usage or I/O.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
  console.error('usage: gltf_validate.js FILE.gltf|FILE.glb');
  process.exit(2);
}
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.error(`${file}: ${e.message}`);
  process.exit(2);
}
validator.validateBytes(bytes, {
  uri: path.basename(file),
  maxIssues: 200,
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    const resolved = path.resolve(path.dirname(file), decodeURIComponent(uri));
    fs.readFile(resolved, (err, data) => err ? reject(err.toString()) : resolve(new Uint8Array(data)));
  }),
}).then((report) => {
  const issues = report.issues;
  const messages = issues.messages.map((m) => ({code: m.code, severity: m.severity, pointer: m.pointer, message: m.message}));
  console.log(JSON.stringify({file, errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos, messages}));
  process.exit(issues.numErrors > 0 ? 1 : 0);
}, (error) => {
  console.error(`${file}: validator failed: ${error}`);
  process.exit(2);
});
