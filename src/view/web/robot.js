// biped view, robot.js: the robot drawn on a canvas at time t: ground,
// footprints, the stick figure of every track (the chosen one solid, the
// others faint), the ground reaction at each foot in contact as an arrow
// inside its friction cone (red when the cone is left or the ground pulls),
// impacts flashed and double support marked.
"use strict";

BV.Robot = function (canvas, tracks, mu, singleStep) {
  this.canvas = canvas;
  this.tracks = tracks;
  this.mu = mu;
  this.singleStep = singleStep;
  this.main = 0;
  this.lastRow = [];
  // Metres of arrow per newton: the typical (median) stance force, about the robot's weight, is 0.35 m long.
  var fy = tracks[0].series.grf_y.filter(function (v) { return v !== null && isFinite(v); })
    .map(Math.abs).sort(function (a, b) { return a - b; });
  this.forceScale = 0.35 / Math.max(1, fy.length ? fy[fy.length >> 1] : 300);
  this.forceText = [];
};

// The row shown at time t for track k (the latest at or before t).
BV.Robot.prototype.row = function (k, t) { return BV.bsearch(this.tracks[k].t, t); };

// The canvas's CSS size is read once and again only when it changes (a ResizeObserver):
// reading it at every frame would force a layout of the whole page per frame.
BV.Robot.prototype.resize = function () {
  var self = this, c = this.canvas, r = window.devicePixelRatio || 1;
  if (!this.cssSize) {
    this.cssSize = { w: c.clientWidth, h: c.clientHeight };
    if (window.ResizeObserver)
      new ResizeObserver(function () {
        self.cssSize = { w: c.clientWidth, h: c.clientHeight };
        if (self.lastT !== undefined) self.draw(self.lastT);
      }).observe(c);
    else window.addEventListener("resize", function () { self.cssSize = null; });
  }
  var w = Math.max(200, this.cssSize.w), h = Math.max(150, this.cssSize.h);
  if (c.width !== Math.round(w * r) || c.height !== Math.round(h * r)) {
    c.width = Math.round(w * r);
    c.height = Math.round(h * r);
  }
  return { w: w, h: h, r: r };
};

BV.Robot.prototype.point = function (tr, name, i) {
  var p = tr.pos[name];
  return [p[0][i], p[1][i]];
};

// Is the stance contact violated by this force (the ground pulls, or the foot would slide)?
BV.Robot.prototype.violated = function (fx, fy) {
  return fy < 0 || Math.abs(fx) > this.mu * fy + 1e-9;
};

BV.Robot.prototype.draw = function (t) {
  this.lastT = t;
  var self = this, size = this.resize(), ctx = this.canvas.getContext("2d");
  var main = this.tracks[this.main], mi = this.row(this.main, t);
  var hip = this.point(main, "hip", mi);
  // Metres to pixels: the robot (about 1.2 m tall) fills 3/4 of the height; the view follows the hip.
  var s = Math.min(size.h * 0.72 / 1.25, size.w / 2.2);
  var groundY = size.h - 34;
  var cx = this.singleStep ? size.w * 0.5 - s * 0.05 : size.w * 0.5 - s * hip[0];
  var X = function (x) { return cx + s * x; }, Y = function (y) { return groundY - s * y; };
  ctx.setTransform(size.r, 0, 0, size.r, 0, 0);
  ctx.clearRect(0, 0, size.w, size.h);

  // Ground, with ticks every 10 cm that move under the walker.
  ctx.strokeStyle = "#6b7280";
  ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(0, groundY); ctx.lineTo(size.w, groundY); ctx.stroke();
  ctx.lineWidth = 1;
  ctx.fillStyle = "#6b7280";
  ctx.font = "11px system-ui, sans-serif";
  var x0 = (0 - cx) / s, x1 = (size.w - cx) / s;
  for (var g = Math.floor(x0 * 10) / 10; g <= x1; g += 0.1) {
    var gx = X(g), major = Math.abs(Math.round(g * 2) - g * 2) < 1e-6;
    ctx.beginPath(); ctx.moveTo(gx, groundY); ctx.lineTo(gx - 6, groundY + (major ? 9 : 5)); ctx.stroke();
    if (major) ctx.fillText(g.toFixed(1) + " m", gx + 2, groundY + 22);
  }

  // Footprints of the chosen track: where its stance foot has been, up to now.
  ctx.fillStyle = "rgba(180, 35, 24, 0.55)";
  if (!main.prints) {  // [first row, x] of every place the stance foot was planted
    var sf = main.pos.stance_foot[0], last = null;
    main.prints = [];
    for (var i = 0; i < sf.length; i++)
      if (last === null || Math.abs(sf[i] - last) > 1e-6) main.prints.push([i, last = sf[i]]);
  }
  main.prints.forEach(function (p) { if (p[0] <= mi) ctx.fillRect(X(p[1]) - 7, groundY - 2, 14, 4); });

  // The others faint, then the chosen one.
  this.tracks.forEach(function (tr, k) { if (k !== self.main) self.drawRobot(ctx, tr, self.row(k, t), X, Y, k, 0.25); });
  this.drawRobot(ctx, main, mi, X, Y, this.main, 1);
  this.drawForces(ctx, main, mi, X, Y);
  this.drawImpact(ctx, main, t, X, Y, mi);

  // Time, step and phase in the corner.
  var phase = main.ds && main.ds[mi] ? "double support" : "single support";
  ctx.fillStyle = "#1d2125";
  ctx.font = "13px ui-monospace, monospace";
  var label = "t = " + t.toFixed(3) + " s   " + (main.step ? "step " + main.step[mi] + "   " : "") + phase;
  ctx.fillText(label, 10, 18);
  ctx.fillText(main.name, 10, 36);
  if (this.impactNow) {
    ctx.fillStyle = "#a06400";
    ctx.font = "bold 13px system-ui, sans-serif";
    ctx.fillText("impact", 10, 54);
  }
  ctx.font = "12px system-ui, sans-serif";
  this.forceText.forEach(function (f, k) {
    ctx.fillStyle = f[1] ? "#b42318" : "#1a7f37";
    var w = ctx.measureText(f[0]).width;
    ctx.fillText(f[0], size.w - w - 10, 18 + 16 * k);
  });
  this.lastRow[this.main] = mi;
};

BV.Robot.prototype.drawRobot = function (ctx, tr, i, X, Y, k, alpha) {
  var self = this, color = BV.color(k);
  var P = function (n) { var p = self.point(tr, n, i); return [X(p[0]), Y(p[1])]; };
  // A sample whose state was not finite has no figure (its points are null in the data).
  if (BV.pointNames.some(function (n) { var p = self.point(tr, n, i); return p[0] === null || p[1] === null; })) return;
  var pts = {};
  BV.pointNames.forEach(function (n) { pts[n] = P(n); });
  ctx.save();
  ctx.globalAlpha = alpha;
  ctx.lineCap = "round";
  var line = function (a, b, width, c) {
    ctx.strokeStyle = c; ctx.lineWidth = width;
    ctx.beginPath(); ctx.moveTo(pts[a][0], pts[a][1]); ctx.lineTo(pts[b][0], pts[b][1]); ctx.stroke();
  };
  line("hip", "torso_top", 7, color);
  line("stance_foot", "stance_knee", 6, color);
  line("stance_knee", "hip", 6, color);
  var swing = "rgba(60, 60, 60, 0.85)";
  line("hip", "swing_knee", 5, swing);
  line("swing_knee", "swing_foot", 5, swing);
  ctx.fillStyle = "#fff";
  ctx.strokeStyle = "#1d2125";
  ctx.lineWidth = 1.5;
  ["stance_knee", "hip", "swing_knee"].forEach(function (n) {
    ctx.beginPath(); ctx.arc(pts[n][0], pts[n][1], 4, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
  });
  ctx.fillStyle = color;
  ctx.beginPath(); ctx.arc(pts.torso_top[0], pts.torso_top[1], 6, 0, 2 * Math.PI); ctx.fill();
  ["stance_foot", "swing_foot"].forEach(function (n) {
    ctx.fillStyle = n === "stance_foot" ? color : swing;
    ctx.beginPath(); ctx.arc(pts[n][0], pts[n][1], 3.5, 0, 2 * Math.PI); ctx.fill();
  });
  ctx.restore();
};

// The ground reaction on a foot as an arrow from it, and its friction cone.
BV.Robot.prototype.drawForce = function (ctx, foot, fx, fy, label) {
  if (fx === null || fy === null || !isFinite(fx) || !isFinite(fy)) return;
  var s = this.canvasScale, len = 0.42 * s, bad = this.violated(fx, fy);
  var ang = Math.atan(this.mu);
  ctx.save();
  // The cone: the directions of the forces the ground can push with, |F_x| <= mu F_y.
  ctx.fillStyle = bad ? "rgba(180, 35, 24, 0.10)" : "rgba(26, 127, 55, 0.10)";
  ctx.strokeStyle = bad ? "rgba(180, 35, 24, 0.6)" : "rgba(26, 127, 55, 0.6)";
  ctx.setLineDash([4, 3]);
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(foot[0], foot[1]);
  ctx.lineTo(foot[0] - len * Math.sin(ang), foot[1] - len * Math.cos(ang));
  ctx.lineTo(foot[0] + len * Math.sin(ang), foot[1] - len * Math.cos(ang));
  ctx.closePath();
  ctx.fill();
  ctx.stroke();
  ctx.setLineDash([]);
  // The arrow: F in N, drawn at forceScale m per N.
  var dx = fx * this.forceScale * s, dy = -fy * this.forceScale * s;
  var tipx = foot[0] + dx, tipy = foot[1] + dy, n = Math.hypot(dx, dy);
  ctx.strokeStyle = ctx.fillStyle = bad ? "#b42318" : "#1a7f37";
  ctx.lineWidth = 2.5;
  ctx.beginPath(); ctx.moveTo(foot[0], foot[1]); ctx.lineTo(tipx, tipy); ctx.stroke();
  if (n > 4) {
    var ux = dx / n, uy = dy / n;
    ctx.beginPath();
    ctx.moveTo(tipx, tipy);
    ctx.lineTo(tipx - 9 * ux - 5 * uy, tipy - 9 * uy + 5 * ux);
    ctx.lineTo(tipx - 9 * ux + 5 * uy, tipy - 9 * uy - 5 * ux);
    ctx.closePath();
    ctx.fill();
  }
  ctx.restore();
  this.forceText.push([label + " = (" + Math.round(fx) + ", " + Math.round(fy) + ") N, |F_x|/F_y " +
                       (fy > 0 ? (Math.abs(fx) / fy).toFixed(2) : "-") + (bad ? (fy < 0 ? ": the ground pulls" : ": slides") : ""), bad]);
};

BV.Robot.prototype.drawForces = function (ctx, tr, i, X, Y) {
  this.canvasScale = (X(1) - X(0));
  this.forceText = [];
  var sf = this.point(tr, "stance_foot", i);
  this.drawForce(ctx, [X(sf[0]), Y(sf[1])], tr.series.grf_x[i], tr.series.grf_y[i], tr.ds && tr.ds[i] ? "F rear" : "F");
  if (tr.ds && tr.ds[i]) {
    var ff = this.point(tr, "swing_foot", i);
    this.drawForce(ctx, [X(ff[0]), Y(ff[1])], tr.series.front_grf_x[i], tr.series.front_grf_y[i], "F front");
  }
};

// An impact in the last 0.12 s: a ring around the new stance foot.
BV.Robot.prototype.drawImpact = function (ctx, tr, t, X, Y, i) {
  var imp = tr.impacts || [], k = BV.bsearch(imp, t);
  this.impactNow = false;
  if (!imp.length || t < imp[k] || t - imp[k] > 0.12) return;
  var sf = this.point(tr, "stance_foot", i), a = 1 - (t - imp[k]) / 0.12;
  ctx.save();
  ctx.strokeStyle = "rgba(230, 159, 0, " + a.toFixed(3) + ")";
  ctx.lineWidth = 3;
  ctx.beginPath(); ctx.arc(X(sf[0]), Y(sf[1]), 10 + 18 * (1 - a), 0, 2 * Math.PI); ctx.stroke();
  ctx.restore();
  this.impactNow = true;
};

BV.pointNames = ["stance_foot", "stance_knee", "hip", "torso_top", "swing_knee", "swing_foot"];
