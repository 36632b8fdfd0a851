// Measures the live feed of `eventfleet serve`: size and rate of the page's state messages, and the
// size of the regions and scenario messages (not a test; the figures go into the notes).
//   node measure_live_state.cjs EVENTFLEET_BINARY SCENARIO [SECONDS] [RATE_HZ]
"use strict";
const { startServer, webRequire } = require("./serve_helper.cjs");
const WebSocket = webRequire("ws");

async function main() {
  const [binary, scenario, seconds = "10", rate = "10"] = process.argv.slice(2);
  const server = await startServer(binary, [scenario, "--speed", "1", "--rate", rate]);
  const sizes = { state: [], regions: [], scenario: [] };
  const arrivals = [];
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws`, ["eventfleet.v1"]);
  ws.on("message", (data) => {
    const text = data.toString();
    const type = JSON.parse(text).type;
    sizes[type].push(Buffer.byteLength(text));
    if (type === "state") arrivals.push(performance.now());
  });
  await new Promise((r) => setTimeout(r, Number(seconds) * 1000));
  ws.close();
  await server.stop();
  const mean = (a) => (a.length ? a.reduce((s, x) => s + x, 0) / a.length : 0);
  const span = (arrivals.at(-1) - arrivals[0]) / 1000;
  console.log(JSON.stringify({
    state_messages: sizes.state.length, state_bytes_mean: Math.round(mean(sizes.state)), state_bytes_max: Math.max(...sizes.state),
    requested_rate_hz: Number(rate), state_rate_hz: +((arrivals.length - 1) / span).toFixed(2),
    regions_messages: sizes.regions.length, regions_bytes_mean: Math.round(mean(sizes.regions)),
    scenario_bytes: sizes.scenario[0],
  }));
}
main().catch((e) => { console.error(e); process.exit(1); });
