// biped view, player.js: the animation's clock and its controls: play/pause,
// a scrub slider over the recorded time, the speed, step to the previous or
// next impact, and a timeline strip marking impacts and double support.
// Space plays/pauses, the arrow keys step a frame, [ and ] jump to impacts.
"use strict";

// o: {t0, t1, impacts: [t...], spans: [[a, b]...], onTime: f(t)}
BV.Player = function (box, o) {
  var self = this;
  this.t0 = o.t0;
  this.t1 = o.t1 > o.t0 ? o.t1 : o.t0 + 1e-3;
  this.impacts = (o.impacts || []).slice().sort(function (a, b) { return a - b; });
  this.spans = o.spans || [];
  this.onTime = o.onTime;
  this.t = this.t0;
  this.speed = 1;
  this.playing = false;
  this.last = null;

  this.playBtn = BV.el("button", { text: "\u25B6 play", title: "play / pause (space)", on: { click: function () { self.toggle(); } } });
  var prev = BV.el("button", { text: "\u25C0 impact", title: "previous impact ([)", on: { click: function () { self.jump(-1); } } });
  var next = BV.el("button", { text: "impact \u25B6", title: "next impact (])", on: { click: function () { self.jump(1); } } });
  this.slider = BV.el("input", { type: "range", min: 0, max: 10000, step: 1, value: 0, "aria-label": "time",
    on: { input: function () { self.pause(); self.set(self.t0 + (self.t1 - self.t0) * self.slider.value / 10000); } } });
  this.speedSel = BV.el("select", { title: "speed", "aria-label": "speed",
    on: { change: function () { self.speed = Number(self.speedSel.value); } } });
  [0.05, 0.1, 0.25, 0.5, 1, 2, 4].forEach(function (v) {
    var opt = BV.el("option", { value: v, text: v + "\u00D7" });
    if (v === 1) opt.selected = true;
    self.speedSel.appendChild(opt);
  });
  this.timeLabel = BV.el("span", { class: "time" });
  this.timeline = BV.el("canvas", { class: "timeline", title: "impacts (ticks) and double support (green); click to jump",
    on: { click: function (e) {
      var r = self.timeline.getBoundingClientRect();
      self.pause();
      self.set(self.t0 + (self.t1 - self.t0) * (e.clientX - r.left) / r.width);
    } } });
  this.impactButtons = [prev, next];
  box.appendChild(BV.el("div", { class: "player" }, this.playBtn, prev, next, this.slider, this.speedSel, this.timeLabel));
  box.appendChild(this.timeline);
  document.addEventListener("keydown", function (e) {
    if (e.target && (e.target.tagName === "INPUT" || e.target.tagName === "SELECT")) return;
    if (e.key === " ") { e.preventDefault(); self.toggle(); }
    else if (e.key === "ArrowRight") { self.pause(); self.set(self.t + 0.01); }
    else if (e.key === "ArrowLeft") { self.pause(); self.set(self.t - 0.01); }
    else if (e.key === "]") self.jump(1);
    else if (e.key === "[") self.jump(-1);
  });
  var again = function () { self.timelineWidth = undefined; self.drawTimeline(); };
  if (window.ResizeObserver) new ResizeObserver(again).observe(this.timeline);
  else window.addEventListener("resize", again);
  this.setImpacts(this.impacts, this.spans);
  this.set(this.t0);
};

BV.Player.prototype.setImpacts = function (impacts, spans) {
  this.impacts = impacts.slice().sort(function (a, b) { return a - b; });
  this.spans = spans || [];
  var none = !this.impacts.length;
  this.impactButtons.forEach(function (b) { b.hidden = none; });
};

BV.Player.prototype.set = function (t) {
  this.t = Math.min(this.t1, Math.max(this.t0, t));
  this.slider.value = String(Math.round(10000 * (this.t - this.t0) / (this.t1 - this.t0)));
  this.timeLabel.textContent = "t = " + this.t.toFixed(3) + " / " + this.t1.toFixed(3) + " s";
  this.drawTimeline();
  if (this.onTime) this.onTime(this.t);
};

BV.Player.prototype.toggle = function () { if (this.playing) this.pause(); else this.play(); };

BV.Player.prototype.pause = function () {
  this.playing = false;
  this.playBtn.textContent = "\u25B6 play";
};

BV.Player.prototype.play = function () {
  var self = this;
  if (this.t >= this.t1) this.set(this.t0);
  this.playing = true;
  this.playBtn.textContent = "\u2016 pause";
  this.last = null;
  var frame = function (now) {
    if (!self.playing) return;
    if (self.last !== null) self.set(self.t + Math.min(0.1, (now - self.last) / 1000) * self.speed);
    self.last = now;
    if (self.t >= self.t1) { self.pause(); return; }
    window.requestAnimationFrame(frame);
  };
  window.requestAnimationFrame(frame);
};

// To the next (dir 1) or previous (dir -1) impact; past the last, the end.
BV.Player.prototype.jump = function (dir) {
  this.pause();
  var t = this.t, eps = 1e-6, target = dir > 0 ? this.t1 : this.t0;
  for (var i = 0; i < this.impacts.length; i++) {
    var v = this.impacts[i];
    if (dir > 0 && v > t + eps) { target = v; break; }
    if (dir < 0 && v < t - eps) target = v;
  }
  this.set(target);
};

BV.Player.prototype.drawTimeline = function () {
  var c = this.timeline, r = window.devicePixelRatio || 1, h = 16;
  if (this.timelineWidth === undefined) this.timelineWidth = c.clientWidth;  // again on a resize only
  var w = Math.max(100, this.timelineWidth);
  if (c.width !== Math.round(w * r)) { c.width = Math.round(w * r); c.height = Math.round(h * r); }
  var ctx = c.getContext("2d"), self = this;
  var X = function (t) { return (t - self.t0) / (self.t1 - self.t0) * w; };
  ctx.setTransform(r, 0, 0, r, 0, 0);
  ctx.clearRect(0, 0, w, h);
  ctx.fillStyle = "#eef1f4";
  ctx.fillRect(0, 4, w, 8);
  ctx.fillStyle = "rgba(0, 158, 115, 0.45)";
  this.spans.forEach(function (s) { ctx.fillRect(X(s[0]), 4, Math.max(1, X(s[1]) - X(s[0])), 8); });
  ctx.fillStyle = "#6b7280";
  this.impacts.forEach(function (t) { ctx.fillRect(Math.round(X(t)), 1, 1, 14); });
  ctx.fillStyle = "#e0245e";
  ctx.fillRect(Math.round(X(this.t)) - 1, 0, 3, 16);
};
