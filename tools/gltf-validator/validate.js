#!/usr/bin/env node
// tools/gltf-validator/validate.js: checks .glb/.gltf files with the Khronos
// glTF-Validator (npm package gltf-validator, pinned in package-lock.json;
// install with `npm ci` here, which `make deps` does).
//
//   node tools/gltf-validator/validate.js [--warnings-as-errors] [--json] <file.glb>...
//
// Prints one line per file with the report's counts, then each issue
// (severity, code, JSON pointer, message); --json prints the whole report.
// Exits 1 when any file has an error (or, with --warnings-as-errors, a
// warning) or cannot be read, 2 on a usage error.
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('validate.js: the npm package gltf-validator is not installed; ' +
                'run `npm ci` in ' + __dirname + ' (or `make deps`)');
  process.exit(1);
}

const severities = ['error', 'warning', 'info', 'hint'];
let warningsAsErrors = false;
let printJson = false;
const files = [];
for (const a of process.argv.slice(2)) {
  if (a === '--warnings-as-errors') warningsAsErrors = true;
  else if (a === '--json') printJson = true;
  else if (a.startsWith('--')) {
    console.error('validate.js: unknown option ' + a);
    process.exit(2);
  } else files.push(a);
}
if (files.length === 0) {
  console.error('Usage: node validate.js [--warnings-as-errors] [--json] <file.glb>...\n' +
                'e.g.: node tools/gltf-validator/validate.js out/utt1.glb');
  process.exit(2);
}

async function validateFile(file) {
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(file));
  } catch (e) {
    console.error('validate.js: cannot read ' + file + ': ' + e.message);
    return false;
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // report every issue
    // A .glb from lipkit is self-contained; any external reference is a bug.
    externalResourceFunction: (uri) =>
      Promise.reject(new Error('external resource ' + uri)),
  });
  const is = report.issues;
  console.log(`${file}: ${is.numErrors} errors, ${is.numWarnings} warnings, ` +
              `${is.numInfos} infos, ${is.numHints} hints`);
  for (const m of is.messages) {
    console.log(`  ${severities[m.severity] || m.severity} ${m.code} ` +
                `${m.pointer || ''} ${m.message}`);
  }
  if (printJson) console.log(JSON.stringify(report, null, 2));
  return is.numErrors === 0 && !(warningsAsErrors && is.numWarnings > 0);
}

(async () => {
  let ok = true;
  for (const f of files) {
    try {
      if (!(await validateFile(f))) ok = false;
    } catch (e) {
      // The validator rejects input it cannot even recognise as glTF/GLB.
      console.error('validate.js: ' + f + ': ' + e);
      ok = false;
    }
  }
  process.exit(ok ? 0 : 1);
})();
