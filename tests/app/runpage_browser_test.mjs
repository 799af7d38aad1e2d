// The run page in a real browser: a short real run, `stride page`, served by `stride serve` on
// 127.0.0.1, opened in Debian's headless chromium through playwright-core. Checks that the page
// draws, that pressing play advances the time readout and changes the robot drawing, that the
// scrub bar seeks, that there were no console errors or page errors, and that Ctrl-C (SIGINT)
// stops the server with exit code 0.
// usage: node runpage_browser_test.mjs STRIDE_EXE NODE_MODULES_DIR [SCREENSHOT.png]
// Exit 77 (ctest: skipped) without /usr/bin/chromium.
import { spawn, execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, statSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

const [stride, nodeModules, screenshot] = process.argv.slice(2);
const chromiumPath = '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`SKIP: ${chromiumPath} not found (Debian package chromium)`);
  process.exit(77);
}
const { chromium } = createRequire(join(resolve(nodeModules), '..', 'package.json'))('playwright-core');

const work = mkdtempSync(join(tmpdir(), 'stride-runpage-'));
let server = null;
let browser = null;
function fail(msg) {
  console.log(`FAIL: ${msg}`);
  process.exitCode = 1;
  throw new Error(msg);
}

try {
  const run = join(work, 'run');
  execFileSync(stride, ['sim', 'rigid_walk', '--duration', '3', '--out', run], { stdio: 'ignore' });
  execFileSync(stride, ['page', run], { stdio: 'ignore' });
  const page_file = join(run, 'report', 'run.html');
  if (!existsSync(page_file)) fail(`no ${page_file}`);

  server = spawn(stride, ['serve', work, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`no URL from stride serve: ${out}`)), 10000);
    server.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) {
        clearTimeout(timer);
        resolve(m[0]);
      }
    });
    server.on('exit', (code) => reject(new Error(`stride serve exited (${code}): ${out}`)));
  });

  browser = await chromium.launch({ executablePath: chromiumPath, args: ['--no-sandbox'] });
  const page = await browser.newPage({ viewport: { width: 1100, height: 1400 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  const requests = [];
  page.on('request', (r) => requests.push(r.url()));

  const response = await page.goto(`${url}run/report/run.html`);
  if (response.status() !== 200) fail(`GET run.html: HTTP ${response.status()}`);
  await page.waitForSelector('.uplot');
  const read = () => page.evaluate(() => ({
    time: Number(document.body.dataset.time),
    label: document.getElementById('time').textContent,
    canvas: document.getElementById('robot').toDataURL(),
    charts: document.querySelectorAll('.uplot').length,
  }));
  const before = await read();
  if (before.charts < 4) fail(`${before.charts} charts, expected at least 4`);
  await page.click('#play');
  await page.waitForTimeout(800);
  const after = await read();
  if (!(after.time > before.time + 0.2)) {
    fail(`time did not advance on play: ${before.label} -> ${after.label}`);
  }
  if (after.canvas === before.canvas) fail('robot drawing did not change while playing');
  await page.click('#play'); // pause
  const paused = await read();
  await page.waitForTimeout(300);
  const still = await read();
  if (still.time !== paused.time) fail(`time moved while paused: ${paused.time} -> ${still.time}`);

  // The scrub bar seeks: its last position is the end of the run.
  await page.$eval('#scrub', (el) => {
    el.value = el.max;
    el.dispatchEvent(new Event('input'));
  });
  const end = await read();
  if (!(end.time > 2.9)) fail(`scrub to the end shows ${end.label}`);
  if (screenshot) await page.screenshot({ path: screenshot, fullPage: true });
  const foreign = requests.filter((r) => !r.startsWith(url));
  if (foreign.length) fail(`page requested other origins: ${foreign.join(', ')}`);
  if (errors.length) fail(errors.join('\n'));
  console.log(`PASS: ${before.label} -> ${after.label} after 0.8 s of play; ` +
    `${statSync(page_file).size} bytes; no console errors`);
} catch (e) {
  if (!process.exitCode) {
    console.log(`FAIL: ${e.message}`);
    process.exitCode = 1;
  }
} finally {
  if (browser) await browser.close();
  if (server && server.exitCode === null) {
    const exited = new Promise((resolve) => server.on('exit', (code) => resolve(code)));
    server.kill('SIGINT');
    const code = await Promise.race([exited, new Promise((r) => setTimeout(() => r('timeout'), 3000))]);
    if (code !== 0) {
      console.log(`FAIL: stride serve did not stop cleanly on SIGINT (${code})`);
      if (code === 'timeout') server.kill('SIGKILL');
      process.exitCode = 1;
    }
  }
  rmSync(work, { recursive: true, force: true });
}
