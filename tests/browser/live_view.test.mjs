// herd view during a lockstep open_field run, in Chromium: the shown simulated time grows, the
// sheepdog's drawn position moves, the phase text and the drawn bodies are the world's (its
// trajectory.csv at the shown time), and after the end the page turns to the replay. Saves a
// screenshot of the live page (README: docs/img/view_live.png).
import { args, browser, check, deadline, finish, readTrajectory, sleep, start, waitFor } from "./lib.mjs";
import { join } from "node:path";

deadline(300);
const a = args("herd", "source", "work", "domain");
const b = await browser();
const view = start([a.herd, "view", "--domain", a.domain, "--port", "0"]);
const url = await waitFor(view, /herd view: (http:\/\/127\.0\.0\.1:\d+\/)/, 30);
if (!check(url, `herd view prints its URL (${view.output.trim()})`)) finish();
await b.page.goto(url[1]);
await b.page.waitForFunction(() => window.herdView && window.herdView.mode() === "live", null, { timeout: 15000 });

const dir = join(a.work, "run");
const run = start([a.herd, "run", "--transport", "udp", join(a.source, "scenarios/open_field.yaml"), "--domain", a.domain, "--out", dir,
                   "--mode", "lockstep", "--no-plot"]);
// The page keeps what it showed, frame by frame (window.herdView.history()); polling here as
// well would see only a few frames of a lockstep run, which is over in seconds.
let screenshot = null;
while (run.exitCode === null && run.signalCode === null) {
  const t = await b.page.evaluate(() => window.herdView.drawn()?.t ?? -1);
  if (!screenshot && t > 15) {
    screenshot = join(a.work, "view_live.png");
    await b.page.screenshot({ path: screenshot });
  }
  await sleep(20);
}
const code = await run.exited;
check(code === 0, `herd run reached the goal (exit ${code})`);
const traj = readTrajectory(join(dir, "trajectory.csv"));
const byTick = new Map(traj.rows.map((r) => [Math.round(r.t * 100), r]));

const samples = (await b.page.evaluate(() => window.herdView.history()))
  .filter((h) => h.mode === "live" && h.drawn)
  .map((h) => ({ t: parseFloat(h.time), phase: h.phase, drawn: h.drawn }));
const times = [...new Set(samples.map((s) => s.t))];
console.log(`${samples.length} frames shown live, ${times.length} distinct times, ${times[0]} .. ${times[times.length - 1]} s`);
check(times.length >= 5, "the page showed at least 5 different simulated times during the run");
check(samples.every((s, k) => k === 0 || s.t >= samples[k - 1].t), "the shown simulated time never went back");
check(times.length > 1 && times[times.length - 1] > times[0] + 5, "the shown simulated time increased by more than 5 s");
const moved = Math.max(...samples.map((s) => Math.hypot(s.drawn.dog.px - samples[0].drawn.dog.px, s.drawn.dog.py - samples[0].drawn.dog.py)));
check(moved > 10, `the sheepdog's drawn position changed (by up to ${moved.toFixed(0)} px)`);
let phaseOk = 0, bodiesOk = 0;
for (const s of samples) {
  const row = byTick.get(Math.round(s.t * 100));
  if (!row) continue;
  if (row.phase === s.phase) ++phaseOk;
  const d = s.drawn;
  if (Math.abs(d.dog.x - row.dog[0]) < 1e-5 && Math.abs(d.dog.y - row.dog[1]) < 1e-5 &&
      d.sheep.every((q) => Math.abs(q.x - row.sheep[q.id][0]) < 1e-5 && Math.abs(q.y - row.sheep[q.id][1]) < 1e-5)) ++bodiesOk;
}
check(phaseOk === samples.length, `the phase text matched the world's (trajectory.csv) at every shown time (${phaseOk}/${samples.length})`);
check(bodiesOk === samples.length, `the drawn sheepdog and sheep were the world's at every shown time (${bodiesOk}/${samples.length})`);
check(new Set(samples.map((s) => s.phase)).size >= 2, `the phase text changed during the run (${[...new Set(samples.map((s) => s.phase))].join(", ")})`);
check(screenshot !== null, `a screenshot of the live page: ${screenshot}`);

const last = traj.rows[traj.rows.length - 1];
const replayed = await b.page.waitForFunction(() => window.herdView.mode() === "replay", null, { timeout: 20000 })
  .then(() => true, () => false);
check(replayed, "after the end the page turned to the replay of the run's files");
if (replayed) {
  const end = await b.page.evaluate(() => parseFloat(document.getElementById("sim-time").textContent));
  check(Math.abs(end - last.t) < 0.006, `the replay starts at the run's last tick (${end} s, trajectory.csv ends at ${last.t} s)`);
}
check(b.errors.length === 0, `no page errors, no request off this machine ${b.errors.join("; ")}`);
await b.close();
view.kill("SIGINT");
const viewCode = await view.exited;
check(viewCode === 0, `herd view ended on SIGINT with exit 0 (${viewCode})`);
finish();
