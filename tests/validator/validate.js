#!/usr/bin/env node
// Runs the Khronos glTF-Validator over every file named on the command line and prints one JSON
// object per line: {"file", "errors", "warnings", "issues": [{"code", "severity", "pointer",
// "message"}]} with the errors and warnings (severity 0 and 1), or {"file", "failed": reason}
// when the validator could not read the file at all.
//
// External resources (buffers, images) follow the engine loader's rules, so that a hostile test
// file cannot hang or escape here either: only regular files inside the asset's folder are read.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

function readResource(folder, uri) {
    return new Promise((resolve, reject) => {
        let file;
        try {
            file = path.resolve(folder, decodeURIComponent(uri));
        } catch (e) {
            reject(`undecodable URI ${uri}`);
            return;
        }
        let real;
        try {
            real = fs.realpathSync(file);
        } catch (e) {
            reject(`not found: ${uri}`);
            return;
        }
        const inside = path.relative(fs.realpathSync(folder), real);
        if (inside.startsWith('..') || path.isAbsolute(inside)) {
            reject(`outside the asset's folder: ${uri}`);
            return;
        }
        const stat = fs.statSync(real);
        if (!stat.isFile()) {
            reject(`not a regular file: ${uri}`);
            return;
        }
        if (stat.size > (64 << 20)) {
            reject(`larger than 64 MiB: ${uri}`);
            return;
        }
        resolve(new Uint8Array(fs.readFileSync(real)));
    });
}

// The deepest nesting of arrays and objects outside strings (the validator recurses per level
// and overflows the stack, uncatchably, on files thousands deep).
function nesting(bytes) {
    let depth = 0, deepest = 0, inString = false, escaped = false;
    for (const c of bytes) {
        if (inString) {
            if (escaped) escaped = false;
            else if (c === 0x5c) escaped = true;
            else if (c === 0x22) inString = false;
        } else if (c === 0x22) {
            inString = true;
        } else if (c === 0x5b || c === 0x7b) {
            deepest = Math.max(deepest, ++depth);
        } else if ((c === 0x5d || c === 0x7d) && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

const kMaxNesting = 1000;

async function validate(file) {
    const stat = fs.statSync(file);
    if (!stat.isFile()) return {file, failed: 'not a regular file'};
    const folder = path.dirname(file);
    const bytes = fs.readFileSync(file);
    // A .glb's JSON is its first chunk; its binary chunk is not JSON.
    const json = bytes.length >= 20 && bytes.toString('latin1', 0, 4) === 'glTF'
        ? bytes.subarray(20, 20 + bytes.readUInt32LE(12)) : bytes;
    if (nesting(json) > kMaxNesting) {
        return {file, failed: `JSON nested deeper than ${kMaxNesting} levels (the validator would overflow its stack)`};
    }
    try {
        const report = await validator.validateBytes(new Uint8Array(bytes), {
            uri: path.basename(file),
            maxIssues: 0,
            writeTimestamp: false,
            externalResourceFunction: (uri) => readResource(folder, uri),
        });
        const issues = report.issues.messages
            .filter((m) => m.severity <= 1)
            .map((m) => ({code: m.code, severity: m.severity, pointer: m.pointer || '',
                          message: m.message}));
        return {file, errors: report.issues.numErrors, warnings: report.issues.numWarnings, issues};
    } catch (e) {
        return {file, failed: String(e)};
    }
}

(async () => {
    if (process.argv.length < 3) {
        console.error('usage: node validate.js FILE...');
        process.exit(2);
    }
    for (const file of process.argv.slice(2)) {
        console.log(JSON.stringify(await validate(file)));
    }
})();
