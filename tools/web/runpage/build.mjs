// Bundles the run page (main.js + uPlot + CSS) with esbuild and writes one HTML template with
// the JS and CSS inlined; `stride page` fills in the run's data at /*STRIDE_DATA*/.
// usage: node build.mjs OUT.html
import { build } from 'esbuild';
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT.html');
  process.exit(2);
}
const result = await build({
  entryPoints: [join(here, 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  write: false,
  outdir: 'out',
  logLevel: 'warning',
});
const file = (ext) => result.outputFiles.find((f) => f.path.endsWith(ext)).text;
// Inline <script>/<style> end at the first "</script" / "</style": escape any in the bundle.
const js = file('.js').replace(/<\/(script)/gi, '<\\/$1');
const css = file('.css').replace(/<\/(style)/gi, '<\\/$1');
const template = readFileSync(join(here, 'template.html'), 'utf8');
if (!template.includes('/*STRIDE_DATA*/')) throw new Error('template lacks /*STRIDE_DATA*/');
// Function replacers: the bundle may contain "$&" sequences that a string replacement expands.
const html = template.replace('/*STRIDE_CSS*/', () => css).replace('/*STRIDE_JS*/', () => js);
mkdirSync(dirname(out), { recursive: true });
writeFileSync(out, html);
