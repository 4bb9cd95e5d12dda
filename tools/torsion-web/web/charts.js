// SPDX-License-Identifier: Apache-2.0
// The dashboard's charts on uPlot (served by torsion-web from its own folder): live trends with a
// time axis, and spectra with labelled vertical markers at the published fault frequencies.
"use strict";

const TorsionCharts = (() => {
  const COLORS = ["#1565c0", "#c62828", "#2e7d32", "#6a1b9a", "#ef6c00"];
  const MAX_POINTS = 5000;  // per trend: ~2 h of 1.5 s windows
  const WIDTH = 440, HEIGHT = 180;

  // Trend: time (s since the epoch) against one series per name; points kept sorted by time
  // so the history rows and the live windows can arrive in any order, each time once.
  function trend(container, title, names, unit, digits) {
    const data = [[], ...names.map(() => [])];
    const plot = new uPlot({
      title, width: WIDTH, height: HEIGHT,
      scales: { x: { time: true } },
      series: [{}, ...names.map((n, i) => ({ label: n, stroke: COLORS[i % COLORS.length], width: 1.5,
                                             spanGaps: true }))],
      axes: [{}, { label: unit, size: 60, values: digits === undefined ? undefined
                                         : (u, vals) => vals.map((v) => v.toFixed(digits)) }],
    }, data, container);
    function push(t, values) {
      const xs = data[0];
      let i = xs.length;
      while (i > 0 && xs[i - 1] > t) i--;
      if (i > 0 && xs[i - 1] === t) return false;  // already have this window (history and live)
      xs.splice(i, 0, t);
      values.forEach((v, k) => data[k + 1].splice(i, 0, Number.isFinite(v) ? v : null));
      if (xs.length > MAX_POINTS) data.forEach((s) => s.shift());
      plot.setData(data);
      return true;
    }
    return { push, points: () => data[0].length, plot };
  }

  // Draws each marker as a dashed vertical line with its label at the top of the plot.
  function markerPlugin(state) {
    return { hooks: { draw: [(u) => {
      const ctx = u.ctx;
      ctx.save();
      ctx.font = `${10 * devicePixelRatio}px system-ui, sans-serif`;
      state.markers.forEach((m, i) => {
        if (m.hz < u.scales.x.min || m.hz > u.scales.x.max) return;
        const x = Math.round(u.valToPos(m.hz, "x", true));
        ctx.strokeStyle = ctx.fillStyle = COLORS[m.family % COLORS.length];
        ctx.setLineDash([4, 3]);
        ctx.beginPath();
        ctx.moveTo(x, u.bbox.top);
        ctx.lineTo(x, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.fillText(m.label, x + 2, u.bbox.top + 12 * devicePixelRatio * (1 + (i % 3)));
      });
      ctx.restore();
    }] } };
  }

  // Spectrum: magnitudes against x (Hz or orders), with optional markers (Hz in x's unit).
  function spectrum(container, title, xLabel, yLabel) {
    const state = { markers: [] };
    const plot = new uPlot({
      title, width: WIDTH, height: HEIGHT,
      scales: { x: { time: false } },
      series: [{ label: xLabel }, { label: yLabel, stroke: COLORS[0], width: 1 }],
      axes: [{ label: xLabel }, { label: yLabel }],
      plugins: [markerPlugin(state)],
    }, [[], []], container);
    function set(xs, ys, markers, xMax) {
      state.markers = markers || [];
      plot.setData([xs, ys]);
      plot.setScale("x", { min: xs.length ? xs[0] : 0, max: xMax || (xs.length ? xs[xs.length - 1] : 1) });
    }
    return { set, plot, markers: () => state.markers };
  }

  return { trend, spectrum };
})();
