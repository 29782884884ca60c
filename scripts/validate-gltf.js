#!/usr/bin/env node
// Validate .glb / .gltf files with the Khronos glTF-Validator (the Node library installed by
// scripts/install-gltf-validator.sh). Prints, per file, numErrors / numWarnings / numInfos /
// numHints and every message; exits 1 if any file has an error (with --strict, also on a
// warning), 2 on a usage problem or when the validator cannot be loaded.
//
// Usage: node scripts/validate-gltf.js [--strict] [--validator-dir DIR] FILE...
//   DIR (default: $MSP_GLTF_VALIDATOR_DIR, else $MSP_NODE_DIR, else ~/.cache/msp-node) is the
//   npm prefix that holds node_modules/gltf-validator.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');

function usage(message) {
  console.error(`validate-gltf: ${message}`);
  console.error('usage: node scripts/validate-gltf.js [--strict] [--validator-dir DIR] FILE...');
  process.exit(2);
}

function parseArguments(argv) {
  const options = {
    strict: false,
    validatorDir: process.env.MSP_GLTF_VALIDATOR_DIR || process.env.MSP_NODE_DIR ||
        path.join(os.homedir(), '.cache', 'msp-node'),
    files: [],
  };
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--strict') {
      options.strict = true;
    } else if (argv[i] === '--validator-dir') {
      if (i + 1 >= argv.length) usage('--validator-dir needs a directory');
      options.validatorDir = argv[++i];
    } else if (argv[i].startsWith('--')) {
      usage(`unknown option ${argv[i]}`);
    } else {
      options.files.push(argv[i]);
    }
  }
  if (options.files.length === 0) usage('no files given');
  return options;
}

function loadValidator(dir) {
  const modulePath = path.join(dir, 'node_modules', 'gltf-validator');
  try {
    return require(modulePath);
  } catch (error) {
    console.error(`validate-gltf: cannot load the glTF-Validator from ${modulePath}: ${error.message}`);
    console.error('validate-gltf: install it with scripts/install-gltf-validator.sh');
    process.exit(2);
  }
}

const severityNames = ['Error', 'Warning', 'Info', 'Hint'];

// Validate one file; resolves to {errors, warnings}. External resources (a .bin or image
// beside a .gltf) are read relative to the file.
async function validateFile(validator, file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: file,
    writeTimestamp: false,
    maxIssues: 0,  // report every issue
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (error, data) => {
        if (error) reject(error.toString()); else resolve(new Uint8Array(data));
      });
    }),
  });
  const issues = report.issues;
  console.log(`${file}: numErrors ${issues.numErrors}, numWarnings ${issues.numWarnings}, ` +
              `numInfos ${issues.numInfos}, numHints ${issues.numHints}`);
  for (const m of issues.messages) {
    console.log(`  ${severityNames[m.severity] || m.severity} ${m.code} at ${m.pointer || m.offset || '-'}: ${m.message}`);
  }
  return {errors: issues.numErrors, warnings: issues.numWarnings};
}

async function main() {
  const options = parseArguments(process.argv.slice(2));
  const validator = loadValidator(options.validatorDir);
  console.log(`validate-gltf: glTF-Validator ${validator.version()} from ${options.validatorDir}`);
  let failed = false;
  for (const file of options.files) {
    try {
      const result = await validateFile(validator, file);
      if (result.errors > 0 || (options.strict && result.warnings > 0)) failed = true;
    } catch (error) {
      console.log(`${file}: cannot validate: ${error}`);
      failed = true;
    }
  }
  process.exit(failed ? 1 : 0);
}

main();
