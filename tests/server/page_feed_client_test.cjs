// The page's own code for the coded live feed (web/src/live.ts, bundled here by esbuild) against the real
// `eventfleet serve`: one client follows the feed from the start, applying each difference; clients that
// join later get whole messages, and what they then hold equals what the first one holds at the same
// tick, state and regions alike. Events are placed meanwhile, so that paths, statuses and events change.
//   node page_feed_client_test.cjs EVENTFLEET_BINARY SCENARIO
"use strict";
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { startServer, api, webRequire } = require("./serve_helper.cjs");
const WebSocket = webRequire("ws");
const esbuild = webRequire("esbuild");

function loadLive() {
  const out = esbuild.buildSync({
    entryPoints: [path.join(__dirname, "..", "..", "web", "src", "live.ts")],
    bundle: true, format: "cjs", platform: "node", write: false, logLevel: "warning",
  });
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), "eventfleet-live-")), "live.js");
  fs.writeFileSync(file, out.outputFiles[0].text);
  return require(file);
}

// A page client: scenario, regions and live state, applied as main.ts applies them.
function follow(port, live, onTick) {
  const client = { live: new live.LiveState(), regions: null, cells: 0, messages: [], ws: null, rejected: 0 };
  client.ws = new WebSocket(`ws://127.0.0.1:${port}/ws`, ["eventfleet.v1"]);
  let chain = Promise.resolve();
  client.ws.on("message", (data, isBinary) => { chain = chain.then(async () => {
    const msg = isBinary ? await live.decodeRegions(new Uint8Array(data)) : JSON.parse(data.toString());
    client.messages.push({ type: msg.type, full: !!msg.full });
    if (msg.type === "scenario") {
      client.cells = msg.cells[0] * msg.cells[1];
      client.live = new live.LiveState();
      client.regions = null;
    } else if (msg.type === "regions") {
      const held = client.regions ?? new live.LiveRegions();
      if (held.apply(msg, client.cells)) client.regions = held; else ++client.rejected;
    } else if (msg.type === "live") {
      if (client.live.apply(msg)) onTick(client, msg); else ++client.rejected;
    }
  }).catch((e) => { console.error(e); ++client.rejected; }); });
  return client;
}

const picture = (client) => JSON.stringify({
  state: client.live.view(), version: client.regions.version, owners: client.regions.owners.map((o) => Array.from(o)),
});

async function main() {
  const [binary, scenario] = process.argv.slice(2);
  const live = loadLive();
  const server = await startServer(binary, [scenario, "--speed", "10"]);
  try {
    const seen = new Map();  // seq -> what the first client held then
    const changes = { status: 0, paths: 0, events: 0 };
    const first = follow(server.port, live, (client, msg) => {
      seen.set(msg.seq, picture(client));
      if (msg.full) return;
      changes.status += msg.status.length / 2;
      changes.paths += msg.paths.length / 2 + msg.path_left.length / 2;
      changes.events += msg.events.length;
    });
    const compared = [];
    const late = [];
    for (let k = 0; k < 16; ++k) {
      await new Promise((r) => setTimeout(r, 500));
      const x = 0.4 + (k * 0.73) % 3.2, y = 0.4 + (k * 1.37) % 3.2;
      if (Math.hypot(x - 2, y - 2) > 0.7) await api(server.url, "POST", "/api/events", { position: [x, y], uavs: 1 + (k % 2) });
      if (k % 3 === 1) {
        let done = false;
        const joiner = follow(server.port, live, (client, msg) => {
          if (done) return;
          done = true;
          assert.ok(msg.full, "a client's first live state is a whole one");
          compared.push({ seq: msg.seq, mine: picture(client) });
          client.ws.close();
        });
        late.push(joiner);
      }
    }
    await new Promise((r) => setTimeout(r, 300));
    first.ws.close();

    assert.equal(first.rejected, 0, "the first client applied every message");
    const lives = first.messages.filter((m) => m.type === "live");
    assert.ok(lives.length > 50, `only ${lives.length} live messages`);
    assert.ok(lives[0].full && lives.slice(1).every((m) => !m.full), "one whole live state, then differences");
    assert.ok(first.messages.filter((m) => m.type === "regions").length > 1, "the regions changed after the first message");
    assert.ok(compared.length >= 4, `only ${compared.length} late clients compared`);
    for (const { seq, mine } of compared) {
      assert.ok(seen.has(seq), `the first client has no tick ${seq}`);
      assert.equal(mine, seen.get(seq), `tick ${seq}: a late client's whole state differs from the differences applied`);
    }
    // The differences carried what they are for: statuses, paths and events that changed.
    assert.ok(changes.status > 0 && changes.paths > 0 && changes.events > 0, JSON.stringify(changes));
    console.log(`page feed: ${lives.length} live messages applied; ${compared.length} late clients equal at their first tick`);
  } finally {
    await server.stop();
  }
}

main().then(() => console.log("1 passed, 0 failed"), (e) => { console.error(e); console.log("0 passed, 1 failed"); process.exit(1); });
