// SPDX-License-Identifier: Apache-2.0
// web.browser: Debian's Chromium, headless, driven by playwright-core (never a browser of its
// own), loads torsion-web's page against torsiond on the virtual gearbox. The page must fill its
// tile and trends (the first points from the history), draw the fault markers at the frequencies
// torsion-sub received for the same window, list the inner-race alarm when it fires, and ask
// nothing of any other host. The screenshot stays in the build tree (web-browser/torsion-web.png).
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import * as h from "./harness.mjs";

const { chromium } = h.npm("playwright-core");
const CHROMIUM = process.env.TORSION_CHROMIUM || "/usr/bin/chromium";
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync"];

test("the page shows live values, markers at the published frequencies and the alarm", { timeout: 120_000 }, async () => {
  const dir = h.workDir("browser");
  const id = h.identity("browser");
  const config = h.writeConfig(dir, id);
  const daemon = h.startDaemon(dir, config);
  const sub = h.startSub(dir, id, "indicators");
  const web = await h.startWeb(dir, id, ["--history", config.historyPath]);
  // A fresh profile each run (playwright's persistent context is Chromium's --user-data-dir).
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "torsion-web-chromium-"));
  let context;
  try {
    // Load the page once windows are in the history, so the trends must start from it.
    await h.until(() => sub.samples.length >= 3, 40, () => `torsion-sub saw ${sub.samples.length} windows`);
    await h.sleep(300);
    context = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1360, height: 900 },
    });
    const page = context.pages()[0] || (await context.newPage());
    const requests = [];
    page.on("request", (r) => requests.push(r.url()));
    page.on("websocket", (w) => requests.push(w.url()));
    const pageErrors = [];
    page.on("pageerror", (e) => pageErrors.push(String(e)));
    await page.goto(`${web.base}/`);

    await page.waitForFunction(() => {
      const c = window.torsion.channels.carrier;
      // At least one live window beyond the history's, and both spectra drawn.
      return c && c.last && c.scores.points() >= 4 && c.scores.points() > c.historyPoints && c.envelopeWindow > 0 &&
             c.rawWindow > 0 && window.torsion.status;
    }, null, { timeout: 30_000 });
    const shown = await page.evaluate(() => {
      const c = window.torsion.channels.carrier;
      return { history: c.historyPoints, points: c.scores.points(), kurtosis: c.kurtosis.points(),
               speed: c.speed.points(), health: c.last.health, window: c.last.window_index,
               tileState: c.tile.querySelector(".state").textContent, tileDetail: c.tile.querySelector(".detail").textContent,
               markerWindow: c.markerWindow, markers: c.envelope.markers().map((m) => ({ name: m.name, h: m.harmonic, hz: m.hz })),
               xMax: c.envelope.plot.scales.x.max, status: document.getElementById("status").textContent };
    });
    assert.ok(shown.history >= 2, `trends pre-filled from the history: ${shown.history} rows`);
    assert.ok(shown.points >= shown.history + 1 && shown.kurtosis === shown.points && shown.speed === shown.points);
    assert.equal(shown.tileState, shown.health.replace("_", " "));
    assert.match(shown.tileDetail, /confidence \d\.\d\d · window \d+/);
    assert.match(shown.status, /sim0 \(simulator\)running/);
    checkMarkers(shown, sub.samples);

    await page.waitForSelector('#alarms li[data-state="inner_race"]', { timeout: 45_000 });
    await page.waitForSelector('.tile[data-health="inner_race"]', { timeout: 10_000 });
    await page.waitForSelector('#channel-carrier .channel-alarms li[data-state="inner_race"]', { timeout: 1_000 });
    const alarmText = await page.textContent('#alarms li[data-state="inner_race"]');
    assert.match(alarmText, /carrier: healthy -> inner_race/);
    await h.sleep(1600);  // one more window, so every chart has drawn the fault
    await page.screenshot({ path: path.join(dir, "torsion-web.png") });

    assert.deepEqual(pageErrors, []);
    const foreign = requests.filter((u) => !u.startsWith(`${web.base}/`) && !u.startsWith(`ws://127.0.0.1:${web.port}/`));
    assert.deepEqual(foreign, [], "the page asks only torsion-web");
  } finally {
    if (context) await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
    assert.equal(await h.stop(web.child), 0);
    await h.stop(sub.child);
    await h.stop(daemon);
  }
});

// The markers sit at h x expected_hz (h = 1..3) of every evaluated family of the window the
// envelope spectrum is of, as torsion-sub received that window over DDS.
function checkMarkers(shown, subSamples) {
  const w = subSamples.find((s) => s.window_index === shown.markerWindow);
  assert.ok(w, `window ${shown.markerWindow} seen by torsion-sub`);
  const published = Object.entries(h.publishedFrequencies(w)).filter(([, hz]) => hz > 0);
  assert.ok(published.length >= 4, "inner race, outer race, ball, cage at least");
  for (const [name, hz] of published) {
    for (const harmonic of [1, 2, 3]) {
      const m = shown.markers.find((x) => x.name === name && x.h === harmonic);
      assert.ok(m, `marker ${harmonic} x ${name}`);
      assert.ok(Math.abs(m.hz - harmonic * hz) <= 1e-9 * hz, `${name} x${harmonic}: ${m.hz} vs ${harmonic * hz}`);
    }
  }
  assert.equal(shown.markers.length, published.length * 3);
  const bpfi = published.find(([n]) => n === "inner_race")[1];
  assert.ok(shown.xMax >= 3 * bpfi, "the plot reaches the third BPFI harmonic");
}
