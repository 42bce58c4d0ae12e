// Build step of the viewer page: bundles src/main.js with three.js into one
// minified script, dist/viewer.js, headed by the versions and three.js's licence.
// `stitch view` embeds that file (include_str!), so `cargo build` needs no npm:
// run `npm ci && npm run build` here after changing src/ and commit dist/.
//   node build.mjs           write dist/viewer.js
//   node build.mjs --check   exit 1 when dist/viewer.js is not what src/ builds
import { build } from 'esbuild';
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

const here = dirname(fileURLToPath(import.meta.url));
const pkg = (p) => JSON.parse(readFileSync(join(here, p), 'utf8'));
const three = pkg('node_modules/three/package.json').version;
const esbuildVersion = pkg('node_modules/esbuild/package.json').version;
const licence = readFileSync(join(here, 'node_modules/three/LICENSE'), 'utf8').trim();

const banner = [
  '/*! stitch viewer (viewer/src in the stitch repository), bundled with',
  ` * three.js ${three} (https://threejs.org) by esbuild ${esbuildVersion}.`,
  ' * three.js licence:',
  ...licence.split('\n').map((l) => ` * ${l}`.trimEnd()),
  ' */',
].join('\n');

const result = await build({
  entryPoints: [join(here, 'src/main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  legalComments: 'none',
  banner: { js: banner },
  define: { 'process.env.NODE_ENV': '"production"' },
  write: false,
  logLevel: 'warning',
});
let code = result.outputFiles[0].text;
if (/<\/script/i.test(code)) code = code.replace(/<\/script/gi, '<\\/script');
const out = join(here, 'dist/viewer.js');
const versions = JSON.stringify({ three, esbuild: esbuildVersion }, null, 2) + '\n';
if (process.argv.includes('--check')) {
  const old = readFileSync(out, 'utf8');
  if (old !== code) {
    console.error('viewer/dist/viewer.js is stale: run `npm run build` in viewer/ and commit it');
    process.exit(1);
  }
  console.log('viewer/dist/viewer.js is up to date');
} else {
  mkdirSync(join(here, 'dist'), { recursive: true });
  writeFileSync(out, code);
  writeFileSync(join(here, 'dist/versions.json'), versions);
  console.log(`wrote dist/viewer.js (${(code.length / 1024).toFixed(0)} KiB, three ${three})`);
}
