// The view page in headless Chromium (ctest view_page_chromium): it loads without console errors or
// network requests, the face count shown at levels 0, mid and n equals pmtok lod's, the tokens and
// vertices shown are the sequence's, the slider changes the picture, and M0 and M look different;
// a cut token file's page has the file's vsplits and tokens. Usage: node test_view.mjs PMTOK MESH WORKDIR.
// Exits 77 (ctest's skip) when Chromium or playwright-core is absent.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, readdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';

const [pmtok, mesh, workdir] = process.argv.slice(2);
const chromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find(existsSync);
let playwright;
try { playwright = createRequire(import.meta.url)('playwright-core'); } catch { playwright = null; }
if (!chromium || !playwright) {
  console.log(`skipped: ${!chromium ? 'chromium' : 'playwright-core (npm ci in js/)'} is absent`);
  process.exit(77);
}

const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };
mkdirSync(workdir, { recursive: true });
const page_path = resolve(workdir, 'view.html');
execFileSync(pmtok, ['view', mesh, '-o', page_path]);
// pmtok's face counts of levels 0, round(n/2) and n, from the names pmtok lod gives its files.
const lods = join(workdir, 'lods');
execFileSync(pmtok, ['lod', mesh, '-o', lods, '--levels', '3']);
const expected = readdirSync(lods).sort().map((name) => Number(/-(\d+)f\./.exec(name)[1]));
// A token file cut at 5000 tokens: its page must count the file's tokens and vsplits.
const cut_path = resolve(workdir, 'cut.json'), cut_page = resolve(workdir, 'cut.html');
execFileSync(pmtok, ['encode', mesh, '--max-tokens', '5000', '-o', cut_path]);
execFileSync(pmtok, ['view', cut_path, '-o', cut_page]);
const cut = JSON.parse(readFileSync(cut_path, 'utf8'));
const full = JSON.parse(execFileSync(pmtok, ['encode', mesh, '-o', '-']).toString());

const browser = await playwright.chromium.launch({
  executablePath: chromium,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
try {
  const page = await browser.newPage({ viewport: { width: 640, height: 480 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!/^(file|blob|data):/.test(r.url())) errors.push(`network request: ${r.url()}`); });
  await page.goto('file://' + page_path);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });

  const n = await page.evaluate(() => window.pmtok.levels);
  // A user's move of the slider: set its value and send the input event it sends.
  async function at(level) {
    const frames = await page.evaluate(() => window.pmtokFrames || 0);
    await page.$eval('#level', (el, v) => { el.value = String(v); el.dispatchEvent(new Event('input')); }, level);
    await page.waitForFunction((f) => (window.pmtokFrames || 0) > f, frames);
    const number = async (id) => Number(await page.textContent(id));
    return { faces: await number('#faces'), vertices: await number('#vertices'), tokens: await number('#tokens'),
             shot: await page.locator('#view canvas').screenshot() };
  }
  const m0 = await at(0), mid = await at(Math.floor((n + 1) / 2)), m = await at(n);
  check(m0.faces === expected[0], `M0: page shows ${m0.faces} faces, pmtok ${expected[0]}`);
  check(mid.faces === expected[1], `level ${Math.floor((n + 1) / 2)}: page shows ${mid.faces} faces, pmtok ${expected[1]}`);
  check(m.faces === expected[2], `M: page shows ${m.faces} faces, pmtok ${expected[2]}`);
  check(!m0.shot.equals(m.shot), 'the M0 and M screenshots are identical');
  check(!mid.shot.equals(m.shot), 'moving the slider from the middle to M did not change the picture');
  const back = await at(0);
  check(back.shot.equals(m0.shot), 'sliding back to M0 does not give the M0 picture again');
  // Tokens used: 3 + 9 faces(M0) at M0, the whole sequence at M.
  check(m0.tokens === 3 + 9 * expected[0], `M0: page shows ${m0.tokens} tokens`);
  check(m.tokens === full.tokens.length, `M: page shows ${m.tokens} tokens, the sequence has ${full.tokens.length}`);
  check(m.vertices === m0.vertices + n, `M: ${m.vertices} vertices, M0 ${m0.vertices} + ${n} vsplits`);

  await page.goto('file://' + cut_page);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  const cut_n = await page.evaluate(() => window.pmtok.levels);
  check(cut_n === cut.stats.vsplits, `cut file: page has ${cut_n} levels, the file ${cut.stats.vsplits} vsplits`);
  const cut_m = await at(cut_n);
  check(cut_m.tokens === cut.tokens.length, `cut file: page shows ${cut_m.tokens} tokens, the file has ${cut.tokens.length}`);
  check(errors.length === 0, `console errors: ${errors.join(' | ')}`);
} finally {
  await browser.close();
}
if (failures.length) {
  for (const f of failures) console.error('FAIL: ' + f);
  process.exit(1);
}
console.log('view page: ok');
