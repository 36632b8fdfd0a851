// End to end in a real browser: Debian's chromium, headless, driven by playwright-core. The page loads,
// a click on the map places an event, the event appears in /api/state, a UAV's status becomes
// `assigned` and then `serving`, and the page shows it. A screenshot is saved as the test's artifact.
//   node browser_test.cjs EVENTFLEET_BINARY SCENARIO SCREENSHOT.png
"use strict";
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { startServer, api, waitFor, webRequire } = require("./serve_helper.cjs");
const { chromium } = webRequire("playwright-core");

const CHROMIUM = process.env.EVENTFLEET_CHROMIUM || "/usr/bin/chromium";

async function main() {
  const [binary, scenario, screenshot] = process.argv.slice(2);
  const server = await startServer(binary, [scenario, "--speed", "2"]);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "eventfleet-chromium-"));
  let browser = null;
  try {
    // Off the network: no sandbox (root in CI), no GPU, no QUIC, no first-run, no background traffic.
    browser = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM, headless: true, viewport: { width: 1400, height: 860 },
      args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync"],
    });
    const page = browser.pages()[0] ?? (await browser.newPage());
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(server.url);
    await page.waitForFunction(() => window.eventfleet && window.eventfleet.ready(), null, { timeout: 20000 });
    await page.waitForSelector('#status[data-connected="true"]');
    // The regions arrive (binary, deflated: unpacked by the browser's DecompressionStream), whole, and
    // are drawn with their boundaries.
    await page.waitForFunction(() => { const r = window.eventfleet.regions(); return r && r.complete && r.owned > 0 && r.edges > 0; },
                               null, { timeout: 10000 });

    // Two UAVs for an event near the top-left corner: key 2 selects m = 2.
    await page.keyboard.press("2");
    assert.equal(await page.$eval("#uavs", (s) => s.value), "2");
    const target = [0.9, 3.1];
    const point = await page.evaluate(([x, y]) => window.eventfleet.clientPoint(x, y), target);
    await page.mouse.click(point.x, point.y);

    const event = await waitFor("the event in /api/state", async () => {
      const state = (await api(server.url, "GET", "/api/state")).json;
      return state.events.find((e) => Math.hypot(e.position[0] - target[0], e.position[1] - target[1]) < 0.05);
    }, 5000);
    assert.equal(event.uavs, 2);
    // The click landed where the map says: the page's transform inverts its own drawing.
    assert.ok(Math.hypot(event.position[0] - target[0], event.position[1] - target[1]) < 0.02);

    const statusOf = async () => {
      const state = (await api(server.url, "GET", "/api/state")).json;
      if (process.env.EVENTFLEET_TEST_VERBOSE) console.error(state.time, JSON.stringify(state.vehicles.map((v) => [v.id, v.status, v.event])));
      return state.vehicles.filter((v) => v.event === event.id);
    };
    const assigned = await waitFor("a UAV assigned", async () => (await statusOf()).find((v) => v.status === "assigned"), 15000);
    const serving = await waitFor(`${assigned.id} serving`, async () => (await statusOf()).find((v) => v.id === assigned.id && v.status === "serving"), 60000);
    assert.equal(serving.event, event.id);
    // The page's fleet table shows it too.
    await page.waitForFunction((id) => [...document.querySelectorAll("#fleet tbody tr")].some((r) =>
      r.cells[0].textContent === id && r.cells[1].textContent === "serving"), assigned.id, { timeout: 10000 });
    await page.waitForTimeout(300);
    fs.mkdirSync(path.dirname(screenshot), { recursive: true });
    await page.screenshot({ path: screenshot });
    assert.deepEqual(errors, []);
    console.log(`browser: event ${event.id} placed by a click, ${assigned.id} assigned then serving; screenshot ${screenshot}`);
  } finally {
    if (browser) await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
    await server.stop();
  }
}

main().then(() => console.log("1 passed, 0 failed"), (e) => { console.error(e); console.log("0 passed, 1 failed"); process.exit(1); });
