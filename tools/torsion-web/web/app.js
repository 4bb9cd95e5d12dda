// SPDX-License-Identifier: Apache-2.0
// torsion-web's page: a Foxglove WebSocket v1 client (subprotocol foxglove.websocket.v1) of the
// server that served it. It subscribes to every advertised channel and draws, per DDS channel, a
// health tile, trends, the envelope spectrum with the fault-frequency markers and the raw order
// spectrum; beside them the alarms and the daemon's status. window.torsion holds what is shown,
// for the browser test and for anyone at the console.
"use strict";

const FAMILY_LABELS = { inner_race: "BPFI\u1d9c", outer_race: "BPFO\u1d9c", ball: "BSF\u1d9c",
                        cage: "FTF\u1d9c", race_rotation: "f\u1d63" };
const FAMILY_ORDER = ["inner_race", "outer_race", "ball", "cage", "race_rotation"];
const HARMONICS = 3;
const torsion = { connected: false, channels: {}, alarms: [], status: null, nodes: {}, received: {} };
window.torsion = torsion;

function el(tag, attrs = {}, text) {
  const e = document.createElement(tag);
  Object.entries(attrs).forEach(([k, v]) => e.setAttribute(k, v));
  if (text !== undefined) e.textContent = text;
  return e;
}
const fmt = (v, digits = 2) => (typeof v === "number" && Number.isFinite(v) ? v.toFixed(digits) : "–");

// The card of one DDS channel, made on its first message.
function channel(name) {
  if (torsion.channels[name]) return torsion.channels[name];
  const card = el("section", { class: "card", id: `channel-${name}`, "data-channel": name });
  const head = el("div", { class: "card-head" });
  const tile = el("div", { class: "tile", "data-health": "unknown", "data-level": "cleared" });
  tile.append(el("h3", {}, name), el("div", { class: "state" }, "–"), el("div", { class: "detail" }, ""));
  const facts = el("div", { class: "facts" });
  const alarms = el("ol", { class: "channel-alarms" });
  head.append(tile, facts, alarms);
  const charts = el("div", { class: "charts" });
  card.append(head, charts);
  document.getElementById("channels").append(card);
  const box = (cls) => { const d = el("div", { class: `chart ${cls}` }); charts.append(d); return d; };
  const ch = {
    card, tile, facts, alarms, last: null, byWindow: new Map(), historyPoints: 0,
    scores: TorsionCharts.trend(box("scores"), "fault scores", ["inner race", "outer race", "ball"], "dB"),
    kurtosis: TorsionCharts.trend(box("kurtosis"), "kurtosis", ["raw", "after LP", "after MED"], "1"),
    speed: TorsionCharts.trend(box("speed"), "carrier speed", ["carrier"], "Hz", 6),
    envelope: TorsionCharts.spectrum(box("envelope"), "squared-envelope spectrum", "Hz", "(rad/s)\u00b2"),
    raw: TorsionCharts.spectrum(box("raw"), "order spectrum (raw IAS)", "order", "rad/s"),
    envelopeWindow: 0, rawWindow: 0,
  };
  torsion.channels[name] = ch;
  return ch;
}

function pushTrends(ch, t, scores, kurtosis, speedHz) {
  const added = ch.scores.push(t, scores);
  ch.kurtosis.push(t, kurtosis);
  ch.speed.push(t, [speedHz]);
  return added;
}

function onIndicators(m) {
  const ch = channel(m.channel);
  ch.last = m;
  ch.byWindow.set(m.window_index, m);
  if (ch.byWindow.size > 16) ch.byWindow.delete(ch.byWindow.keys().next().value);
  const d = m.diagnosis;
  pushTrends(ch, m.window_end_ns / 1e9, [d.scores_db.inner_race, d.scores_db.outer_race, d.scores_db.ball],
             [m.kurtosis.raw, m.kurtosis.lp, m.kurtosis.med], m.carrier_speed_hz);
  ch.tile.dataset.health = m.health;
  ch.tile.dataset.level = m.level;
  ch.tile.querySelector(".state").textContent = m.health.replace("_", " ");
  ch.tile.querySelector(".detail").textContent =
    `level ${m.level} · confidence ${fmt(d.confidence)} · window ${m.window_index}`;
  ch.facts.replaceChildren(...[
    ["diagnosis", `${d.state} (${fmt(d.confidence)})`], ["speed", `${fmt(m.carrier_speed_hz, 3)} Hz`],
    ["band", `${fmt(m.band.low_hz, 0)}–${fmt(m.band.high_hz, 0)} Hz`], ["latency", `${fmt(m.latency_ms, 0)} ms`],
    ["quality", m.quality.flags.join(", ") || "ok"], ["operating", m.operating_state.in_band ? "in band" : "out of band"],
  ].flatMap(([k, v]) => [el("span", {}, k), el("b", { "data-fact": k }, v), el("i")]));
}

// The fault frequencies published with window w (or the newest window when w's is gone).
function markers(ch, w) {
  const m = ch.byWindow.get(w) || ch.last;
  if (!m) return { window: 0, list: [] };
  const list = [];
  for (const f of m.families) {
    if (!f.evaluated || !(f.expected_hz > 0)) continue;
    for (let h = 1; h <= HARMONICS; h++) {
      list.push({ family: FAMILY_ORDER.indexOf(f.family), name: f.family, harmonic: h, hz: h * f.expected_hz,
                  label: `${h > 1 ? h + "\u00d7" : ""}${FAMILY_LABELS[f.family] || f.family}` });
    }
  }
  return { window: m.window_index, list };
}

function onSpectrum(m) {
  const ch = channel(m.channel);
  const n = m.magnitudes.length;
  if (m.kind === "envelope") {
    const xs = Array.from({ length: n }, (_, k) => (m.first_order + k * m.order_resolution) * m.reference_speed_hz);
    const mk = markers(ch, m.window_index);
    // Up to a little beyond the highest fundamental's third harmonic: where the lines are read.
    const top = Math.max(0, ...mk.list.filter((x) => x.harmonic === 1).map((x) => x.hz)) * (HARMONICS + 0.5);
    ch.envelope.set(xs, m.magnitudes, mk.list, top > 0 ? Math.min(top, xs[n - 1]) : undefined);
    ch.envelopeWindow = m.window_index;
    ch.markerWindow = mk.window;
    ch.card.querySelector(".envelope").dataset.window = m.window_index;
  } else {
    const xs = Array.from({ length: n }, (_, k) => m.first_order + k * m.order_resolution);
    ch.raw.set(xs, m.magnitudes, []);
    ch.rawWindow = m.window_index;
  }
}

function onAlarm(m) {
  if (torsion.alarms.some((a) => a.channel === m.channel && a.alarm_index === m.alarm_index &&
                                 a.timestamp_ns === m.timestamp_ns)) return;  // replayed after a reconnect
  torsion.alarms.push(m);
  const li = el("li", { "data-severity": m.severity, "data-state": m.state, "data-event": m.event,
                        "data-channel": m.channel });
  li.append(el("time", {}, new Date(m.timestamp_ns / 1e6).toISOString().replace("T", " ").slice(0, 19)),
            el("span", {}, m.message));
  document.getElementById("alarms").prepend(li);
  // The card keeps its channel's newest few; the list beside the cards has them all.
  const own = channel(m.channel).alarms;
  own.prepend(li.cloneNode(true));
  while (own.children.length > 4) own.lastChild.remove();
}

function table(headers, rows) {
  const t = el("table");
  t.append(el("tr"));
  headers.forEach((h) => t.rows[0].append(el("th", {}, h)));
  rows.forEach((r) => { const tr = el("tr"); r.forEach((c) => tr.append(el("td", {}, String(c)))); t.append(tr); });
  return t;
}
// Only the reasons that lost something: the daemon lists every reason it counts, mostly at 0.
const drops = (d) => Object.entries(d).filter(([, v]) => v > 0).map(([k, v]) => `${k} ${v}`).join(", ") || "none";

// One daemon's sources and channels; headed by its node name when several daemons publish.
function statusOf(m, headed) {
  return [
    ...(headed ? [el("h3", { "data-node": m.node }, m.node)] : []),
    el("h3", {}, "sources"),
    table(["source", "state", "rate Hz", "gaps", "drops"],
          m.sources.map((s) => [`${s.name} (${s.plugin})`, s.state, fmt(s.input_rate_hz, 0), s.gaps, drops(s.drops)])),
    el("h3", {}, "channels"),
    table(["channel", "state", "rate Hz", "ring", "windows", "drops", "baseline"],
          m.channels.map((c) => [c.name, c.state, fmt(c.input_rate_hz, 0), fmt(c.ring_fill),
                                 `${c.windows} (${c.windows_skipped} skipped)`, drops(c.drops), c.baseline.state]))];
}

// Status is keyed by node: each daemon on the partition keeps its own section.
function onStatus(m) {
  torsion.status = m;
  torsion.nodes[m.node] = m;
  const nodes = Object.values(torsion.nodes).sort((a, b) => a.node.localeCompare(b.node));
  document.getElementById("node").textContent = nodes.map((n) =>
    `${n.node} · up ${fmt(n.uptime_s, 0)} s · published ${n.published} · publish errors ${n.publish_errors}`).join("  |  ");
  document.getElementById("status").replaceChildren(...nodes.flatMap((n) => statusOf(n, nodes.length > 1)));
}

// A history row: one past window (or aged hour) of a channel's trends.
function onHistory(r) {
  if (r.resolution !== "window" && r.resolution !== "hour") return;
  const ch = channel(r.channel);
  if (pushTrends(ch, r.t_ns / 1e9, [r.inner_race_score_db, r.outer_race_score_db, r.ball_score_db],
                 [r.kurtosis_raw, r.kurtosis_lp, r.kurtosis_med], r.mean_speed_rad_s / (2 * Math.PI))) {
    ch.historyPoints++;
  }
}

const HANDLERS = { "torsion/indicators/v1": onIndicators, "torsion/spectra/v1": onSpectrum,
                   "torsion/status/v1": onStatus, "torsion/alarms/v1": onAlarm, "torsion/history/v1": onHistory };

function connect() {
  const token = new URLSearchParams(location.search).get("token");
  const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/` +
              (token ? `?token=${encodeURIComponent(token)}` : "");
  const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  const topics = new Map();  // subscription id -> topic (ids = channel ids)
  const state = document.getElementById("connection");
  ws.onopen = () => { torsion.connected = true; state.dataset.state = "open"; state.textContent = "live"; };
  ws.onclose = () => {
    torsion.connected = false; state.dataset.state = "closed"; state.textContent = "disconnected, retrying";
    setTimeout(connect, 2000);
  };
  ws.onmessage = (ev) => {
    if (typeof ev.data === "string") {
      const msg = JSON.parse(ev.data);
      if (msg.op === "advertise") {
        msg.channels.forEach((c) => topics.set(c.id, c.topic));
        // The history first (the server answers subscriptions in order): the oldest points come
        // first, and the windows the live topics repeat are already drawn.
        const ordered = [...msg.channels].sort((a, b) => (b.topic === "torsion/history/v1") - (a.topic === "torsion/history/v1"));
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: ordered.map((c) => ({ id: c.id, channelId: c.id })) }));
      } else if (msg.op === "status") {
        console.warn("torsion-web:", msg.message);
      }
      return;
    }
    const view = new DataView(ev.data);
    if (view.getUint8(0) !== 0x01) return;  // only Message Data is sent by this server
    const topic = topics.get(view.getUint32(1, true));
    const body = JSON.parse(new TextDecoder().decode(new Uint8Array(ev.data, 13)));
    torsion.received[topic] = (torsion.received[topic] || 0) + 1;
    if (HANDLERS[topic]) HANDLERS[topic](body);
  };
}

connect();
