// Opens a viewer page in headless Chromium (Debian's, driven by playwright-core) and checks it as a
// person would see it: it loads without console errors or network requests, the canvas is not
// blank, moving the time slider and toggling a motion change the pixels, the page holds as
// many frames per motion as its file has rows, and (online=FILE) the online updates of a stream
// are shown each from its time.
//   node browser_test.mjs VIEWER_DIR PAGE.html SCREENSHOT.png LABEL=FILE.csv ...
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const [viewerDir, pagePath, screenshotPath, ...expected] = process.argv.slice(2);
const { chromium } = createRequire(join(resolve(viewerDir), 'package.json'))('playwright-core');
const executablePath = process.env.REACHCAST_CHROMIUM || '/usr/bin/chromium';

let failures = 0;
let checks = 0;
function check(ok, what) {
  checks++;
  if (!ok) failures++;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
}

// Keeps a copy of the WebGL canvas's pixels (the renderer keeps its drawing buffer) in the page
// under `name`; returns the canvas size.
async function snapshot(page, name) {
  return page.evaluate((key) => {
    const source = document.querySelector('#view canvas');
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const context = copy.getContext('2d');
    context.drawImage(source, 0, 0);
    window.testSnapshots = window.testSnapshots || {};
    window.testSnapshots[key] = context.getImageData(0, 0, copy.width, copy.height).data;
    return [copy.width, copy.height];
  }, name);
}

// Pixels of snapshot `a` whose colour differs from snapshot `b` (or, without `b`, from the
// colour of a's top-left pixel, the background), and the number of distinct colours of `a`.
async function difference(page, a, b) {
  return page.evaluate(([ka, kb]) => {
    const x = window.testSnapshots[ka];
    const y = kb ? window.testSnapshots[kb] : null;
    let changed = 0;
    const colours = new Set();
    for (let i = 0; i < x.length; i += 4) {
      const r = y ? y[i] : x[0];
      const g = y ? y[i + 1] : x[1];
      const bl = y ? y[i + 2] : x[2];
      if (Math.abs(x[i] - r) + Math.abs(x[i + 1] - g) + Math.abs(x[i + 2] - bl) > 24) changed++;
      colours.add((x[i] << 16) | (x[i + 1] << 8) | x[i + 2]);
    }
    return { changed, colours: colours.size, total: x.length / 4 };
  }, [a, b]);
}

const profile = mkdtempSync(join(tmpdir(), 'reachcast-chromium-'));
// A fresh profile (playwright passes it as --user-data-dir).
const browser = await chromium.launchPersistentContext(profile, {
  executablePath,
  headless: true,
  viewport: { width: 1280, height: 800 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--enable-unsafe-swiftshader'],
});
try {
  const page = browser.pages()[0] || await browser.newPage();
  const errors = [];
  const requests = [];
  const pageUrl = pathToFileURL(resolve(pagePath)).href;
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('crash', () => errors.push('the page crashed'));
  page.on('request', (r) => { if (r.url() !== pageUrl) requests.push(r.url()); });
  await page.goto(pageUrl, { waitUntil: 'load' });
  await page.waitForFunction(() => window.reachcastViewer !== undefined, null, { timeout: 30000 });

  const size = await snapshot(page, 'first');
  const blank = await difference(page, 'first');
  const total = blank.total;
  check(size[0] > 100 && size[1] > 100, `canvas is ${size[0]} x ${size[1]} pixels`);
  check(blank.changed > 0.05 * total && blank.colours > 50,
    `canvas is not blank: ${(100 * blank.changed / total).toFixed(1)} % of the pixels differ from the background, ${blank.colours} colours`);

  // Frames the page holds, against the rows of each file.
  const bodies = await page.evaluate(() => window.reachcastViewer.bodies());
  let onlineFile = null;
  for (const item of expected) {
    const [label, file] = item.split(/=(.*)/s);
    if (label === 'online') {
      onlineFile = file;
      continue;
    }
    const rows = readFileSync(file, 'utf8').split('\n').filter((l) => l.trim() !== '').length;
    const body = bodies.find((b) => b.label === label);
    check(body !== undefined && body.frames === rows,
      `${label}: the page holds ${body ? body.frames : 'no'} frames, ${file} has ${rows} rows`);
  }

  // Move the slider with the mouse, as a person would: near its right end.
  const before = await page.evaluate(() => window.reachcastViewer.time());
  const slider = await page.locator('#slider').boundingBox();
  await page.mouse.click(slider.x + 0.85 * slider.width, slider.y + slider.height / 2);
  const after = await page.evaluate(() => window.reachcastViewer.time());
  await snapshot(page, 'moved');
  const changed = (await difference(page, 'first', 'moved')).changed;
  check(after > before, `the slider moved the time from ${before.toFixed(3)} to ${after.toFixed(3)} s`);
  check(changed > 0.002 * total, `moving the slider changed ${changed} pixels`);

  // Play advances the time; the legend toggles a motion.
  await page.evaluate(() => window.reachcastViewer.setTime(0));
  await page.click('#play');
  await page.waitForTimeout(400);
  const playedTo = await page.evaluate(() => window.reachcastViewer.time());
  await page.click('#play');
  check(playedTo > 0, `play advanced the time to ${playedTo.toFixed(3)} s`);
  await page.evaluate(() => window.reachcastViewer.setTime(window.reachcastViewer.duration()));
  await snapshot(page, 'shown');
  await page.locator('input[data-label="recorded"]').click();
  await snapshot(page, 'hidden');
  const toggled = (await difference(page, 'shown', 'hidden')).changed;
  check(toggled > 0.002 * total, `hiding the recorded motion changed ${toggled} pixels`);
  await page.locator('input[data-label="recorded"]').click();

  // Online updates: as many as the stream wrote, each shown from its time on, with a posterior
  // and a goal ball and remainder tube that the legend hides.
  if (onlineFile) {
    const lines = readFileSync(onlineFile, 'utf8').split('\n').filter((l) => l.trim() !== '')
      .map((l) => JSON.parse(l)).filter((j) => !('error' in j));
    const at = (t) => page.evaluate((s) => {
      window.reachcastViewer.setTime(s);
      return window.reachcastViewer.online();
    }, t);
    const first = await at(0);
    check(first !== null && first.updates === lines.length && first.update === 0,
      `the page holds ${first ? first.updates : 'no'} online updates, the stream wrote ${lines.length}; update ${first ? first.update : '-'} shown at 0 s`);
    const k = Math.floor(lines.length / 2);
    const middle = await at(lines[k].time + 1e-3);
    const sum = Object.values(middle.probabilities).reduce((a, b) => a + b, 0);
    check(middle.update === k && middle.mostLikely === lines[k].most_likely && Math.abs(sum - 1) < 1e-3,
      `at ${lines[k].time.toFixed(3)} s update ${middle.update} is shown, most likely ${middle.mostLikely} (stream: ${lines[k].most_likely}), probabilities sum to ${sum.toFixed(4)}`);
    const shownGoals = await page.locator('#legend .online-goal').count();
    check(shownGoals === lines[k].goals.length, `the legend lists ${shownGoals} goals, the update has ${lines[k].goals.length}`);
    await snapshot(page, 'online-shown');
    await page.locator('input[data-label="online prediction"]').click();
    await snapshot(page, 'online-hidden');
    const hiddenOnline = (await difference(page, 'online-shown', 'online-hidden')).changed;
    check(hiddenOnline > 0.0005 * total, `hiding the online prediction changed ${hiddenOnline} pixels`);
    await page.locator('input[data-label="online prediction"]').click();
  }

  // The screenshot a person looks at: the last frame, every motion shown.
  await page.evaluate(() => window.reachcastViewer.setTime(0.6 * window.reachcastViewer.duration()));
  if (screenshotPath) await page.screenshot({ path: screenshotPath });
  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(requests.length === 0, `nothing fetched${requests.length ? ': ' + requests.join(' ') : ''}`);
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
console.log(`${checks - failures} passed, ${failures} failed`);
process.exit(failures === 0 ? 0 : 1);
