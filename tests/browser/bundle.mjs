// Bundles three.js with its GLTFLoader and OrbitControls (from the npm package `three`, at
// the version package-lock.json pins) into one classic script for the report viewer: a page
// opened from file:// cannot load ES modules in Chromium (a null origin fails the CORS check
// of module scripts), but it can load a plain <script src>. The result is committed under
// src/viewer/vendor/three/ with three.js's licence; run `npm ci && npm run bundle` here to
// remake it after a version change.
import { build } from 'esbuild';
import { copyFileSync, readFileSync } from 'node:fs';

const out = '../../src/viewer/vendor/three';
const version = JSON.parse(readFileSync('node_modules/three/package.json', 'utf8')).version;
await build({
  stdin: {
    contents: `
      import * as THREE from 'three';
      import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
      import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
      window.THREE = Object.assign({}, THREE, { GLTFLoader, OrbitControls });
    `,
    resolveDir: '.',
  },
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  legalComments: 'none',
  banner: { js: `/* three.js r${version.split('.')[1]} (npm three@${version}) with GLTFLoader and OrbitControls, MIT licence: see LICENSE beside this file. */` },
  outfile: `${out}/three-bundle.min.js`,
});
copyFileSync('node_modules/three/LICENSE', `${out}/LICENSE`);
console.log(`bundled three@${version} into ${out}`);
