// Measures the live feed of `eventfleet serve`: size and rate of the page's live state messages (the
// first, a whole one, apart), the size of the regions messages (and how many it takes until the page
// holds them whole) and of the scenario message (not a test; the figures go into the notes).
//   node measure_live_state.cjs EVENTFLEET_BINARY SCENARIO [SECONDS] [RATE_HZ]
"use strict";
const { startServer, webRequire } = require("./serve_helper.cjs");
const WebSocket = webRequire("ws");

async function main() {
  const [binary, scenario, seconds = "10", rate = "10"] = process.argv.slice(2);
  const server = await startServer(binary, [scenario, "--speed", "1", "--rate", rate]);
  const sizes = { live: [], regions: [], scenario: [] };
  const pending = [];  // per regions message: the blocks still to come after it
  const arrivals = [], times = [];
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws`, ["eventfleet.v1"]);
  ws.on("message", (data, isBinary) => {
    if (isBinary) {  // the regions (src/server/regions_coding.hpp): sized as they come, not unpacked
      const head = JSON.parse(data.subarray(4, 4 + data.readUInt32LE(0)).toString());
      sizes.regions.push(data.length);
      pending.push(head.pending);
      return;
    }
    const text = data.toString();
    const msg = JSON.parse(text);
    sizes[msg.type].push(Buffer.byteLength(text));
    if (msg.type === "live") {
      arrivals.push(performance.now());
      times.push(msg.time);
    }
  });
  await new Promise((r) => setTimeout(r, Number(seconds) * 1000));
  ws.close();
  await server.stop();
  const mean = (a) => (a.length ? a.reduce((s, x) => s + x, 0) / a.length : 0);
  const median = (a) => (a.length ? [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)] : 0);
  const span = (arrivals.at(-1) - arrivals[0]) / 1000;
  const later = sizes.live.slice(1);
  console.log(JSON.stringify({
    live_messages: sizes.live.length, live_first_bytes: sizes.live[0], live_bytes_median: median(later),
    live_bytes_mean: Math.round(mean(later)), live_bytes_max: Math.max(...later),
    simulated_seconds: +(times.at(-1) - times[0]).toFixed(1), requested_rate_hz: Number(rate), live_rate_hz: +((arrivals.length - 1) / span).toFixed(2),
    regions_messages: sizes.regions.length, regions_bytes_median: median(sizes.regions), regions_bytes_max: Math.max(0, ...sizes.regions),
    regions_messages_until_whole: pending.indexOf(0) + 1, regions_messages_complete: pending.filter((p) => p === 0).length,
    scenario_bytes: sizes.scenario[0],
  }));
}
main().catch((e) => { console.error(e); process.exit(1); });
