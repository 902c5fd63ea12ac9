// biped view, main.js: the page's header (what the folder holds, the command
// that wrote it, the biped that drew the page) and the page of its kind.
// BV.ready tells the browser test that the page is drawn.
"use strict";

(function () {
  var d = BV.data, head = document.getElementById("head"), app = document.getElementById("app");
  var P = d.page || {};
  head.appendChild(BV.el("h1", { text: d.title || "biped" }));
  var build = P.biped || {};
  head.appendChild(BV.el("div", { class: "sub" },
    "folder ", BV.el("code", { text: P.folder || "?" }),
    P.command ? " \u2014 written by " : "", P.command ? BV.el("code", { text: P.command }) : null,
    " \u2014 page by biped view " + (build.version || "?") + " (" + (build.git_revision || "?") + "); " +
    "self-contained (data, uPlot " + "1.6.32 and the page's script inlined; no network)"));
  try {
    if (d.kind === "run" || d.kind === "walk") BV.renderRun(app, d);
    else if (d.kind === "campaign") BV.renderCampaign(app, d.campaign);
    else if (d.kind === "tune") BV.renderTune(app, d);
    else if (d.kind === "compare") BV.renderCompare(app, d);
    else BV.showError("biped view: a page of an unknown kind " + JSON.stringify(d.kind));
  } catch (e) {
    BV.showError("error: " + (e && e.stack ? e.stack : e));
  }
  document.getElementById("foot").appendChild(BV.el("div", { class: "note", text:
    "uPlot 1.6.32 (MIT, Leon Sorokin) draws the plots." + (BV.player ? " Keys: space play/pause, \u2190 \u2192 step, [ ] previous/next impact." : "") }));
  BV.readyAt = BV.timing.drawn = performance.now();  // ms since the navigation started: the page is drawn
  BV.ready = true;
})();
