// SPDX-License-Identifier: Apache-2.0
// web.foxglove: Foxglove's own client library (@foxglove/ws-protocol, over `ws`) against
// torsion-web beside torsiond on the virtual gearbox. Every advertised channel is subscribed;
// every message must validate against its advertised JSON Schema, and the values must agree with
// what torsion-sub received over DDS for the same windows.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import * as h from "./harness.mjs";

const { FoxgloveClient } = h.npm("@foxglove/ws-protocol");
const WebSocket = h.npm("ws");
const Ajv2020 = h.npm("ajv/dist/2020").default;

const TOPICS = ["torsion/indicators/v1", "torsion/spectra/v1", "torsion/status/v1", "torsion/alarms/v1",
                "torsion/history/v1"];

function connect(url) {
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const state = { info: null, channels: new Map(), bySub: new Map(), messages: [], errors: [] };
  const ajv = new Ajv2020({ allErrors: false, strict: false });
  client.on("serverInfo", (info) => { state.info = info; });
  client.on("status", (s) => { if (s.level >= 2) state.errors.push(s.message); });
  client.on("advertise", (channels) => channels.forEach((c) => {
    const validate = ajv.compile(JSON.parse(c.schema));
    state.channels.set(c.id, { ...c, validate });
    state.bySub.set(client.subscribe(c.id), c.id);
  }));
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const channel = state.channels.get(state.bySub.get(subscriptionId));
    const body = JSON.parse(new TextDecoder().decode(data));
    state.messages.push({ topic: channel.topic, timestamp, body, valid: channel.validate(body),
                          why: channel.validate.errors });
  });
  return { client, state };
}

const of = (state, topic) => state.messages.filter((m) => m.topic === topic);

test("every advertised topic arrives, validates and agrees with torsion-sub", { timeout: 90_000 }, async () => {
  const dir = h.workDir("foxglove");
  const id = h.identity("fox");
  const config = h.writeConfig(dir, id);
  const daemon = h.startDaemon(dir, config);
  const sub = h.startSub(dir, id, "indicators");
  const web = await h.startWeb(dir, id, ["--history", config.historyPath]);
  const { client, state } = connect(`ws://127.0.0.1:${web.port}`);
  try {
    // The teach-in alarm comes with window 5; by then there are windows, spectra and status.
    await h.until(() => of(state, "torsion/alarms/v1").length >= 1 && of(state, "torsion/indicators/v1").length >= 4,
                  60, () => `received ${state.messages.length} messages`);
    assert.equal(state.info.name, "torsion-web");
    assert.deepEqual([...state.channels.values()].map((c) => c.topic).sort(), [...TOPICS].sort());
    for (const c of state.channels.values()) {
      assert.equal(c.encoding, "json");
      assert.equal(c.schemaEncoding, "jsonschema");
    }
    assert.deepEqual(state.errors, []);
    for (const m of state.messages) assert.ok(m.valid, `${m.topic}: ${JSON.stringify(m.why)}`);

    const indicators = of(state, "torsion/indicators/v1").map((m) => m.body);
    for (let i = 1; i < indicators.length; i++) assert.ok(indicators[i].window_index > indicators[i - 1].window_index);
    assert.ok(indicators.every((x) => x.channel === "carrier"));
    // The frame's timestamp is the DDS source timestamp the JSON carries (which JSON.parse reads
    // into a double: exact to ~256 ns at today's epoch, where the frame's u64 is exact).
    for (const m of of(state, "torsion/indicators/v1")) {
      assert.ok(Math.abs(Number(m.timestamp - BigInt(Math.round(m.body.source_ns)))) <= 512, `${m.timestamp}`);
    }

    checkAgainstSub(indicators, sub.samples);
    checkSpectra(of(state, "torsion/spectra/v1").map((m) => m.body), indicators);
    checkStatusAndAlarm(state);
    await checkHistory(client, state, indicators);
  } finally {
    client.close();
    assert.equal(await h.stop(web.child), 0, "torsion-web exits 0 on SIGTERM");
    await h.stop(sub.child);
    await h.stop(daemon);
  }
});

// Same windows, same fault frequencies: the bridge carries what DDS carried, unchanged.
function checkAgainstSub(indicators, subSamples) {
  let compared = 0;
  for (const w of indicators) {
    const s = subSamples.find((x) => x.window_index === w.window_index);
    if (!s) continue;
    compared++;
    assert.deepEqual(w.families, s.families, `families of window ${w.window_index}`);
    assert.equal(w.reference_speed_hz, s.reference_speed_hz);
    const f = h.publishedFrequencies(w);
    for (const name of ["inner_race", "outer_race", "ball", "cage"]) {
      assert.ok(Number.isFinite(f[name]) && f[name] > 0, `${name} of window ${w.window_index}: ${f[name]}`);
    }
    for (const fam of w.families.filter((x) => x.evaluated)) {
      assert.ok(Math.abs(fam.expected_hz - fam.expected_order * w.reference_speed_hz) < 1e-6 * fam.expected_hz,
                `${fam.family}: Hz = order x reference speed`);
    }
  }
  assert.ok(compared >= 3, `only ${compared} windows seen by both torsion-web and torsion-sub`);
}

function checkSpectra(spectra, indicators) {
  const kinds = new Set(spectra.map((s) => s.kind));
  assert.ok(kinds.has("envelope") && kinds.has("raw_ias"), `spectrum kinds ${[...kinds]}`);
  let matched = 0;
  for (const s of spectra) {
    assert.ok(s.magnitudes.length > 100 && s.order_resolution > 0);
    const w = indicators.find((x) => x.window_index === s.window_index);
    if (w) { matched++; assert.equal(s.reference_speed_hz, w.reference_speed_hz); }
  }
  assert.ok(matched >= 2);
}

function checkStatusAndAlarm(state) {
  const status = of(state, "torsion/status/v1").map((m) => m.body);
  assert.ok(status.length >= 2);
  const last = status[status.length - 1];
  assert.equal(last.sources[0].name, "sim0");
  assert.equal(last.channels[0].name, "carrier");
  assert.ok(last.published > status[0].published, "the daemon's published counter advances");
  const alarm = of(state, "torsion/alarms/v1")[0].body;
  assert.equal(alarm.event, "teach_in");
  assert.equal(alarm.state, "healthy");
  assert.equal(alarm.window_index, 5);
}

// Re-subscribing to the history replays the windows written so far: the same windows as live.
async function checkHistory(client, state, indicators) {
  const historyId = [...state.channels.values()].find((c) => c.topic === "torsion/history/v1").id;
  const oldSub = [...state.bySub.entries()].find(([, c]) => c === historyId)[0];
  await h.sleep(500);  // the history thread commits within ~50 ms of a window
  client.unsubscribe(oldSub);
  const before = of(state, "torsion/history/v1").length;
  state.bySub.set(client.subscribe(historyId), historyId);
  await h.until(() => of(state, "torsion/history/v1").length - before >= indicators.length, 10,
                () => `history rows: ${of(state, "torsion/history/v1").length - before}`);
  const rows = of(state, "torsion/history/v1").slice(before).map((m) => m.body);
  for (const w of indicators) {
    const r = rows.find((x) => x.resolution === "window" && x.window_index === w.window_index);
    assert.ok(r, `window ${w.window_index} in the history`);
    assert.equal(r.t_ns, w.window_end_ns);
    assert.ok(Math.abs(r.inner_race_score_db - w.diagnosis.scores_db.inner_race) < 1e-9);
  }
}

test("a token guards the page and the WebSocket, and foreign origins are refused", { timeout: 30_000 }, async () => {
  const dir = h.workDir("token");
  const token = "test-token-0123456789";
  const web = await h.startWeb(dir, h.identity("token"), ["--token", token]);
  try {
    assert.equal((await fetch(`${web.base}/`)).status, 401);
    assert.equal((await fetch(`${web.base}/?token=wrong-token-0123456789`)).status, 401);
    const page = await fetch(`${web.base}/?token=${token}`);
    assert.equal(page.status, 200);
    const cookie = page.headers.get("set-cookie").split(";")[0];
    assert.equal(cookie, `torsion_token=${token}`);
    assert.match(page.headers.get("content-security-policy"), /connect-src 'self'/);
    assert.equal((await fetch(`${web.base}/uPlot.iife.min.js`, { headers: { cookie } })).status, 200);
    assert.equal((await fetch(`${web.base}/app.js`, { headers: { authorization: `Bearer ${token}` } })).status, 200);
    assert.equal((await fetch(`${web.base}/../CMakeCache.txt?token=${token}`)).status, 404);
    const refused = (url, headers = {}, protocols = [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) => new Promise((resolve) => {
      const ws = new WebSocket(url, protocols, { headers });
      ws.on("unexpected-response", (_, res) => resolve(res.statusCode));
      ws.on("open", () => { ws.close(); resolve(101); });
      ws.on("error", () => {});
    });
    const ws = `ws://127.0.0.1:${web.port}`;
    assert.equal(await refused(ws), 401);
    assert.equal(await refused(`${ws}/?token=${token}`), 101);
    assert.equal(await refused(`${ws}/?token=${token}`, { origin: "http://evil.example" }), 403);
    assert.equal(await refused(`${ws}/?token=${token}`, { origin: `http://127.0.0.1:${web.port}` }), 101);
    assert.equal(await refused(`${ws}/?token=${token}`, {}, ["some.other.protocol"]), 400);
  } finally {
    assert.equal(await h.stop(web.child), 0);
  }
  const log = fs.readFileSync(path.join(dir, "torsion-web.log"), "utf8");
  assert.match(log, /refused origin http:\/\/evil\.example \(allow it with --allow-origin http:\/\/evil\.example\)/);
});
