// The eventfleet ground station page: the live map on Canvas 2D (density, regions Z^m, UAVs, paths,
// events, obstacles), a click to place an event, the fleet table and the waiting-time chart. It talks
// to the server that serves it: a WebSocket for the live state, the JSON API for everything it asks.

import { LiveRegions, LiveState, StateMsg, decodeRegions, decodeRuns } from "./live";

interface ScenarioMsg {
  type: "scenario"; name: string; source: string; dims: number; lo: number[]; hi: number[]; cells: number[];
  altitude: number; levels: number; fleet: number; vehicles: string[]; obstacles: number[][];
  blocked: number[]; demand: string; scenarios: string[]; generation: number;
}
const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
const SPEEDS: [string, number][] = [["×1", 1], ["×2", 2], ["×5", 5], ["×10", 10], ["max", 0]];

const token = new URLSearchParams(location.search).get("token");
const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const map = $<HTMLCanvasElement>("map");
const chart = $<HTMLCanvasElement>("chart");
const statusLine = $<HTMLSpanElement>("status");

let scenario: ScenarioMsg | null = null;
let regions: LiveRegions | null = null;
let state: StateMsg | null = null;
let live = new LiveState();
let demandImage: HTMLCanvasElement | null = null;
let regionImage: HTMLCanvasElement | null = null;
let regionImageKey = "";
let regionEdges: number[] = [];  // x0, y0, x1, y1 per boundary segment, in cells
let level = 1;
let uavs = 1;
const pending: { position: number[]; uavs: number; until: number }[] = [];
let history: { t: number; mean: number; p95: number }[] = [];
const logLines: string[] = [];

function withToken(url: string): string {
  return token ? url + (url.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token) : url;
}

async function api(method: string, path: string, body?: unknown): Promise<{ status: number; json: any }> {
  const headers: Record<string, string> = { "Content-Type": "application/json" };
  if (token) headers["Authorization"] = "Bearer " + token;
  const response = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  let json: any = null;
  try { json = await response.json(); } catch { json = null; }
  return { status: response.status, json };
}

function hexToRgb(hex: string): [number, number, number] {
  const v = parseInt(hex.slice(1), 16);
  return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
}

// The summed demand sum_m phi_m as a heat map (dark blue to yellow), blocked cells dark grey.
function buildDemandImage(s: ScenarioMsg) {
  const [nx, ny] = s.cells;
  const canvas = document.createElement("canvas");
  canvas.width = nx; canvas.height = ny;
  const ctx = canvas.getContext("2d")!;
  const image = ctx.createImageData(nx, ny);
  const bytes = atob(s.demand);
  const blocked = decodeRuns(s.blocked, nx * ny);
  for (let j = 0; j < ny; ++j) for (let i = 0; i < nx; ++i) {
    const cell = i + nx * j, row = ny - 1 - j;  // y up on the map
    const o = 4 * (i + nx * row);
    const w = bytes.charCodeAt(cell) / 255;
    if (blocked[cell]) { image.data.set([60, 60, 66, 255], o); continue; }
    image.data.set([Math.round(20 + 200 * w), Math.round(28 + 170 * w * w), Math.round(60 + 60 * (1 - w)), 255], o);
  }
  ctx.putImageData(image, 0, 0);
  demandImage = canvas;
}

function buildRegionImage() {
  if (!scenario || !regions) return;
  const key = `${regions.changes}/${level}`;
  if (key === regionImageKey) return;
  regionImageKey = key;
  const [nx, ny] = scenario.cells;
  const canvas = document.createElement("canvas");
  canvas.width = nx; canvas.height = ny;
  const ctx = canvas.getContext("2d")!;
  const image = ctx.createImageData(nx, ny);
  const owners = regions.owners[level - 1];
  // Boundaries between regions as cell-edge segments in grid units (x right, y up), drawn as lines
  // over the tint so that the partition reads at a glance without recolouring any cell.
  const edges: number[] = [];
  if (owners) for (let j = 0; j < ny; ++j) for (let i = 0; i < nx; ++i) {
    const who = owners[i + nx * j];
    if (i + 1 < nx && owners[i + 1 + nx * j] !== who && who >= 0 && owners[i + 1 + nx * j] >= 0) edges.push(i + 1, j, i + 1, j + 1);
    if (j + 1 < ny && owners[i + nx * (j + 1)] !== who && who >= 0 && owners[i + nx * (j + 1)] >= 0) edges.push(i, j + 1, i + 1, j + 1);
    if (who < 0) continue;
    const [r, g, b] = hexToRgb(PALETTE[who % PALETTE.length]);
    image.data.set([r, g, b, 110], 4 * (i + nx * (ny - 1 - j)));
  }
  ctx.putImageData(image, 0, 0);
  regionImage = canvas;
  regionEdges = edges;
}

function drawRegionEdges(ctx: CanvasRenderingContext2D, v: ReturnType<typeof view>) {
  if (!scenario || regionEdges.length === 0) return;
  const [nx, ny] = scenario.cells;
  const sx = (v.width * v.scale) / nx, sy = (v.height * v.scale) / ny;
  ctx.beginPath();
  for (let k = 0; k < regionEdges.length; k += 4) {
    ctx.moveTo(v.ox + regionEdges[k] * sx, v.oy + (ny - regionEdges[k + 1]) * sy);
    ctx.lineTo(v.ox + regionEdges[k + 2] * sx, v.oy + (ny - regionEdges[k + 3]) * sy);
  }
  ctx.strokeStyle = "rgba(235,238,245,0.85)"; ctx.lineWidth = 1.5;
  ctx.stroke();
}

// Domain <-> canvas: the domain fills the canvas with its aspect kept, y up.
function view() {
  const s = scenario!;
  const rect = map.getBoundingClientRect();
  const width = s.hi[0] - s.lo[0];
  const height = s.dims > 1 ? s.hi[1] - s.lo[1] : width / 10;
  const margin = 24;
  const scale = Math.min((rect.width - 2 * margin) / width, (rect.height - 2 * margin) / height);
  const ox = (rect.width - scale * width) / 2, oy = (rect.height - scale * height) / 2;
  const y0 = s.dims > 1 ? s.lo[1] : -height / 2;
  return {
    scale, ox, oy, width, height,
    toCanvas: (x: number, y: number) => [ox + (x - s.lo[0]) * scale, oy + (y0 + height - y) * scale],
    toDomain: (cx: number, cy: number) => [s.lo[0] + (cx - ox) / scale, y0 + height - (cy - oy) / scale],
  };
}

function draw() {
  const dpr = window.devicePixelRatio || 1;
  const rect = map.getBoundingClientRect();
  if (map.width !== Math.round(rect.width * dpr) || map.height !== Math.round(rect.height * dpr)) {
    map.width = Math.round(rect.width * dpr); map.height = Math.round(rect.height * dpr);
  }
  const ctx = map.getContext("2d")!;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = "#0e1013";
  ctx.fillRect(0, 0, rect.width, rect.height);
  if (!scenario) return;
  const v = view();
  ctx.imageSmoothingEnabled = false;
  if (demandImage) ctx.drawImage(demandImage, v.ox, v.oy, v.width * v.scale, v.height * v.scale);
  buildRegionImage();
  if (regionImage) ctx.drawImage(regionImage, v.ox, v.oy, v.width * v.scale, v.height * v.scale);
  drawRegionEdges(ctx, v);
  ctx.strokeStyle = "#555"; ctx.lineWidth = 1;
  ctx.strokeRect(v.ox, v.oy, v.width * v.scale, v.height * v.scale);
  ctx.fillStyle = "rgba(70,70,78,0.9)"; ctx.strokeStyle = "#aaa";
  for (const [x0, y0, x1, y1] of scenario.obstacles) {
    const [ax, ay] = v.toCanvas(x0, y1), [bx, by] = v.toCanvas(x1, y0);
    ctx.fillRect(ax, ay, bx - ax, by - ay); ctx.strokeRect(ax, ay, bx - ax, by - ay);
  }
  if (!state) return;
  const y = (p: number[]) => (scenario!.dims > 1 ? p[1] : 0);
  // Events: red while waiting, orange once assigned, green when served, grey when rejected.
  for (const e of state.events) {
    if (e.done && !e.rejected) continue;
    const [cx, cy] = v.toCanvas(e.position[0], y(e.position));
    ctx.beginPath(); ctx.arc(cx, cy, 9, 0, 2 * Math.PI);
    ctx.fillStyle = e.rejected ? "#777" : e.served ? "#35c759" : e.vehicles.length ? "#ffb347" : "#ff3b30";
    ctx.fill(); ctx.strokeStyle = "#fff"; ctx.lineWidth = 1.5; ctx.stroke();
    ctx.fillStyle = "#000"; ctx.font = "bold 11px system-ui"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
    ctx.fillText(String(e.uavs), cx, cy);
    ctx.fillStyle = "#fff"; ctx.textAlign = "left"; ctx.fillText(`#${e.id}`, cx + 11, cy - 8);
  }
  const now = performance.now();
  for (let k = pending.length - 1; k >= 0; --k) if (pending[k].until < now) pending.splice(k, 1);
  for (const p of pending) {
    const [cx, cy] = v.toCanvas(p.position[0], p.position[1] ?? 0);
    ctx.beginPath(); ctx.arc(cx, cy, 9, 0, 2 * Math.PI); ctx.strokeStyle = "#ff3b30"; ctx.lineWidth = 2; ctx.stroke();
  }
  state.vehicles.forEach((u, index) => {
    const colour = PALETTE[index % PALETTE.length];
    const [cx, cy] = v.toCanvas(u.position[0], u.position[1]);
    if (u.path.length) {
      ctx.beginPath(); ctx.moveTo(cx, cy);
      for (const w of u.path) { const [px, py] = v.toCanvas(w[0], w[1]); ctx.lineTo(px, py); }
      ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.setLineDash([6, 4]); ctx.stroke(); ctx.setLineDash([]);
    }
    ctx.beginPath(); ctx.arc(cx, cy, 6, 0, 2 * Math.PI);
    ctx.fillStyle = u.status === "failed" ? "#222" : colour; ctx.fill();
    ctx.strokeStyle = u.status === "serving" ? "#4aa3ff" : u.status === "assigned" ? "#ffb347" : "#fff";
    ctx.lineWidth = 2; ctx.stroke();
    ctx.fillStyle = "#fff"; ctx.font = "11px system-ui"; ctx.textAlign = "left"; ctx.textBaseline = "middle";
    ctx.fillText(u.id + (u.status === "failed" ? " ✕" : ""), cx + 8, cy + 9);
  });
}

function fmt(x: number | null | undefined, digits = 2): string {
  return x === null || x === undefined ? "–" : x.toFixed(digits);
}

function drawChart() {
  const dpr = window.devicePixelRatio || 1;
  const rect = chart.getBoundingClientRect();
  chart.width = Math.round(rect.width * dpr); chart.height = Math.round(rect.height * dpr);
  const ctx = chart.getContext("2d")!;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, rect.width, rect.height);
  if (history.length < 2) { ctx.fillStyle = "#666"; ctx.fillText("no event served yet", 10, 20); return; }
  const t0 = history[0].t, t1 = history[history.length - 1].t;
  const top = Math.max(1, ...history.map((h) => h.p95)) * 1.1;
  const px = (t: number) => 30 + ((t - t0) / Math.max(1e-9, t1 - t0)) * (rect.width - 40);
  const py = (w: number) => rect.height - 16 - (w / top) * (rect.height - 26);
  ctx.strokeStyle = "#333"; ctx.fillStyle = "#888"; ctx.font = "10px system-ui";
  ctx.beginPath(); ctx.moveTo(30, py(0)); ctx.lineTo(rect.width - 10, py(0)); ctx.stroke();
  ctx.fillText(top.toFixed(1), 2, py(top) + 8); ctx.fillText("0", 2, py(0));
  ctx.fillText(`t = ${t0.toFixed(0)} … ${t1.toFixed(0)} s`, 30, rect.height - 3);
  for (const [key, colour] of [["mean", "#4aa3ff"], ["p95", "#ff7f0e"]] as const) {
    ctx.beginPath();
    history.forEach((h, k) => (k ? ctx.lineTo(px(h.t), py(h[key])) : ctx.moveTo(px(h.t), py(h[key]))));
    ctx.strokeStyle = colour; ctx.lineWidth = 1.5; ctx.stroke();
  }
  ctx.fillStyle = "#4aa3ff"; ctx.fillText("mean", rect.width - 70, 12);
  ctx.fillStyle = "#ff7f0e"; ctx.fillText("p95", rect.width - 35, 12);
}

function renderPanel() {
  if (!state) return;
  const m = state.metrics;
  $("metrics").innerHTML = [
    ["time (s)", fmt(state.time, 1)], ["speed", state.speed === 0 ? "max" : `×${state.speed}`],
    ["generated", m.generated], ["served", m.served], ["unserved", m.unserved], ["queued", m.queued],
    ["mean wait (s)", fmt(m.mean_waiting_time)], ["p95 wait (s)", fmt(m.p95_waiting_time)],
    ["min separation (m)", fmt(m.min_separation)], ["violations", m.separation_violations],
    ["distance flown (m)", fmt(m.distance_flown, 1)], ["real-time factor", fmt(m.real_time_factor, 1)],
  ].map(([k, val]) => `<div>${k}<span>${val ?? "–"}</span></div>`).join("");
  const body = $("fleet").querySelector("tbody")!;
  body.innerHTML = state.vehicles.map((u, index) =>
    `<tr><td style="color:${PALETTE[index % PALETTE.length]}">${u.id}</td><td class="status-${u.status}">${u.status}</td>` +
    `<td>${u.event >= 0 ? "#" + u.event : ""}</td><td class="num">${u.distance_flown.toFixed(1)}</td>` +
    `<td><button data-fail="${u.id}">${u.status === "failed" ? "restore" : "fail"}</button></td></tr>`).join("");
  $<HTMLButtonElement>("pause").textContent = state.paused ? "Resume" : "Pause";
  document.querySelectorAll<HTMLButtonElement>("#speeds button").forEach((b) =>
    b.classList.toggle("active", Number(b.dataset.speed) === state!.speed));
  if (state.error) statusLine.textContent = "simulation stopped: " + state.error;
}

function onScenario(s: ScenarioMsg) {
  scenario = s; regions = null; live = new LiveState(); regionImage = null; regionImageKey = ""; regionEdges = []; history = [];
  buildDemandImage(s);
  const levelSelect = $<HTMLSelectElement>("level");
  levelSelect.innerHTML = "";
  for (let k = 1; k <= Math.max(1, s.levels); ++k) levelSelect.add(new Option(`Z^${k}`, String(k)));
  level = Math.min(level, Math.max(1, s.levels)); levelSelect.value = String(level);
  const uavSelect = $<HTMLSelectElement>("uavs");
  uavSelect.innerHTML = "";
  for (let k = 1; k <= Math.min(9, s.fleet); ++k) uavSelect.add(new Option(String(k), String(k)));
  uavs = Math.min(uavs, s.fleet); uavSelect.value = String(uavs);
  const scenarioSelect = $<HTMLSelectElement>("scenario");
  scenarioSelect.innerHTML = "";
  for (const name of s.scenarios) scenarioSelect.add(new Option(name, name));
  const current = s.source.split("/").pop() ?? "";
  if (s.scenarios.includes(current)) scenarioSelect.value = current;
}

function onState(s: StateMsg) {
  state = s;
  for (const line of s.log) logLines.push(line);
  if (logLines.length > 300) logLines.splice(0, logLines.length - 300);
  if (s.log.length) { const log = $("log"); log.textContent = logLines.join("\n"); log.scrollTop = log.scrollHeight; }
  if (s.metrics.served && (!history.length || s.time - history[history.length - 1].t >= 0.5))
    history.push({ t: s.time, mean: s.metrics.mean_waiting_time ?? 0, p95: s.metrics.p95_waiting_time ?? 0 });
  // A placed event stops being drawn as pending once the state carries it.
  if (pending.length) pending.splice(0, pending.length);
  renderPanel();
}

function connect() {
  const ws = new WebSocket(withToken(`ws://${location.host}/ws`), ["eventfleet.v1"]);
  ws.onopen = () => { statusLine.dataset.connected = "true"; statusLine.textContent = "live"; };
  ws.onclose = () => { statusLine.dataset.connected = "false"; statusLine.textContent = "disconnected, retrying…"; setTimeout(connect, 1000); };
  ws.binaryType = "arraybuffer";
  // The regions come binary and are unpacked asynchronously: every message goes through one chain, so
  // that each is applied in the order it came.
  let chain = Promise.resolve();
  ws.onmessage = (message) => {
    chain = chain.then(async () => {
      const data = message.data instanceof ArrayBuffer ? await decodeRegions(message.data) : JSON.parse(message.data as string);
      if (data.type === "scenario") onScenario(data);
      else if (data.type === "regions" && scenario) {
        const held = regions ?? new LiveRegions();
        if (held.apply(data, scenario.cells[0] * scenario.cells[1])) { regions = held; regionImageKey = ""; }
      } else if (data.type === "live" && live.apply(data)) onState(live.view());
    }).catch((e) => console.error("eventfleet: a message the page cannot read", e));
  };
}

async function placeEvent(clientX: number, clientY: number) {
  if (!scenario) return;
  const rect = map.getBoundingClientRect();
  const [x, y] = view().toDomain(clientX - rect.left, clientY - rect.top);
  const position = scenario.dims === 1 ? [x] : scenario.dims === 2 ? [x, y] : [x, y, scenario.altitude];
  pending.push({ position: [x, y], uavs, until: performance.now() + 2000 });
  const reply = await api("POST", "/api/events", { position, uavs });
  statusLine.textContent = reply.status === 201 ? `event #${reply.json.id} placed (m = ${uavs})` : `event refused: ${reply.json?.error ?? reply.status}`;
  if (reply.status !== 201) pending.splice(0, pending.length);
}

function setup() {
  const speeds = $("speeds");
  for (const [label, value] of SPEEDS) {
    const b = document.createElement("button");
    b.textContent = label; b.dataset.speed = String(value);
    b.onclick = () => api("POST", "/api/control", { action: "speed", speed: value });
    speeds.appendChild(b);
  }
  $("pause").onclick = () => api("POST", "/api/control", { action: state?.paused ? "resume" : "pause" });
  $("reset").onclick = () => api("POST", "/api/control", { action: "reset" });
  $("load").onclick = async () => {
    const reply = await api("POST", "/api/control", { action: "load", scenario: $<HTMLSelectElement>("scenario").value });
    if (reply.status !== 200) statusLine.textContent = "load refused: " + (reply.json?.error ?? reply.status);
  };
  $<HTMLSelectElement>("level").onchange = (e) => { level = Number((e.target as HTMLSelectElement).value); };
  $<HTMLSelectElement>("uavs").onchange = (e) => { uavs = Number((e.target as HTMLSelectElement).value); };
  $("fleet").addEventListener("click", (e) => {
    const id = (e.target as HTMLElement).dataset?.fail;
    if (id) api("POST", "/api/control", { action: "fail", vehicle: id });
  });
  map.addEventListener("click", (e) => placeEvent(e.clientX, e.clientY));
  window.addEventListener("keydown", (e) => {
    if (e.key >= "1" && e.key <= "9" && scenario && Number(e.key) <= scenario.fleet) {
      uavs = Number(e.key); $<HTMLSelectElement>("uavs").value = e.key;
    }
  });
  const frame = () => { draw(); drawChart(); requestAnimationFrame(frame); };
  requestAnimationFrame(frame);
  connect();
  // For scripts and tests: where a domain point lies on the screen, and what the page last received.
  (window as any).eventfleet = {
    clientPoint(x: number, y: number) {
      const rect = map.getBoundingClientRect();
      const [cx, cy] = view().toCanvas(x, y);
      return { x: rect.left + cx, y: rect.top + cy };
    },
    ready: () => scenario !== null && state !== null,
    state: () => state,
    // The regions held: every block (complete), the owners of level 1 that are set, and the edges drawn.
    regions: () => regions && { complete: regions.complete, owned: regions.owners[0]?.filter((o) => o >= 0).length ?? 0, edges: regionEdges.length / 4 },
  };
}

setup();
