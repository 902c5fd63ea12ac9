// biped view, tune_page.js: a tuning (the summary, the convergence plot, the
// Pareto plot with several objectives, the sortable history) and a
// comparison (benchmark.json's tables, sortable, and each campaign's section).
"use strict";

// A table whose columns are every key of its rows (objects), numbers and texts as they are.
BV.objectTable = function (rows, keys, onClick) {
  return new BV.Table({ rows: rows, onClick: onClick, max: 500, columns: keys.map(function (k) {
    var get = typeof k === "string" ? function (r) { return r[k]; } : k.get;
    var label = typeof k === "string" ? k : k.label;
    return { label: label, get: function (r) {
      var v = get(r);
      return typeof v === "boolean" ? (v ? "yes" : "no") : v;
    }, text: typeof k === "string" && rows.length && typeof rows[0][k] === "string", fmt: typeof k === "string" ? undefined : k.fmt,
             cls: function (v) { return v === "no" || (typeof v === "string" && v !== "completed" && label === "status") ? "bad" : ""; } };
  }) });
};

BV.renderTune = function (app, d) {
  var T = d.tune, H = T.history, rows = BV.rowsOf(H), objs = T.objectives || [];
  var sec = BV.section(app, "Tuning");
  var info = [["controller", T.controller], ["algorithm", T.algorithm], ["status", T.status],
              ["evaluations", BV.fmt(T.evaluations) + " of a budget of " + BV.fmt(T.budget)],
              ["robots", BV.fmt(T.robots) + " (robot seed " + BV.fmt(T.robot_seed) + ")"], ["optimiser seed", BV.fmt(T.seed)],
              ["objectives", objs.join(", ")], ["initial cost", BV.fmt(T.initial_cost)], ["best cost", BV.fmt(T.best_cost)],
              ["file", T.file || "-"]].map(function (r) { return [r[0], String(r[1]), ""]; });
  var params = BV.el("tbody");
  params.appendChild(BV.el("tr", {}, BV.el("th", { text: "parameter", class: "text" }), BV.el("th", { text: "range" }),
                           BV.el("th", { text: "initial" }), BV.el("th", { text: "best" })));
  (T.parameters || []).forEach(function (p) {
    params.appendChild(BV.el("tr", {}, BV.el("td", { text: p.key, class: "text" }),
      BV.el("td", { text: BV.fmt(p.min) + " \u2013 " + BV.fmt(p.max) + (p.scale ? " (" + p.scale + ")" : "") }),
      BV.el("td", { text: BV.fmt(((T.initial || {}).parameters || {})[p.key]) }),
      BV.el("td", { text: BV.fmt(((T.best || {}).parameters || {})[p.key]) })));
  });
  sec.appendChild(BV.el("div", { class: "row" }, BV.el("div", { class: "card" }, BV.metricsTable(info)),
                        BV.el("div", { class: "card" }, BV.el("table", { class: "data" }, params))));
  if (T.best_command) {
    sec.appendChild(BV.el("div", { class: "note" }, "The best gains: ", BV.link(T.best_yaml, "best.yaml"), "; rerun its robots with"));
    sec.appendChild(BV.command(T.best_command));
  }

  // Convergence: each feasible candidate's cost and the best so far.
  var cost = objs[0], feas = rows.filter(function (r) { return r.feasible === 1; });
  var infeasible = rows.length - feas.length;
  var cbox = BV.el("div", { class: "plot" });
  var psec = BV.section(app, "Convergence" + (objs.length > 1 ? " and the Pareto front" : ""));
  var grid = BV.el("div", { class: "plots" }, cbox);
  psec.appendChild(grid);
  var positive = rows.every(function (r) { return !(r.best_cost <= 0) && (r.feasible !== 1 || !(r[cost] <= 0)); });
  var data = [rows.map(function (r) { return r.evaluation; }),
              rows.map(function (r) { return r.feasible === 1 ? r[cost] : null; }),
              rows.map(function (r) { return r.best_cost; })];
  BV.convergence = BV.makePlot(cbox, { title: "cost per evaluation (" + cost + ")", height: 280,
    scales: { x: { time: false }, y: { distr: positive ? 3 : 1 } },
    series: [{ label: "evaluation" },
             { label: "feasible candidate", stroke: "#0072B2", width: 0, paths: function () { return null; },
               points: { show: true, size: 5, fill: "#0072B2" }, value: function (u, v) { return BV.fmt(v); } },
             { label: "best so far", stroke: "#D55E00", width: 2, paths: uPlot.paths.stepped({ align: 1 }),
               points: { show: false }, value: function (u, v) { return BV.fmt(v); } }],
    axes: [{ label: "evaluation" }, { label: cost, size: 70 }], cursor: { drag: { x: true, y: true, uni: 30 } } }, data);
  psec.appendChild(BV.el("div", { class: "note" }, infeasible + " of the " + rows.length + " evaluations broke a constraint " +
    "(penalised, not drawn); drag to zoom, double-click to zoom out. The data: ", BV.link(H.link, H.file),
    H.total > H.rows ? " (the first " + H.rows + " of " + H.total + " rows)" : ""));

  if (objs.length > 1) {
    var xs = BV.el("select", { "aria-label": "x objective" }), ys = BV.el("select", { "aria-label": "y objective" });
    objs.forEach(function (o, k) {
      xs.appendChild(BV.el("option", { value: o, text: o, selected: k === 0 ? "" : null }));
      ys.appendChild(BV.el("option", { value: o, text: o, selected: k === 1 ? "" : null }));
    });
    var pbox = BV.el("div", { class: "plot" });
    grid.appendChild(pbox);
    var front = T.pareto ? BV.rowsOf(T.pareto) : [];
    var pareto = null;
    var drawPareto = function () {
      var x = xs.value, y = ys.value;
      if (pareto) pareto.destroy();
      pbox.textContent = "";
      var fr = front.slice().sort(function (a, b) { return a[x] - b[x]; });
      pareto = BV.scatterPlot(pbox, { title: "feasible candidates and the non-dominated front", xlabel: x, ylabel: y,
        logx: true, logy: true, data: BV.scatterData([
          { x: feas.map(function (r) { return r[x]; }), y: feas.map(function (r) { return r[y]; }) },
          { x: fr.map(function (r) { return r[x]; }), y: fr.map(function (r) { return r[y]; }) }]),
        series: [{ label: "feasible", stroke: "rgba(90, 90, 90, 0.6)", size: 4 },
                 { label: "front (pareto.csv)", stroke: "#D55E00", line: true, size: 7 }] });
    };
    xs.addEventListener("change", drawPareto);
    ys.addEventListener("change", drawPareto);
    psec.appendChild(BV.el("div", { class: "note" }, "Pareto plot: x ", xs, " y ", ys,
      T.pareto ? BV.el("span", {}, " \u2014 the front: ", BV.link(T.pareto.link, T.pareto.file)) : " (no pareto.csv)"));
    drawPareto();
  }

  var hsec = BV.section(app, "Evaluations");
  hsec.appendChild(BV.el("div", { class: "note", text: "every evaluation of history.csv; click a header to sort, a row to mark it on the convergence plot" }));
  var t = new BV.Table({ rows: rows, max: 500, onClick: function (r) {
    t.highlight(r);
    var u = BV.convergence, y = r.feasible === 1 ? r[cost] : r.best_cost;
    u.setCursor({ left: u.valToPos(r.evaluation, "x"), top: u.valToPos(y, "y") });
  }, columns: H.columns.map(function (c) {
    return { label: c, get: function (r) { return r[c]; }, text: c === "why",
             fmt: c === "feasible" ? function (v) { return v ? "yes" : "no"; } : undefined,
             cls: c === "feasible" ? function (v) { return v ? "" : "bad"; } : undefined };
  }) });
  hsec.appendChild(t.el);
};

BV.renderCompare = function (app, d) {
  var C = d.compare;
  var sec = BV.section(app, "Benchmark");
  sec.appendChild(BV.el("div", { class: "note" }, "benchmark.json's rows (click a header to sort): ", BV.link(C.link, "benchmark.json"),
    C.markdown ? BV.el("span", {}, ", ", BV.link(C.markdown, "benchmark.md")) : null));
  if (C.rows.length) {
    sec.appendChild(BV.el("h3", { text: "Single step" }));
    sec.appendChild(BV.objectTable(C.rows, ["scenario", "controller", "kind", "mode", "status", "max_abs_error_rad", "rms_error_rad",
      "final_abs_error_rad", "ise_rad2s", "itae_rads2", "peak_torque_Nm", "chattering_Nm", "energy_J", "contact_valid",
      "swing_foot_clear"]).el);
  }
  if (C.walking_rows.length) {
    sec.appendChild(BV.el("h3", { text: "Walking" }));
    sec.appendChild(BV.objectTable(C.walking_rows, ["scenario", "controller", "kind", "reference", "uncertainty", "status", "steps",
      "distance_m", "mean_speed_mps", "contact_valid", "min_normal_force_N", "max_friction_ratio", "max_abs_y_late_rad",
      "max_abs_y_rad", "peak_torque_Nm", "chattering_Nm", "energy_J"]).el);
  }
  if (C.campaign_rows.length) {
    sec.appendChild(BV.el("h3", { text: "Campaigns" }));
    var metric = function (name, stat) {
      return { label: name + " " + stat, get: function (r) { var m = (r.metrics || {})[name]; return m ? m[stat] : null; } };
    };
    var first = C.campaign_rows[0].metrics ? Object.keys(C.campaign_rows[0].metrics)[0] : null;
    var cols = ["scenario", "controller", "metric_set", "runs", "completed",
      { label: "success", get: function (r) { return r.success ? r.success.fraction : null; },
        fmt: function (v) { return v === null || v === undefined ? "-" : (100 * v).toFixed(1) + " %"; } },
      { label: "Wilson 95 % low", get: function (r) { return r.success && r.success.wilson95 ? r.success.wilson95[0] : null; } },
      { label: "Wilson 95 % high", get: function (r) { return r.success && r.success.wilson95 ? r.success.wilson95[1] : null; } }];
    if (first) cols.push(metric(first, "p50"), metric(first, "p95"), metric(first, "max"));
    sec.appendChild(BV.objectTable(C.campaign_rows, cols).el);
  }
  (C.campaigns || []).forEach(function (c) {
    BV.renderCampaign(app, c);
    app.lastChild.appendChild(BV.el("div", { class: "note", text: "its folder: " + c.folder }));
  });
};
