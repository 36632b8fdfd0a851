// The page's copy of the live state and of the regions, kept from the server's messages: a whole one,
// then the differences that follow it (src/server/live_state_coding.hpp, regions_coding.hpp). What it
// hands the drawing is the state document the page drew before the feed was coded this way.

// (A value the server could not give as a finite number comes as null, as in /api/state.)
export interface Vehicle { id: string; position: number[]; status: string; event: number; path: number[][]; distance_flown: number }
export interface EventItem {
  id: number; position: number[]; uavs: number; served: boolean; time: number; vehicles: string[];
  done: boolean; rejected: boolean; waiting_time: number | null; reason?: string; source?: string;
}
export interface StateMsg {
  type: "state"; generation: number; time: number; paused: boolean; speed: number; finished: boolean; error?: string;
  vehicles: Vehicle[]; events: EventItem[]; log: string[];
  metrics: Record<string, number | null>;
}

const STATUS: Record<string, string> = { f: "free", a: "assigned", s: "serving", x: "failed" };

// Millimetres to metres: k / 1000 is the very double that the server's rounding to the millimetre prints.
const metres = (mm: number | null): number => (mm === null ? null : mm / 1000) as number;

function points(flat: (number | null)[]): number[][] {
  const out: number[][] = [];
  for (let k = 0; k + 2 < flat.length; k += 3) out.push([metres(flat[k]), metres(flat[k + 1]), metres(flat[k + 2])]);
  return out;
}

export class LiveState {
  seq = 0;  // the tick held, 0 for none
  private ids: string[] = [];
  private position: (number | null)[] = [];
  private distance: (number | null)[] = [];
  private status: string[] = [];
  private event: number[] = [];
  private paths: number[][][] = [];
  private events = new Map<number, EventItem>();
  private head: any = null;

  // Applies one "live" message; false for a difference from a tick it does not hold (then it waits for
  // the next whole one, which the server sends to a client that missed a tick).
  apply(msg: any): boolean {
    if (msg.full) {
      this.ids = msg.ids.slice();
      this.position = msg.position.slice();
      this.distance = msg.distance.slice();
      this.status = Array.from(msg.status as string, (c) => STATUS[c] ?? "free");
      this.event = msg.event.slice();
      this.paths = msg.paths.map(points);
      this.events = new Map();
      for (const e of msg.events) this.events.set(e.id, e);
    } else {
      if (this.seq === 0 || msg.base !== this.seq) return false;
      const dp: number[] = msg.position, dd: number[] = msg.distance;
      for (let k = 0; k < dp.length; ++k) this.position[k] = (this.position[k] as number) + dp[k];
      for (let k = 0; k < dd.length; ++k) this.distance[k] = (this.distance[k] as number) + dd[k];
      for (let k = 0; k + 1 < msg.status.length; k += 2) this.status[msg.status[k]] = STATUS[msg.status[k + 1]] ?? "free";
      for (let k = 0; k + 1 < msg.event.length; k += 2) this.event[msg.event[k]] = msg.event[k + 1];
      for (let k = 0; k + 1 < msg.paths.length; k += 2) this.paths[msg.paths[k]] = points(msg.paths[k + 1]);
      for (let k = 0; k + 1 < msg.path_left.length; k += 2) {
        const i = msg.path_left[k], left = msg.path_left[k + 1];
        this.paths[i] = this.paths[i].slice(this.paths[i].length - left);
      }
      // An event that ended is sent once more, then dropped; a rejected one stays on the map.
      for (const e of msg.events as EventItem[]) {
        if (e.done && !e.rejected) this.events.delete(e.id);
        else this.events.set(e.id, e);
      }
    }
    this.seq = msg.seq;
    this.head = msg;
    return true;
  }

  // The state as the page draws it (vehicles in fleet order, the events it shows in id order).
  view(): StateMsg {
    const h = this.head;
    const vehicles: Vehicle[] = this.ids.map((id, i) => ({
      id, position: [metres(this.position[3 * i]), metres(this.position[3 * i + 1]), metres(this.position[3 * i + 2])],
      status: this.status[i], event: this.event[i], path: this.paths[i], distance_flown: metres(this.distance[i]),
    }));
    const state: StateMsg = {
      type: "state", generation: h.generation, time: h.time, paused: h.paused, speed: h.speed, finished: h.finished,
      vehicles, events: [...this.events.values()].sort((a, b) => a.id - b.id), log: h.log, metrics: h.metrics,
    };
    if (h.error !== undefined) state.error = h.error;
    return state;
  }
}

// Run-length pairs (value, count) into `size` cells (-1 past the end).
export function decodeRuns(runs: number[], size: number): Int32Array {
  const out = new Int32Array(size).fill(-1);
  let k = 0;
  for (let r = 0; r + 1 < runs.length; r += 2) {
    const value = runs[r], count = runs[r + 1];
    for (let n = 0; n < count && k < size; ++n) out[k++] = value;
  }
  return out;
}

// A regions message as it arrives (binary, src/server/regions_coding.hpp): the head's length (4 bytes,
// little endian), the head (JSON), then the blocks, a JSON array packed with raw deflate.
export async function decodeRegions(data: ArrayBuffer | Uint8Array): Promise<any> {
  const bytes = data instanceof Uint8Array ? data : new Uint8Array(data);
  if (bytes.length < 4) throw new Error("regions message shorter than its head's length");
  const n = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(0, true);
  if (4 + n > bytes.length) throw new Error("regions head beyond the message");
  const msg = JSON.parse(new TextDecoder().decode(bytes.subarray(4, 4 + n)));
  const packed = new Blob([bytes.subarray(4 + n)]).stream().pipeThrough(new DecompressionStream("deflate-raw"));
  msg.blocks = JSON.parse(await new Response(packed).text());
  return msg;
}

export class LiveRegions {
  version = -1;    // the frame regions' version, once every block is held (-1: not yet)
  seq = 0;         // the coder's change number of the last message
  changes = 0;     // messages applied (the image is redrawn when this moves)
  complete = false;  // every block is held as it is at change `seq`
  owners: Int32Array[] = [];

  // A "regions" message: blocks of the map slice, whole ("w": owner, count runs) or the cells that
  // changed since this page was last sent the block ("d": skip, count, owner runs, where owner -2 or -3
  // is the owner of the cell just before or just after the run). False for a message
  // that does not fit the cells it names.
  apply(msg: any, size: number): boolean {
    if (msg.type !== "regions" || msg.cells[0] * msg.cells[1] !== size) return false;
    if (this.owners.length !== msg.levels || this.owners.some((o) => o.length !== size))
      this.owners = Array.from({ length: msg.levels }, () => new Int32Array(size).fill(-1));
    for (const block of msg.blocks) {
      const start: number = block.s, end = Math.min(size, start + msg.block);
      const whole = block.w !== undefined;
      const levels: number[][] = whole ? block.w : block.d;
      if (levels.length !== this.owners.length) return false;
      levels.forEach((runs, m) => {
        const cells = this.owners[m];
        let k = start;
        if (whole) {
          for (let r = 0; r + 1 < runs.length; r += 2) { cells.fill(runs[r], k, Math.min(end, k + runs[r + 1])); k += runs[r + 1]; }
        } else {
          for (let r = 0; r + 2 < runs.length; r += 3) {
            k += runs[r];
            // -2 and -3: the owner of the (unchanged) cell just before or just after the run.
            const owner = runs[r + 2] === -2 ? cells[k - 1] : runs[r + 2] === -3 ? cells[k + runs[r + 1]] : runs[r + 2];
            cells.fill(owner, k, Math.min(end, k + runs[r + 1]));
            k += runs[r + 1];
          }
        }
      });
    }
    this.seq = msg.seq;
    this.complete = msg.pending === 0;
    this.version = this.complete ? msg.version : -1;
    ++this.changes;
    return true;
  }
}
