// biped view, plots.js: uPlot charts for the page. Time plots share one cursor
// (uPlot's sync), one x zoom (drag to zoom, double-click to reset: every time
// plot follows) and a time marker that follows the animation; a click (not a
// drag) in a time plot moves the animation there. Also bar and scatter charts.
"use strict";

BV.Plots = {
  timed: [],      // the time plots: {u, marker}
  time: null,     // the animation's time, marked on every time plot
  onSeek: null,   // f(t): a click in a time plot
  zooming: false, // a zoom being passed on (not passed on again)
};

// Keeps a chart as wide as its container.
BV.fitWidth = function (u, box, height) {
  var w = Math.max(260, box.clientWidth - 10);
  if (Math.abs(u.width - w) > 2) u.setSize({ width: w, height: height });
};
window.addEventListener("resize", function () {
  BV.Plots.all = (BV.Plots.all || []).filter(function (p) { return p.u.root.isConnected; });
  BV.Plots.all.forEach(function (p) { BV.fitWidth(p.u, p.box, p.height); });
});

// Tick labels that keep small numbers (uPlot's default shows 1e-4 as "0").
BV.tickText = function (v) {
  if (v === 0) return "0";
  var a = Math.abs(v);
  if (a < 1e-3 || a >= 1e5) return v.toExponential(1).replace(/\.0e/, "e").replace("e+", "e");
  return String(Number(v.toPrecision(4)));
};
BV.ticks = function (u, splits) { return splits.map(function (v) { return v === null || v === undefined ? "" : BV.tickText(v); }); };

// A uPlot chart in box (its width), remembered for resizing; axes without their own labels get BV.ticks.
BV.makePlot = function (box, opts, data) {
  opts.axes = (opts.axes || [{}, {}]).map(function (a) { return a.values ? a : Object.assign({ values: BV.ticks }, a); });
  opts.width = Math.max(260, box.clientWidth - 10);
  opts.height = opts.height || 230;
  var u = new uPlot(opts, data, box);
  (BV.Plots.all = BV.Plots.all || []).push({ u: u, box: box, height: opts.height });
  return u;
};

// Vertical lines at `lines` (impacts) and shaded spans (double support), under the series.
BV.eventsPlugin = function (lines, spans) {
  return { hooks: { drawAxes: [function (u) {
    var ctx = u.ctx, b = u.bbox, x0 = u.scales.x.min, x1 = u.scales.x.max;
    ctx.save();
    ctx.beginPath();
    ctx.rect(b.left, b.top, b.width, b.height);
    ctx.clip();
    ctx.fillStyle = "rgba(0, 158, 115, 0.10)";
    (spans || []).forEach(function (s) {
      if (s[1] < x0 || s[0] > x1) return;
      var a = u.valToPos(s[0], "x", true), c = u.valToPos(s[1], "x", true);
      ctx.fillRect(a, b.top, Math.max(1, c - a), b.height);
    });
    ctx.strokeStyle = "rgba(90, 90, 90, 0.45)";
    ctx.setLineDash([3, 3]);
    ctx.lineWidth = 1;
    (lines || []).forEach(function (t) {
      if (t < x0 || t > x1) return;
      var x = Math.round(u.valToPos(t, "x", true)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(x, b.top);
      ctx.lineTo(x, b.top + b.height);
      ctx.stroke();
    });
    ctx.restore();
  }] } };
};

BV.placeMarker = function (p) {
  var t = BV.Plots.time, u = p.u;
  if (t === null || t < u.scales.x.min || t > u.scales.x.max) { p.marker.style.display = "none"; return; }
  p.marker.style.display = "block";
  p.marker.style.left = u.valToPos(t, "x") + "px";
};

BV.setPlotTime = function (t) {
  BV.Plots.time = t;
  BV.Plots.timed.forEach(BV.placeMarker);
};

// A time plot: tables = one [x, y...] per track (x increasing); series = their
// styles in the same order, flattened: {label, stroke, dash, width}.
BV.timePlot = function (box, o) {
  var data = o.tables.length === 1 ? o.tables[0] : uPlot.join(o.tables);
  var series = [{ label: "t (s)", value: function (u, v) { return v === null ? "-" : v.toFixed(4); } }];
  o.series.forEach(function (s) {
    series.push({ label: s.label, stroke: s.stroke, dash: s.dash, width: s.width || 1.4, spanGaps: true,
                  points: { show: false }, value: function (u, v) { return BV.fmt(v, 4); } });
  });
  var rec = { u: null, marker: null };
  var opts = {
    title: o.title, height: o.height || 230, series: series,
    scales: { x: { time: false }, y: o.logy ? { distr: 3 } : {} },
    axes: [{ label: o.xlabel || "t (s)" }, { label: o.ylabel, size: 62 }],
    legend: { live: true },
    cursor: { sync: { key: "bv-time", setSeries: false }, drag: { x: true, y: false } },
    plugins: [BV.eventsPlugin(o.impacts, o.spans)],
    hooks: {
      setScale: [function (u, key) {
        if (key !== "x") return;
        if (rec.marker) BV.placeMarker(rec);
        if (BV.Plots.zooming) return;
        BV.Plots.zooming = true;
        BV.Plots.timed.forEach(function (p) {
          if (p.u !== u && (p.u.scales.x.min !== u.scales.x.min || p.u.scales.x.max !== u.scales.x.max))
            p.u.setScale("x", { min: u.scales.x.min, max: u.scales.x.max });
        });
        BV.Plots.zooming = false;
      }],
      setSize: [function () { if (rec.marker) BV.placeMarker(rec); }],
    },
  };
  var u = BV.makePlot(box, opts, data);
  rec.u = u;
  rec.marker = BV.el("div", { class: "tmark" });
  u.over.appendChild(rec.marker);
  // The zoom of the plots already there.
  var first = BV.Plots.timed[0];
  BV.Plots.timed.push(rec);
  if (first && first.u.scales.x.min !== null) {
    BV.Plots.zooming = true;
    u.setScale("x", { min: first.u.scales.x.min, max: first.u.scales.x.max });
    BV.Plots.zooming = false;
  }
  BV.placeMarker(rec);
  // A click without a drag moves the animation to that time.
  var downX = null;
  u.over.addEventListener("mousedown", function (e) { downX = e.clientX; });
  u.over.addEventListener("mouseup", function (e) {
    if (downX !== null && Math.abs(e.clientX - downX) < 4 && BV.Plots.onSeek && u.cursor.left >= 0)
      BV.Plots.onSeek(u.posToVal(u.cursor.left, "x"));
    downX = null;
  });
  return u;
};

// Bars at x = 0..n-1 named by `names`; values in [0, 1] with [lo, hi] intervals drawn as whiskers.
BV.barPlot = function (box, o) {
  var xs = o.names.map(function (_, i) { return i; });
  var whiskers = { hooks: { draw: [function (u) {
    var ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = "#222";
    ctx.lineWidth = 1.5;
    (o.intervals || []).forEach(function (iv, i) {
      if (!iv || iv[0] === null) return;
      var x = u.valToPos(i, "x", true), a = u.valToPos(iv[0], "y", true), b = u.valToPos(iv[1], "y", true);
      ctx.beginPath();
      ctx.moveTo(x, a); ctx.lineTo(x, b);
      ctx.moveTo(x - 6, a); ctx.lineTo(x + 6, a);
      ctx.moveTo(x - 6, b); ctx.lineTo(x + 6, b);
      ctx.stroke();
    });
    ctx.restore();
  }] } };
  var opts = {
    title: o.title, height: o.height || 220,
    scales: { x: { time: false, range: [-0.6, o.names.length - 0.4] }, y: { range: [0, 1.05] } },
    series: [{ label: "controller", value: function (u, v) { return v === null ? "-" : o.names[v]; } },
             { label: o.label, fill: "rgba(0, 114, 178, 0.55)", stroke: "#0072B2", width: 1,
               paths: uPlot.paths.bars({ size: [0.55, 80] }), points: { show: false },
               value: function (u, v) { return BV.fmt(v, 3); } }],
    axes: [{ splits: function () { return xs; }, values: function (u, ticks) {
      return ticks.map(function (t) { return o.names[t] === undefined ? "" : o.names[t]; });
    } }, { label: o.ylabel }],
    cursor: { drag: { x: false, y: false } },
    plugins: [whiskers],
  };
  return BV.makePlot(box, opts, [xs, o.values]);
};

// Points (and optional lines) over a shared, sorted x: series {label, stroke, line, size}.
BV.scatterPlot = function (box, o) {
  var series = [{ label: o.xlabel, value: function (u, v) { return BV.fmt(v, 4); } }];
  o.series.forEach(function (s) {
    series.push({ label: s.label, stroke: s.stroke, width: s.line ? 1.5 : 0, spanGaps: true,
                  paths: s.line ? undefined : function () { return null; },
                  points: { show: true, size: s.size || 5, stroke: s.stroke, fill: s.fill || s.stroke },
                  value: function (u, v) { return BV.fmt(v, 4); } });
  });
  var opts = {
    title: o.title, height: o.height || 280, series: series,
    scales: { x: { time: false, distr: o.logx ? 3 : 1 }, y: { distr: o.logy ? 3 : 1 } },
    axes: [{ label: o.xlabel }, { label: o.ylabel, size: 70 }],
    cursor: { drag: { x: true, y: true, uni: 30 }, points: { size: 8 } },
    plugins: o.plugins || [],
  };
  return BV.makePlot(box, opts, o.data);
};

// Rows sorted by x, as the columns a scatter wants: [xs, ys of series 1, ...] (null where a row has no value).
BV.scatterData = function (groups) {
  var rows = [];
  groups.forEach(function (g, k) {
    for (var i = 0; i < g.x.length; i++)
      if (g.x[i] !== null && g.y[i] !== null && isFinite(g.x[i]) && isFinite(g.y[i])) rows.push([g.x[i], k, g.y[i]]);
  });
  rows.sort(function (a, b) { return a[0] - b[0]; });
  var data = [rows.map(function (r) { return r[0]; })];
  groups.forEach(function (g, k) { data.push(rows.map(function (r) { return r[1] === k ? r[2] : null; })); });
  return data;
};
