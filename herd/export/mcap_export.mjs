// Writes one herd run as an MCAP file that Foxglove opens without plugins, with @mcap/core.
// Input: the run as JSON (what `herd export` hands over: herd::run_json). Channels, all JSON:
//   /map        foxglove.SceneUpdate, once: obstacles, eps margins, A* path, waypoints, start, goal
//   /formation  foxglove.SceneUpdate per sampled tick: sheep, edges, sheepdog, c_F
//   /tracks     foxglove.SceneUpdate TRACK_HZ times per simulated second: the c_F and sheepdog
//               tracks so far (apart, so that the file stays small)
//   /metrics    herd.Metrics per sampled tick: distortion, c_F to goal, phase, waypoint
//   /links      herd.Links per sampled tick: command round trips and losses since the last sample
//   /events     foxglove.Log, one per line of events.log
// Times are simulated time (log time = t in ns). Usage:
//   node mcap_export.mjs --in RUN.json --out FILE.mcap --rate HZ
import { McapWriter } from "@mcap/core";
import { FileHandleWritable } from "@mcap/nodejs";
import { open, readFile } from "node:fs/promises";
import { createRequire } from "node:module";

// Foxglove's own JSON schemas; the package has no ESM entry for them.
const { SceneUpdate, Log } = createRequire(import.meta.url)("@foxglove/schemas/jsonschema");

const TRACK_POINTS = 400;  // a track is redrawn in every message: keep it short
const TRACK_HZ = 2;
const FRAME = "world";

function fail(message) {
  console.error(`mcap_export: ${message}`);
  process.exit(2);
}

function args(argv) {
  const out = {};
  for (let i = 2; i < argv.length; i += 2) {
    if (!["--in", "--out", "--rate"].includes(argv[i]) || i + 1 >= argv.length) fail(`unknown or incomplete argument ${argv[i]}`);
    out[argv[i].slice(2)] = argv[i + 1];
  }
  if (!out.in || !out.out) fail("usage: mcap_export.mjs --in RUN.json --out FILE.mcap [--rate HZ]");
  out.rate = Number(out.rate ?? 30);
  if (!(out.rate > 0)) fail(`--rate must be a positive number, not ${out.rate}`);
  return out;
}

/// Rows to write at `rate` Hz of simulated time: every stride-th row, and always the last.
function sampled_rows(n, dt, rate) {
  const stride = Math.max(1, Math.round(1 / (rate * dt)));
  const rows = [];
  for (let r = 0; r < n; r += stride) rows.push(r);
  if (rows[rows.length - 1] !== n - 1) rows.push(n - 1);
  return rows;
}

const ns = (t) => BigInt(Math.round(t * 1e9));
const stamp = (t) => {
  const n = Math.round(t * 1e9);
  return { sec: Math.floor(n / 1e9), nsec: n % 1e9 };
};
const rgba = (r, g, b, a = 1) => ({ r, g, b, a });
const pose = (x, y, z = 0) => ({ position: { x, y, z }, orientation: { x: 0, y: 0, z: 0, w: 1 } });
const point = ([x, y], z = 0) => ({ x, y, z });

const BLACK = rgba(0, 0, 0), GREY = rgba(0.82, 0.82, 0.82), PATH = rgba(0.33, 0.33, 0.33);
const DOG = rgba(0.12, 0.37, 0.75), SHEEP = rgba(0.85, 0.45, 0.05), EDGE = rgba(0.54, 0.29, 0.03);
const LOST = rgba(0.84, 0.15, 0.16);

function entity(id, t, parts) {
  return {
    timestamp: stamp(t), frame_id: FRAME, id, lifetime: { sec: 0, nsec: 0 }, frame_locked: false, metadata: [],
    arrows: [], cubes: [], spheres: [], cylinders: [], lines: [], triangles: [], texts: [], models: [], ...parts,
  };
}

function line(type, points, color, thickness) {
  return { type, pose: pose(0, 0), thickness, scale_invariant: false, points, color, colors: [], indices: [] };
}

function cube(x, y, l, w, h, z, color) {
  return { pose: pose(x + l / 2, y + w / 2, z + h / 2), size: { x: l, y: w, z: h }, color };
}

function sphere([x, y], d, color) {
  return { pose: pose(x, y, d / 2), size: { x: d, y: d, z: d }, color };
}

function map_entity(plan) {
  const eps = plan.eps;
  const [ax, ay, al, aw] = plan.arena;
  const cubes = [];
  // The grey margins of trajectory.png: every obstacle grown by eps, and a band along the arena's edge.
  for (const [x, y, l, w] of [[ax, ay, al, eps], [ax, ay + aw - eps, al, eps], [ax, ay, eps, aw], [ax + al - eps, ay, eps, aw]])
    cubes.push(cube(x, y, l, w, 0.01, 0, GREY));
  for (const [x, y, l, w] of plan.obstacles) cubes.push(cube(x - eps, y - eps, l + 2 * eps, w + 2 * eps, 0.01, 0, GREY));
  for (const [x, y, l, w] of plan.obstacles) cubes.push(cube(x, y, l, w, 0.3, 0, BLACK));
  const arena = [[ax, ay], [ax + al, ay], [ax + al, ay + aw], [ax, ay + aw]].map((p) => point(p, 0.02));
  const lines = [line(1, arena, BLACK, 0.03), line(0, plan.path.map((p) => point(p, 0.03)), PATH, 0.03)];
  for (const [x, y] of plan.waypoints) {
    const h = 0.12;
    lines.push(line(1, [[x - h, y - h], [x + h, y - h], [x + h, y + h], [x - h, y + h]].map((p) => point(p, 0.04)), BLACK, 0.025));
  }
  const spheres = [sphere(plan.start, 0.25, rgba(0.17, 0.63, 0.17)), sphere(plan.goal, 0.3, rgba(0.84, 0.15, 0.16))];
  return entity("map", 0, { cubes, lines, spheres });
}

function track(points, upto) {
  const step = Math.max(1, Math.ceil((upto + 1) / TRACK_POINTS));
  const out = [];
  for (let r = 0; r <= upto; r += step) out.push(point(points[r], 0.02));
  out.push(point(points[upto], 0.02));
  return out;
}

function lost_at(events) {
  // "agent lost: sheep-3 (...)" / "agent back: sheep-3 (...)" on the simulated clock
  return events
    .map((e) => ({ t: e.t, m: /^agent (lost|back): (\S+)/.exec(e.text) }))
    .filter((e) => e.m)
    .map((e) => ({ t: e.t, lost: e.m[1] === "lost", name: e.m[2] }));
}

function formation_entity(run, r, edges, changes) {
  const tr = run.trajectory;
  const t = tr.t[r];
  const down = new Set();
  for (const c of changes) if (c.t <= t) (c.lost ? down.add(c.name) : down.delete(c.name));
  const spheres = [], texts = [];
  for (const id of tr.sheep_ids) {
    const p = tr.sheep[String(id)][r];
    spheres.push(sphere(p, 0.2, down.has(`sheep-${id}`) ? LOST : SHEEP));
  }
  spheres.push(sphere(tr.dog[r], 0.22, down.has("sheepdog") ? LOST : DOG));
  const segments = [];
  for (const [i, j] of edges) segments.push(point(tr.sheep[String(i)][r], 0.1), point(tr.sheep[String(j)][r], 0.1));
  const cross = 0.12, [cx, cy] = tr.c_F[r];
  const lines = [
    line(2, segments, EDGE, 0.03),
    line(2, [point([cx - cross, cy], 0.1), point([cx + cross, cy], 0.1), point([cx, cy - cross], 0.1), point([cx, cy + cross], 0.1)], BLACK, 0.03),
  ];
  texts.push({ pose: pose(tr.dog[r][0], tr.dog[r][1], 0.5), billboard: true, font_size: 14, scale_invariant: true, color: DOG,
               text: `${tr.phase[r]} | waypoint ${tr.waypoint[r]}` });
  return entity("formation", t, { spheres, lines, texts });
}

function tracks_entity(tr, r) {
  return entity("tracks", tr.t[r], { lines: [line(0, track(tr.c_F, r), BLACK, 0.04), line(0, track(tr.dog, r), DOG, 0.02)] });
}

const METRICS_SCHEMA = {
  title: "herd.Metrics", type: "object",
  properties: {
    timestamp: { type: "object", properties: { sec: { type: "integer" }, nsec: { type: "integer" } } },
    tick: { type: "integer", description: "world tick" },
    t: { type: "number", description: "simulated time, s" },
    distortion: { type: "number", description: "largest edge distortion |d - d_ij| / d_ij" },
    c_F_to_goal_m: { type: "number", description: "distance of c_F to the goal, m" },
    phase: { type: "string", description: "positioning, pushing, done or stalled" },
    pushing: { type: "integer", description: "1 while the sheepdog pushes, for plots" },
    waypoint: { type: "integer", description: "index of the waypoint p_d" },
  },
};
const LINKS_SCHEMA = {
  title: "herd.Links", type: "object",
  properties: {
    timestamp: { type: "object", properties: { sec: { type: "integer" }, nsec: { type: "integer" } } },
    tick: { type: "integer", description: "world tick of this sample; the counts cover the ticks since the last one" },
    rtt_max_us: { type: "number", description: "largest command round trip, us" },
    rtt_mean_us: { type: "number", description: "mean command round trip, us" },
    commands_answered: { type: "integer" },
    commands_late: { type: "integer" },
    commands_lost: { type: "integer" },
    loss_ratio: { type: "number", description: "lost / (answered + late + lost)" },
  },
};

function level_of(text) {
  if (/^(agent lost|liveliness: .* lost|startup timeout|rejected)/.test(text)) return 4;  // ERROR
  if (/^(missed|contact|fault injected|agent back)/.test(text)) return 3;               // WARNING
  return 2;                                                                             // INFO
}

function flat(prefix, value, out) {
  if (value !== null && typeof value === "object" && !Array.isArray(value))
    for (const [k, v] of Object.entries(value)) flat(prefix ? `${prefix}.${k}` : k, v, out);
  else out.set(prefix, typeof value === "string" ? value : JSON.stringify(value));
  return out;
}

async function read_run(path) {
  try {
    return JSON.parse(await readFile(path, "utf8"));
  } catch (e) {
    fail(`${path}: ${e.message}`);
  }
}

/// An MCAP writer on path with every channel registered, and add(channel, t, message) numbering
/// each channel's messages from 1.
async function open_writer(path) {
  const handle = await open(path, "w");
  const writer = new McapWriter({ writable: new FileHandleWritable(handle), useStatistics: true, useChunks: true,
                                  useChunkIndex: true, useMessageIndex: true, useSummaryOffsets: true });
  await writer.start({ profile: "", library: "herd mcap_export (@mcap/core)" });
  const enc = new TextEncoder();
  const json = (v) => enc.encode(JSON.stringify(v));
  const schema = async (s) => writer.registerSchema({ name: s.title, encoding: "jsonschema", data: json(s) });
  const channel = async (topic, schemaId) =>
    writer.registerChannel({ topic, schemaId, messageEncoding: "json", metadata: new Map() });
  const scene = await schema(SceneUpdate);
  const ch = {
    map: await channel("/map", scene),
    formation: await channel("/formation", scene),
    tracks: await channel("/tracks", scene),
    metrics: await channel("/metrics", await schema(METRICS_SCHEMA)),
    links: await channel("/links", await schema(LINKS_SCHEMA)),
    events: await channel("/events", await schema(Log)),
  };
  const seq = new Map();
  const add = async (channelId, t, message) => {
    const sequence = (seq.get(channelId) ?? 0) + 1;
    seq.set(channelId, sequence);
    await writer.addMessage({ channelId, sequence, logTime: ns(t), publishTime: ns(t), data: json(message) });
  };
  return { handle, writer, ch, add };
}

function log_message(e) {
  return { timestamp: stamp(e.t), level: level_of(e.text), message: e.text, name: "world", file: "events.log", line: e.line };
}

function metrics_message(tr, r, goal) {
  const t = tr.t[r];
  const [cx, cy] = tr.c_F[r];
  return {
    timestamp: stamp(t), tick: r, t, distortion: tr.distortion[r], c_F_to_goal_m: Math.hypot(cx - goal[0], cy - goal[1]),
    phase: tr.phase[r], pushing: tr.phase[r] === "pushing" ? 1 : 0, waypoint: tr.waypoint[r],
  };
}

/// The command links over the ticks after previous up to r: latency.csv's rows summed.
function links_message(L, latency, previous, r, t) {
  let answered = 0, late = 0, lost = 0, rtt_max = 0, rtt_sum = 0;
  for (let tick = previous + 1; tick <= r; ++tick) {
    const k = latency.get(tick);
    if (k === undefined) continue;
    answered += L.answered[k]; late += L.late[k]; lost += L.lost[k];
    rtt_max = Math.max(rtt_max, L.rtt_max_us[k]);
    rtt_sum += L.rtt_mean_us[k] * (L.answered[k] + L.late[k]);
  }
  const total = answered + late + lost;
  return {
    timestamp: stamp(t), tick: r, rtt_max_us: rtt_max, rtt_mean_us: answered + late ? rtt_sum / (answered + late) : 0,
    commands_answered: answered, commands_late: late, commands_lost: lost, loss_ratio: total ? lost / total : 0,
  };
}

/// Every sampled row's messages, with the foxglove.Log lines in time order among the samples so
/// the file stays sorted by log time.
async function write_samples(out, run, rows, { edges, changes, goal, latency }) {
  const { ch, add } = out;
  const tr = run.trajectory;
  const n = tr.t.length;
  const log = run.events.map((e, k) => ({ t: e.t, text: e.text, line: k + 1 })).sort((x, y) => x.t - y.t);
  let next_log = 0;
  let previous = -1;
  let next_track = tr.t[0];
  for (const r of rows) {
    const t = tr.t[r];
    while (next_log < log.length && log[next_log].t <= t) {
      const e = log[next_log++];
      await add(ch.events, e.t, log_message(e));
    }
    await add(ch.formation, t, { deletions: [], entities: [formation_entity(run, r, edges, changes)] });
    if (t >= next_track - 1e-9 || r === n - 1) {
      await add(ch.tracks, t, { deletions: [], entities: [tracks_entity(tr, r)] });
      next_track = t + 1 / TRACK_HZ;
    }
    await add(ch.metrics, t, metrics_message(tr, r, goal));
    await add(ch.links, t, links_message(run.latency, latency, previous, r, t));
    previous = r;
  }
  while (next_log < log.length) {
    const e = log[next_log++];
    await add(ch.events, e.t, log_message(e));
  }
}

async function main() {
  const a = args(process.argv);
  const run = await read_run(a.in);
  const tr = run.trajectory;
  const n = tr.t.length;
  const dt = n > 1 ? tr.t[1] - tr.t[0] : 0.01;
  const rows = sampled_rows(n, dt, a.rate);
  const index = {  // before the output opens, so a run missing one of these leaves no file
    edges: run.plan.edges,
    changes: lost_at(run.events),
    goal: run.plan.goal,
    latency: new Map(run.latency.tick.map((tick, k) => [tick, k])),
  };

  const out = await open_writer(a.out);
  const { writer, handle } = out;
  await out.add(out.ch.map, tr.t[0], { deletions: [], entities: [map_entity(run.plan)] });
  await write_samples(out, run, rows, index);
  if (run.summary) await writer.addMetadata({ name: "summary", metadata: flat("", run.summary, new Map()) });
  await writer.addMetadata({ name: "run", metadata: new Map([["dir", run.dir], ["rate_hz", String(a.rate)], ["scenario", String(run.plan.scenario ?? "")]]) });
  await writer.end();
  await handle.close();
  console.log(`${a.out}: ${rows.length} samples of ${n} ticks, ${run.events.length} events`);
}

await main();
