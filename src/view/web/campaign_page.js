// biped view, campaign_page.js: a Monte Carlo campaign (also each campaign of
// a comparison): success rates by controller (summary.json, every sample),
// histograms of a metric (the samples shipped; a click on a bin lists its
// samples), the sample table, and for a clicked sample its metrics, sampled
// values and the command that reruns it (or a link to its run).
"use strict";

BV.histogram = function (values, edges) {
  var counts = new Array(edges.length - 1).fill(0);
  values.forEach(function (v) {
    if (v === null || !isFinite(v) || v < edges[0] || v > edges[edges.length - 1]) return;
    var k = Math.min(edges.length - 2, BV.bsearch(edges, v));
    counts[k]++;
  });
  return counts;
};

BV.binEdges = function (all, log, n) {
  var lo = Infinity, hi = -Infinity;
  all.forEach(function (v) { if (v !== null && isFinite(v) && (!log || v > 0)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } });
  if (!(lo <= hi)) return null;
  if (lo === hi) { lo = log ? lo / 1.5 : lo - 0.5; hi = log ? hi * 1.5 : hi + 0.5; }
  var edges = [];
  for (var i = 0; i <= n; i++)
    edges.push(log ? Math.pow(10, Math.log10(lo) + (Math.log10(hi) - Math.log10(lo)) * i / n) : lo + (hi - lo) * i / n);
  return edges;
};

// A fraction as a percentage with the digits that tell 99.96 % from 100 %.
BV.percent = function (v) {
  var p = 100 * v, d = p > 99 && p < 100 ? 2 : p > 0 && p < 1 ? 2 : 1;
  return p.toFixed(d);
};

BV.renderCampaign = function (app, c) {
  var S = c.samples, ctrls = S.controllers, nShown = S.shown;
  var sec = BV.section(app, "Campaign " + c.name);
  sec.appendChild(BV.el("div", { class: "note", text:
    "status " + c.status + "; " + BV.fmt(c.samples_done) + " samples of " + BV.fmt(c.runs) + " (seed " + BV.fmt(c.seed) + ", " +
    c.metric_set + " metrics" + (c.engine ? ", engine " + c.engine : "") + "); file " + (c.file || "?") }));

  // Success rates, over every sample (summary.json).
  var succ = c.controllers.map(function (e) {
    var s = e.success || {};
    return { name: e.name, runs: e.runs, completed: e.completed, failures: e.failures, count: s.count,
             fraction: s.fraction, lo: s.wilson95 ? s.wilson95[0] : null, hi: s.wilson95 ? s.wilson95[1] : null,
             contact: e.contact_valid_fraction, e: e };
  });
  var row = BV.el("div", { class: "row" });
  sec.appendChild(row);
  var st = new BV.Table({ scroll: false, rows: succ, columns: [
    { label: "controller", get: function (r) { return r.name; }, text: true },
    { label: "runs", get: function (r) { return r.runs; } },
    { label: "completed", get: function (r) { return r.completed; } },
    { label: "failures", get: function (r) { return r.failures; }, cls: function (v) { return v ? "bad" : ""; } },
    { label: "success", get: function (r) { return r.fraction; }, fmt: function (v, r) {
      return v === null || v === undefined ? "-" : (100 * v).toFixed(1) + " % (" + r.count + ")"; } },
    { label: "Wilson 95 %", get: function (r) { return r.lo; }, fmt: function (v, r) {
      return v === null ? "-" : BV.percent(r.lo) + " \u2013 " + BV.percent(r.hi) + " %"; } },
    { label: "contact valid", get: function (r) { return r.contact; }, fmt: function (v) {
      return v === null || v === undefined ? "-" : (100 * v).toFixed(1) + " %"; } }] });
  row.appendChild(BV.el("div", {}, st.el, BV.el("div", { class: "note", text:
    "success: " + ((c.controllers[0] || {}).success || {}).definition + " (over every sample, summary.json)" })));
  var barBox = BV.el("div", { class: "plot", style: { flex: "1 1 360px" } });
  row.appendChild(barBox);
  BV.barPlot(barBox, { title: "success rate by controller (Wilson 95 % interval)", names: succ.map(function (r) { return r.name; }),
                       values: succ.map(function (r) { return r.fraction === undefined ? null : r.fraction; }),
                       intervals: succ.map(function (r) { return [r.lo, r.hi]; }), label: "success", ylabel: "fraction" });
  if (c.distributions && c.distributions.length) {
    var dt = BV.el("tbody");
    c.distributions.forEach(function (x) { dt.appendChild(BV.el("tr", {}, BV.el("td", { text: x.path, class: "text" }),
                                                                BV.el("td", { text: x.distribution, class: "text" }))); });
    sec.appendChild(BV.el("details", {}, BV.el("summary", { text: "what is sampled (" + c.distributions.length + " values)" }),
                          BV.el("table", { class: "data" }, dt)));
  }

  // Histograms of one metric, completed runs only.
  var hsec = BV.el("div");
  sec.appendChild(BV.el("h3", { text: "Metrics" }));
  sec.appendChild(hsec);
  var sel = BV.el("select", { "aria-label": "metric" });
  var unitOf = function (m) { return m.unit && m.unit !== m.name ? " (" + m.unit + ")" : ""; };
  S.metrics.forEach(function (m, k) { sel.appendChild(BV.el("option", { value: k, text: m.name + unitOf(m) })); });
  // The first error metric first (a walking set starts with steps, which rarely differ).
  var firstError = S.metrics.findIndex(function (m) { return /error/.test(m.name); });
  if (firstError > 0) sel.value = String(firstError);
  var partial = S.shown < S.total;
  hsec.appendChild(BV.el("div", { class: "note" }, "metric ", sel, " \u2014 histograms of the completed runs of " +
    (partial ? "the first " + nShown + " of the " + S.total + " samples (the statistics table: every sample)" : "all " + nShown + " samples") +
    "; a click on a bin lists its samples. The data: ", BV.link(S.link, S.file)));
  var hrow = BV.el("div", { class: "row" });
  hsec.appendChild(hrow);
  var histBox = BV.el("div", { class: "plot", style: { flex: "1 1 480px" } }), statBox = BV.el("div");
  hrow.appendChild(histBox);
  hrow.appendChild(statBox);
  var edges = null, hist = null, filter = null;
  var values = function (ctrl, m) {
    var b = S.by_controller[ctrl];
    return b.metrics[m].map(function (v, i) { return b.status[i] === 0 ? v : null; });
  };
  var drawHist = function () {
    var m = Number(sel.value), info = S.metrics[m];
    var all = [];
    ctrls.forEach(function (ct) { all = all.concat(values(ct, m)); });
    edges = BV.binEdges(all, info.log, 30);
    histBox.textContent = "";
    if (hist) hist.destroy();
    hist = null;
    if (!edges) { histBox.appendChild(BV.el("div", { class: "note", text: "no completed run: nothing to draw" })); }
    else {
      var data = [edges];
      var series = [{ label: info.name, value: function (u, v) { return BV.fmt(v, 4); } }];
      ctrls.forEach(function (ct, k) {
        var h = BV.histogram(values(ct, m), edges);
        h.push(0);
        data.push(h);
        series.push({ label: ct, stroke: BV.color(k), fill: BV.color(k) + "33", width: 1.5,
                      paths: uPlot.paths.stepped({ align: 1 }), points: { show: false } });
      });
      hist = BV.makePlot(histBox, { title: info.name + " (completed runs)", height: 260, series: series,
        scales: { x: { time: false, distr: info.log ? 3 : 1 } }, axes: [{ label: info.name + unitOf(info) },
        { label: "samples" }], cursor: { drag: { x: false, y: false } } }, data);
      hist.over.addEventListener("click", function () {
        if (hist.cursor.left < 0) return;
        var x = hist.posToVal(hist.cursor.left, "x"), k = Math.min(edges.length - 2, BV.bsearch(edges, x));
        filter = { m: m, lo: edges[k], hi: edges[k + 1] };
        fillSamples();
      });
    }
    // Exact statistics over every sample, from summary.json.
    statBox.textContent = "";
    var rows = c.controllers.map(function (e) { return { name: e.name, s: (e.metrics || {})[info.name] || {} }; });
    var col = function (k) { return { label: k, get: function (r) { return r.s[k]; } }; };
    statBox.appendChild(new BV.Table({ scroll: false, rows: rows, columns: [
      { label: "controller", get: function (r) { return r.name; }, text: true },
      col("mean"), col("p5"), col("p50"), col("p95"), col("min"), col("max")] }).el);
    statBox.appendChild(BV.el("div", { class: "note", text: "over the completed runs of every sample (summary.json)" }));
    filter = null;
    fillSamples();
  };

  // The samples: the clicked bin's, the failed ones, or all.
  var detail = BV.el("div", { class: "card detail" });
  var which = BV.el("select", { "aria-label": "samples shown", on: { change: function () { filter = null; fillSamples(); } } });
  [["all", "all samples"], ["failed", "samples where a controller failed"]].forEach(function (o) {
    which.appendChild(BV.el("option", { value: o[0], text: o[1] }));
  });
  var filterNote = BV.el("span", { class: "note" });
  sec.appendChild(BV.el("h3", { text: "Samples" }));
  sec.appendChild(BV.el("div", { class: "note" }, "show ", which, " ", filterNote, " \u2014 a click on a row shows the sample"));
  var srow = BV.el("div", { class: "row" }), tableBox = BV.el("div");
  srow.appendChild(tableBox);
  srow.appendChild(detail);
  sec.appendChild(srow);
  detail.appendChild(BV.el("div", { class: "note", text: "no sample chosen" }));
  var table = null;
  var sampleRows = S.index.map(function (idx, i) { return { i: i, index: idx }; });
  var fillSamples = function () {
    var m = Number(sel.value);
    var rows = sampleRows.filter(function (r) {
      if (filter) return ctrls.some(function (ct) {
        var b = S.by_controller[ct], v = b.metrics[filter.m][r.i];
        return b.status[r.i] === 0 && v !== null && v >= filter.lo && v <= filter.hi;
      });
      if (which.value === "failed") return ctrls.some(function (ct) { return S.by_controller[ct].status[r.i] !== 0; });
      return true;
    });
    filterNote.textContent = filter ? "(in the bin " + BV.fmt(filter.lo) + " \u2013 " + BV.fmt(filter.hi) + " of " +
      S.metrics[filter.m].name + ": " + rows.length + ")" : "(" + rows.length + ")";
    var cols = [{ label: "sample", get: function (r) { return r.index; } }];
    ctrls.forEach(function (ct) {
      var b = S.by_controller[ct];
      cols.push({ label: ct, get: function (r) { return S.statuses[b.status[r.i]]; }, text: true,
                  cls: function (v) { return v === "completed" ? "" : "bad"; } });
      cols.push({ label: S.metrics[m].name, title: ct + ": " + S.metrics[m].name, get: function (r) { return b.metrics[m][r.i]; } });
    });
    table = new BV.Table({ rows: rows, columns: cols, max: 300, onClick: function (r) { showSample(r); } });
    tableBox.textContent = "";
    tableBox.appendChild(table.el);
  };
  var showSample = function (r) {
    table.highlight(r);
    detail.textContent = "";
    var K = String(r.index);
    detail.appendChild(BV.el("h3", { text: "sample " + K }));
    var tb = BV.el("tbody");
    var head = BV.el("tr", {}, BV.el("th", { text: "metric", class: "text" }));
    ctrls.forEach(function (ct) { head.appendChild(BV.el("th", { text: ct })); });
    var addRow = function (label, f) {
      var tr = BV.el("tr", {}, BV.el("td", { text: label, class: "text" }));
      ctrls.forEach(function (ct) { var v = f(S.by_controller[ct]); tr.appendChild(BV.el("td", { text: v[0], class: v[1] || "" })); });
      tb.appendChild(tr);
    };
    addRow("status", function (b) { var s = S.statuses[b.status[r.i]]; return [s, s === "completed" ? "ok" : "bad"]; });
    addRow("contact valid", function (b) { return [b.contact_valid[r.i] ? "yes" : "no", b.contact_valid[r.i] ? "" : "bad"]; });
    S.metrics.forEach(function (mi, k) { addRow(mi.name, function (b) { return [BV.fmt(b.metrics[k][r.i])]; }); });
    detail.appendChild(BV.el("table", { class: "data" }, BV.el("thead", {}, head), tb));
    ctrls.forEach(function (ct) {
      var why = S.by_controller[ct].reason[K];
      if (why) detail.appendChild(BV.el("div", { class: "note" }, BV.el("b", { text: ct + ": " }), why));
    });
    if (S.values) {
      var vt = BV.el("tbody");
      S.paths.forEach(function (p, k) { vt.appendChild(BV.el("tr", {}, BV.el("td", { text: p, class: "text" }),
                                                             BV.el("td", { text: BV.fmt(S.values[k][r.i], 6) }))); });
      detail.appendChild(BV.el("details", {}, BV.el("summary", { text: "its sampled values" }), BV.el("table", { class: "data" }, vt)));
    }
    var run = c.sample_runs && c.sample_runs[K];
    if (run) detail.appendChild(BV.el("div", {}, "its run: ", BV.link(run, run.indexOf("view.html") >= 0 ? "view it" : "its folder")));
    detail.appendChild(BV.el("div", { class: "note", text: "rerun it as a normal run (CSVs, summary.json), then `biped view` that folder:" }));
    detail.appendChild(BV.command(c.command.replace(/\{K\}/g, K)));
    BV.state = Object.assign(BV.state || {}, { sample: r.index });
  };
  sel.addEventListener("change", drawHist);
  drawHist();
};
