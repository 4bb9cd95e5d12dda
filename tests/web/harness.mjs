// SPDX-License-Identifier: Apache-2.0
// What the node tests of torsion-web share: torsiond on the virtual gearbox (configs/torsiond.json
// with a short teach-in and an early fault), torsion-web beside it on a free port, torsion-sub as
// the independent witness of what DDS carried, and the npm packages of tools/torsion-web/web.
// Paths come from ctest's environment (tests/web/CMakeLists.txt). DDS domains 60..69.
import { spawn } from "node:child_process";
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";
import readline from "node:readline";

const env = (name) => {
  const v = process.env[name];
  if (!v) throw new Error(`environment variable ${name} is not set (run through ctest)`);
  return v;
};

export const npm = createRequire(path.join(env("TORSION_WEB_NODE_MODULES"), "noop.js"));

const children = [];
process.on("exit", () => children.forEach((c) => { if (c.exitCode === null) c.kill("SIGKILL"); }));

export function workDir(name) {
  const dir = path.join(env("TORSION_WEB_WORK_DIR"), name);
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  return dir;
}

// The DDS identity of this run: a domain of 60..69 and a partition of its own.
export function identity(name) {
  return { domain: 60 + (process.pid % 10), partition: `web-${name}-${process.pid}` };
}

// A teach-in of 5 windows (~9 s), the inner-race spall at 12 s, 2 confirming windows: the
// alarm healthy -> inner_race comes ~17 s after the start (tests/dds/test_persistence_e2e.cpp).
export function writeConfig(dir, id) {
  const doc = JSON.parse(fs.readFileSync(path.join(env("TORSION_SOURCE_DIR"), "configs/torsiond.json"), "utf8"));
  doc.plugin_dir = env("TORSION_PLUGIN_DIR");
  doc.state_dir = path.join(dir, "state");
  doc.status_period_s = 0.5;
  doc.log_level = "warn";
  doc.dds.domain_id = id.domain;
  doc.dds.partition = id.partition;
  doc.sources[0].options.faults[0].onset_s = 12;
  doc.channels[0].diagnosis = { baseline_windows: 5, hysteresis_windows: 2 };
  fs.mkdirSync(doc.state_dir, { recursive: true });
  const file = path.join(dir, "torsiond.json");
  fs.writeFileSync(file, JSON.stringify(doc, null, 2));
  return { file, historyPath: path.join(doc.state_dir, "history.sqlite") };
}

function start(exe, args, logFile) {
  const log = fs.openSync(logFile, "w");
  const child = spawn(exe, args, { stdio: ["ignore", "pipe", log] });
  children.push(child);
  return child;
}

export function startDaemon(dir, config) {
  return start(env("TORSIOND_EXE"), ["--config", config.file], path.join(dir, "torsiond.log"));
}

// torsion-web on a free port; resolves with its base URL once it listens.
export function startWeb(dir, id, extra = []) {
  const args = ["--port", "0", "--domain", String(id.domain), "--partition", id.partition, ...extra];
  const child = spawn(env("TORSION_WEB_EXE"), args, { stdio: ["ignore", "ignore", "pipe"] });
  children.push(child);
  const log = fs.createWriteStream(path.join(dir, "torsion-web.log"));
  return new Promise((resolve, reject) => {
    const lines = readline.createInterface({ input: child.stderr });
    lines.on("line", (line) => {
      log.write(line + "\n");
      const m = line.match(/serving (http:\/\/[0-9.]+:(\d+))\//);
      if (m) resolve({ child, base: m[1], port: Number(m[2]) });
    });
    child.on("exit", (code) => reject(new Error(`torsion-web exited ${code} before listening (${dir}/torsion-web.log)`)));
  });
}

// torsion-sub --json on the topic: every sample it prints, as they arrive.
export function startSub(dir, id, topic) {
  const child = start(env("TORSION_SUB_EXE"), ["--json", "--topic", topic, "--domain", String(id.domain),
                                                 "--partition", id.partition], path.join(dir, `sub-${topic}.log`));
  const samples = [];
  readline.createInterface({ input: child.stdout }).on("line", (l) => samples.push(JSON.parse(l)));
  return { child, samples };
}

export async function stop(child) {
  if (!child || child.exitCode !== null) return child?.exitCode;
  const done = new Promise((resolve) => child.on("exit", (code, signal) => resolve(code ?? signal)));
  child.kill("SIGTERM");
  return done;
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Polls `ready` every 100 ms until it returns a truthy value; throws `what` at the deadline.
export async function until(ready, seconds, what) {
  const deadline = Date.now() + seconds * 1000;
  for (;;) {
    const v = await ready();
    if (v) return v;
    if (Date.now() > deadline) throw new Error(`timed out after ${seconds} s: ${what()}`);
    await sleep(100);
  }
}

// The fault frequencies a window published: family -> expected_hz, of the evaluated families.
export function publishedFrequencies(indicators) {
  return Object.fromEntries(indicators.families.filter((f) => f.evaluated).map((f) => [f.family, f.expected_hz]));
}
