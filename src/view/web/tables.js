// biped view, tables.js: sortable tables (click a header; again to reverse),
// rows clickable, the current row highlighted, long tables shown in part
// with a button for the rest. Cells are text, never markup.
"use strict";

// o: {columns: [{label, get: f(row) -> value, fmt: f(value) -> text, text: bool, title}],
//     rows: [...], onClick: f(row, i), max: rows shown at first (default 400), scroll: bool}
BV.Table = function (o) {
  var self = this;
  this.o = o;
  this.rows = o.rows.slice();
  this.max = o.max || 400;
  this.sortCol = -1;
  this.sortDir = 1;
  this.current = null;  // the row object highlighted
  this.head = BV.el("tr");
  o.columns.forEach(function (c, k) {
    var th = BV.el("th", { text: c.label, title: c.title || "sort by " + c.label, class: c.text ? "text" : "",
                           on: { click: function () { self.sortBy(k); } } });
    self.head.appendChild(th);
  });
  this.body = BV.el("tbody");
  this.more = BV.el("button", { text: "", on: { click: function () { self.max = Infinity; self.render(); } } });
  var table = BV.el("table", { class: "data" }, BV.el("thead", {}, this.head), this.body);
  this.el = BV.el("div", {}, o.scroll === false ? table : BV.el("div", { class: "scroll" }, table), this.more);
  this.render();
};

BV.Table.prototype.sortBy = function (k) {
  var get = this.o.columns[k].get;
  this.sortDir = this.sortCol === k ? -this.sortDir : 1;
  this.sortCol = k;
  var dir = this.sortDir;
  var key = function (v) { return v === null || v === undefined || (typeof v === "number" && isNaN(v)) ? null : v; };
  this.rows.sort(function (a, b) {
    var x = key(get(a)), y = key(get(b));
    if (x === null && y === null) return 0;
    if (x === null) return 1;  // missing values last, either way
    if (y === null) return -1;
    if (typeof x === "number" && typeof y === "number") return dir * (x - y);
    return dir * String(x).localeCompare(String(y));
  });
  Array.prototype.forEach.call(this.head.children, function (th, i) {
    th.classList.toggle("sorted-asc", i === k && dir > 0);
    th.classList.toggle("sorted-desc", i === k && dir < 0);
  });
  this.render();
};

BV.Table.prototype.render = function () {
  var self = this, o = this.o;
  this.body.textContent = "";
  this.trOf = new Map();
  var n = Math.min(this.rows.length, this.max);
  for (var i = 0; i < n; i++) {
    (function (row) {
      var tr = BV.el("tr", { class: o.onClick ? "clickable" : "" });
      o.columns.forEach(function (c) {
        var v = c.get(row);
        var text = c.fmt ? c.fmt(v, row) : BV.fmt(v);
        var cls = (c.text ? "text " : "") + (c.cls ? c.cls(v, row) : "");
        tr.appendChild(BV.el("td", { text: text, class: cls }));
      });
      if (o.onClick) tr.addEventListener("click", function () { o.onClick(row); });
      if (row === self.current) tr.classList.add("current");
      self.trOf.set(row, tr);
      self.body.appendChild(tr);
    })(this.rows[i]);
  }
  this.more.hidden = this.rows.length <= n;
  this.more.textContent = "show all " + this.rows.length + " rows";
};

// Highlights a row (and scrolls it into the table's view, not the page's).
BV.Table.prototype.highlight = function (row) {
  if (row === this.current) return;
  var old = this.current && this.trOf.get(this.current);
  if (old) old.classList.remove("current");
  this.current = row;
  var tr = row && this.trOf.get(row);
  if (!tr) return;
  tr.classList.add("current");
  var box = tr.closest(".scroll");
  if (box) {
    var top = tr.offsetTop, bottom = top + tr.offsetHeight;
    if (top < box.scrollTop + 24 || bottom > box.scrollTop + box.clientHeight)
      box.scrollTop = Math.max(0, top - box.clientHeight / 2);
  }
};

BV.Table.prototype.setRows = function (rows) {
  this.rows = rows.slice();
  if (this.sortCol >= 0) {
    this.sortDir = -this.sortDir;
    this.sortBy(this.sortCol);
  } else {
    this.render();
  }
};

// A column-major table from the data ({columns, data}) as row objects {name: value}.
BV.rowsOf = function (t) {
  var rows = [], n = t.data.length ? t.data[0].length : 0;
  for (var i = 0; i < n; i++) {
    var r = { _i: i };
    t.columns.forEach(function (c, k) { r[c] = t.data[k][i]; });
    rows.push(r);
  }
  return rows;
};
