// biped view, util.js: the page's namespace BV, its data, DOM helpers that put
// every text from the data in as text (never as markup), number formatting,
// colours, and the error banner that the browser test reads.
"use strict";
var BV = {};

// Errors and unhandled rejections are shown on the page (and fail the browser test).
BV.showError = function (msg) {
  var box = document.getElementById("errors");
  if (!box) return;
  box.hidden = false;
  box.appendChild(document.createTextNode(String(msg) + "\n"));
};
window.addEventListener("error", function (e) { BV.showError("error: " + (e.message || e.error)); });
window.addEventListener("unhandledrejection", function (e) { BV.showError("error: " + e.reason); });

// When the page's script started, read its data and was drawn (ms since navigation; the test reports them).
BV.timing = { start: performance.now() };
BV.data = JSON.parse(document.getElementById("biped-data").textContent);
BV.timing.parsed = performance.now();

// el("div", {class: "x", text: "t", on: {click: f}, style: {...}, attrs}, child, ...): children are
// nodes or strings (strings become text nodes).
BV.el = function (tag, props) {
  var e = document.createElement(tag);
  props = props || {};
  Object.keys(props).forEach(function (k) {
    var v = props[k];
    if (v === undefined || v === null) return;
    if (k === "text") e.textContent = String(v);
    else if (k === "class") e.className = v;
    else if (k === "on") Object.keys(v).forEach(function (ev) { e.addEventListener(ev, v[ev]); });
    else if (k === "style") Object.keys(v).forEach(function (s) { e.style[s] = v[s]; });
    else if (k === "href") e.setAttribute("href", BV.safeHref(v));
    else e.setAttribute(k, v);
  });
  for (var i = 2; i < arguments.length; i++) {
    var c = arguments[i];
    if (c === null || c === undefined || c === false) continue;
    e.appendChild(typeof c === "string" || typeof c === "number" ? document.createTextNode(String(c)) : c);
  }
  return e;
};

// A link from the data is a relative, percent-encoded path (biped writes it so); anything else is refused.
BV.safeHref = function (h) {
  h = String(h);
  return /^(\.\/|\.\.\/|\/)[A-Za-z0-9\-_.~\/%]*$/.test(h) ? h : "#";
};

BV.link = function (href, text) { return BV.el("a", { href: href, text: text }); };

// Numbers as the tables show them: 4 significant digits, exponents for the very small or large.
BV.fmt = function (v, digits) {
  if (v === null || v === undefined || (typeof v === "number" && !isFinite(v))) return "-";
  if (typeof v !== "number") return String(v);
  digits = digits || 4;
  if (v === 0) return "0";
  var a = Math.abs(v);
  if (Number.isInteger(v) && a < 1e7) return String(v);
  if (a >= 1e-3 && a < 1e5) return String(Number(v.toPrecision(digits)));
  return v.toExponential(digits - 1);
};

BV.colors = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#8C564B", "#333333"];
BV.color = function (i) { return BV.colors[i % BV.colors.length]; };

// The largest i with a[i] <= x (0 when x is before a[0]); a is sorted.
BV.bsearch = function (a, x) {
  var lo = 0, hi = a.length - 1;
  if (hi < 0 || x <= a[0]) return 0;
  if (x >= a[hi]) return hi;
  while (hi - lo > 1) {
    var mid = (lo + hi) >> 1;
    if (a[mid] <= x) lo = mid; else hi = mid;
  }
  return lo;
};

// Times made strictly increasing for the plots (an impact records its instant twice: before and after).
BV.increasing = function (t) {
  var out = new Array(t.length), last = -Infinity;
  for (var i = 0; i < t.length; i++) {
    var v = t[i] > last ? t[i] : last + 1e-7;
    out[i] = v;
    last = v;
  }
  return out;
};

BV.section = function (parent, title) {
  var s = BV.el("section", {}, BV.el("h2", { text: title }));
  parent.appendChild(s);
  return s;
};

// A card of [label, text, "ok"|"bad"|""] rows.
BV.metricsTable = function (rows) {
  var tb = BV.el("tbody");
  rows.forEach(function (r) {
    tb.appendChild(BV.el("tr", {}, BV.el("td", { text: r[0] }), BV.el("td", { text: r[1], class: r[2] || "" })));
  });
  return BV.el("table", {}, tb);
};

// A command line with a button that copies it.
BV.command = function (text) {
  var box = BV.el("div", { class: "cmd", text: text });
  var btn = BV.el("button", { text: "copy", on: { click: function () {
    if (navigator.clipboard) navigator.clipboard.writeText(text).catch(function () {});
  } } });
  return BV.el("div", { class: "row", style: { alignItems: "center" } }, box, btn);
};

BV.ordinal = function (n) {
  var s = n % 100 >= 11 && n % 100 <= 13 ? "th" : ({ 1: "st", 2: "nd", 3: "rd" })[n % 10] || "th";
  return n + s;
};

// The decimation note of one recorded table.
BV.dataNote = function (d) {
  var what = d.stride > 1
    ? "shown: every " + BV.ordinal(d.stride) + " of its " + d.rows + " samples, plus both samples of every impact (" +
      d.shown + " in all); the full data: "
    : "shown: all " + d.rows + " samples; the data: ";
  return BV.el("div", { class: "note" }, d.file + ": " + what, BV.link(d.link, d.file));
};
