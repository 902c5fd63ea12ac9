// biped view, run_page.js: the page of a single step or a walk: the robot
// animated with its player, each controller's headline metrics, the linked
// plots (q against q_ref, e, tau, s, Upsilon against its estimate, the ground
// reaction) with the animation's time marked, and a walk's step table (a
// click on a step jumps there).
"use strict";

BV.jointNames = ["ankle", "stance knee", "stance hip", "swing hip", "swing knee"];

// Contiguous runs of ds = 1 as [t_start, t_end].
BV.dsSpans = function (tr) {
  var spans = [], start = null;
  if (!tr.ds) return spans;
  for (var i = 0; i < tr.ds.length; i++) {
    if (tr.ds[i] && start === null) start = tr.t[i];
    if (!tr.ds[i] && start !== null) { spans.push([start, tr.t[i]]); start = null; }
  }
  if (start !== null) spans.push([start, tr.t[tr.t.length - 1]]);
  return spans;
};

// The plots of one tab: [{title, ylabel, lines: [{track k, key, label, dash}], logy}]
BV.plotGroups = function (tracks, mu) {
  var has = function (key) { return tracks.some(function (tr) { return tr.series[key] !== undefined; }); };
  var joints = [1, 2, 3, 4], groups = [];
  var perJoint = function (name, title, unit, keys) {
    var plots = joints.map(function (j) {
      var lines = [];
      tracks.forEach(function (tr, k) {
        keys.forEach(function (key) {
          if (tr.series[key.key + j] !== undefined)
            lines.push({ k: k, key: key.key + j, label: tr.name + " " + key.label + j, dash: key.dash });
        });
      });
      return { title: title + j + " (" + BV.jointNames[j] + ")", ylabel: unit, lines: lines };
    });
    if (plots.some(function (p) { return p.lines.length; })) groups.push({ name: name, plots: plots });
  };
  perJoint("q vs q_ref", "q", "rad", [{ key: "q", label: "q" }, { key: "qd", label: "q_ref", dash: [6, 4] }]);
  perJoint("e", "e", "rad", [{ key: "e", label: "e" }]);
  perJoint("\u03C4 (torque)", "\u03C4", "N m", [{ key: "u", label: "\u03C4" }]);
  if (has("s1")) perJoint("s", "s", "rad/s", [{ key: "s", label: "s" }]);
  if (has("ups1") || has("ups_hat1"))
    perJoint("\u03A5 vs \u03A5\u0302", "\u03A5", "rad/s\u00B2",
             [{ key: "ups", label: "\u03A5" }, { key: "ups_hat", label: "\u03A5\u0302", dash: [6, 4] }]);
  var fy = [], fx = [];
  tracks.forEach(function (tr, k) {
    fy.push({ k: k, key: "grf_y", label: tr.name + " F_y" + (tr.series.front_grf_y ? " (rear)" : "") });
    if (tr.series.front_grf_y) fy.push({ k: k, key: "front_grf_y", label: tr.name + " F_y (front)", dash: [2, 2] });
    fx.push({ k: k, key: "grf_x", label: tr.name + " F_x" });
    fx.push({ k: k, key: "grf_y", scale: mu, label: tr.name + " +\u03BC F_y", dash: [6, 4], thin: true });
    fx.push({ k: k, key: "grf_y", scale: -mu, label: tr.name + " \u2212\u03BC F_y", dash: [6, 4], thin: true });
  });
  groups.push({ name: "ground reaction", plots: [
    { title: "normal force F_y (the ground pushes while F_y \u2265 0)", ylabel: "N", lines: fy },
    { title: "friction F_x inside \u00B1\u03BC F_y (\u03BC = " + mu + ")", ylabel: "N", lines: fx }] });
  return groups;
};

BV.buildPlot = function (box, spec, tracks, impacts, spans) {
  var tables = [], series = [];
  tracks.forEach(function (tr, k) {
    var lines = spec.lines.filter(function (l) { return l.k === k; });
    if (!lines.length) return;
    var table = [tr.tplot];
    lines.forEach(function (l) {
      var v = tr.series[l.key];
      table.push(l.scale ? v.map(function (x) { return x === null ? null : x * l.scale; }) : v);
      series.push({ label: l.label, stroke: BV.color(k), dash: l.dash, width: l.thin ? 1 : 1.5 });
    });
    tables.push(table);
  });
  if (!tables.length) return null;
  var box1 = BV.el("div", { class: "plot" });
  box.appendChild(box1);
  return BV.timePlot(box1, { title: spec.title, ylabel: spec.ylabel, tables: tables, series: series,
                             impacts: impacts, spans: spans });
};

BV.stepColumns = function (tr, all) {
  var cols = tr.steps.columns, flag = { impact_valid: 1, contact_valid: 1, scuffed: 0, double_support: 1,
                                        swap_touchdown: 0, liftoff_valid: 1, impulse_push: 1 };
  var rows = BV.rowsOf(tr.steps);
  var anyNonZero = function (c) { return rows.some(function (r) { return r[c] !== 0 && r[c] !== null; }); };
  var wanted = ["step", "t_start", "duration", "length", "speed", "impact_valid", "contact_valid", "min_normal_force",
                "max_friction_ratio", "max_e1", "max_e2", "max_e3", "max_e4", "rms_e1", "rms_e2", "rms_e3", "rms_e4",
                "corr1", "corr2", "corr3", "corr4", "double_support", "ds_duration", "liftoff_cause", "liftoff_valid"];
  var names = all ? cols : wanted.filter(function (c) {
    return cols.indexOf(c) >= 0 && (c.indexOf("corr") !== 0 || anyNonZero(c));
  });
  return names.map(function (c) {
    var col = { label: c, get: function (r) { return r[c]; }, text: c === "liftoff_cause" };
    if (c in flag) {
      col.fmt = function (v) { return v === null ? "-" : v ? "yes" : "no"; };
      col.cls = function (v) { return v === null ? "" : (v ? 1 : 0) === flag[c] ? "" : "bad"; };
    }
    return col;
  });
};

// The headline metrics: one row per metric, one column per controller.
BV.metricsByTrack = function (tracks) {
  var labels = [], cell = {};
  tracks.forEach(function (tr, k) {
    tr.metrics.forEach(function (m) {
      if (labels.indexOf(m[0]) < 0) labels.push(m[0]);
      cell[m[0] + "\u0000" + k] = m;
    });
  });
  var head = BV.el("tr", {}, BV.el("th", { class: "text", text: "" }));
  tracks.forEach(function (tr, k) {
    head.appendChild(BV.el("th", { class: "text" }, BV.el("span", { class: "swatch", style: { background: BV.color(k) } }),
                           tr.name + (tr.kind !== tr.name ? " (" + tr.kind + ")" : "")));
  });
  var body = BV.el("tbody");
  labels.forEach(function (l) {
    var tr = BV.el("tr", {}, BV.el("td", { class: "text", text: l }));
    tracks.forEach(function (_, k) {
      var m = cell[l + "\u0000" + k];
      tr.appendChild(BV.el("td", { class: "text " + (m ? m[2] : ""), text: m ? m[1] : "-" }));
    });
    body.appendChild(tr);
  });
  return BV.el("table", { class: "data metrics-table" }, BV.el("thead", {}, head), body);
};

BV.renderRun = function (app, d) {
  var R = d.robot, tracks = R.tracks;
  tracks.forEach(function (tr) {
    tr.tplot = BV.increasing(tr.t);
    tr.spans = BV.dsSpans(tr);
  });
  var t0 = Math.min.apply(null, tracks.map(function (tr) { return tr.t[0]; }));
  var t1 = Math.max.apply(null, tracks.map(function (tr) { return tr.t[tr.t.length - 1]; }));

  // The robot, its player and the metrics.
  var sec = BV.section(app, R.single_step ? "The step" : "The walk");
  var stage = BV.el("div", { class: "stage" });
  var canvas = BV.el("canvas", { class: "robot", id: "robot" });
  stage.appendChild(canvas);
  var side = BV.el("div", { class: "metrics" });
  sec.appendChild(BV.el("div", { class: "row" }, stage, side));
  var robot = new BV.Robot(canvas, tracks, R.mu, R.single_step);
  var chooser = null;
  if (tracks.length > 1) {
    chooser = BV.el("select", { "aria-label": "controller shown", on: { change: function () { choose(Number(chooser.value)); } } });
    tracks.forEach(function (tr, k) { chooser.appendChild(BV.el("option", { value: k, text: tr.name })); });
    side.appendChild(BV.el("div", {}, "robot in front: ", chooser));
  }
  side.appendChild(BV.el("div", { class: "card", style: { marginTop: "6px" } }, BV.metricsByTrack(tracks)));
  tracks.forEach(function (tr) {
    if (tr.reason) side.appendChild(BV.el("div", { class: "note" }, BV.el("b", { text: tr.name + ": " }), tr.reason));
  });
  stage.appendChild(BV.el("div", { class: "note", text:
    "The robot: " + R.figure + ". Arrows: the ground reaction (" + "green inside the friction cone |F_x| \u2264 \u03BC F_y, " +
    "\u03BC = " + R.mu + "; red where the ground would have to pull or the foot would slide)." +
    (R.single_step ? " One step: it ends at the swing foot's touchdown." : " Ticks on the timeline: impacts; green: double support.") }));

  var stepTable = null, stepRows = null;
  var onTime = function (t) {
    robot.draw(t);
    BV.setPlotTime(t);
    var tr = tracks[robot.main], i = robot.row(robot.main, t);
    BV.state = { t: t, row: i, track: robot.main, hip_x: tr.pos.hip[0][i], step: tr.step ? tr.step[i] : 0 };
    if (stepTable && tr.step) {
      var s = tr.step[i];
      stepTable.highlight(stepRows.filter(function (r) { return r.step === s; })[0] || null);
    }
  };
  var main = tracks[0];
  var player = new BV.Player(stage, { t0: t0, t1: t1, impacts: main.impacts, spans: main.spans, onTime: onTime });
  BV.player = player;
  BV.Plots.onSeek = function (t) { player.pause(); player.set(t); };

  // The plots, one tab per quantity, built when first shown.
  var psec = BV.section(app, "Plots");
  psec.appendChild(BV.el("div", { class: "note", text:
    "Drag across a plot to zoom (every plot follows), double-click to zoom out; a click moves the animation there. " +
    "Dashed: references and bounds" + (R.single_step ? "." : "; dotted verticals: impacts.") }));
  var tabs = BV.el("div", { class: "tabs" }), area = BV.el("div");
  psec.appendChild(tabs);
  psec.appendChild(area);
  var groups = BV.plotGroups(tracks, R.mu), built = {};
  var show = function (g) {
    Array.prototype.forEach.call(tabs.children, function (b) { b.classList.toggle("active", b.textContent === g.name); });
    Array.prototype.forEach.call(area.children, function (c) { c.hidden = c.dataset.group !== g.name; });
    if (built[g.name]) return;
    var grid = BV.el("div", { class: "plots" });
    grid.dataset.group = g.name;
    area.appendChild(grid);
    built[g.name] = true;
    g.plots.forEach(function (p) { BV.buildPlot(grid, p, tracks, tracks[robot.main].impacts, tracks[robot.main].spans); });
    BV.setPlotTime(player.t);
  };
  groups.forEach(function (g) { tabs.appendChild(BV.el("button", { text: g.name, on: { click: function () { show(g); } } })); });
  show(groups[0]);

  // A walk's steps: the table of the controller in front.
  var ssec = null;
  var renderSteps = function () {
    var tr = tracks[robot.main];
    if (!tr.steps) return;
    if (!ssec) ssec = BV.section(app, "Steps");
    ssec.textContent = "";
    ssec.appendChild(BV.el("h2", { text: "Steps of " + tr.name }));
    var allBox = BV.el("input", { type: "checkbox", on: { change: function () { build(allBox.checked); } } });
    ssec.appendChild(BV.el("div", { class: "note" }, "One row per finished step (" + tr.steps.rows + "); a click jumps to the step's start. ",
      BV.el("label", {}, allBox, " every column"), " \u2014 the file: ", BV.link(tr.steps.link, "steps.csv")));
    var holder = BV.el("div");
    ssec.appendChild(holder);
    var build = function (all) {
      stepRows = BV.rowsOf(tr.steps);
      stepTable = new BV.Table({ columns: BV.stepColumns(tr, all), rows: stepRows, max: 2000,
        onClick: function (r) { player.pause(); player.set(r.t_start + 1e-6); } });
      holder.textContent = "";
      holder.appendChild(stepTable.el);
      player.set(player.t);
    };
    build(false);
  };
  var choose = function (k) {
    robot.main = k;
    player.setImpacts(tracks[k].impacts, tracks[k].spans);
    renderSteps();
    player.set(player.t);
  };
  renderSteps();

  var nsec = BV.section(app, "Data");
  tracks.forEach(function (tr) { nsec.appendChild(BV.dataNote(tr.data)); });
  player.set(t0);
};
