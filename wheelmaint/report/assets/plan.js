/* plan.html: sorting, filtering, search and paging of the action table, the wheelset detail (SVG drawn
   here from the JSON embedded in the page) and the printed work list. No network access: everything
   the page shows is in the page. Text from the plan is only ever set as textContent, never as HTML. */
(async function () {
  "use strict";
  const SVG = "http://www.w3.org/2000/svg";
  // the data block is gzip + base64 (wheelmaint.report.page.packed_data): inflated here, offline
  async function loadData() {
    const raw = atob(document.getElementById("wm-data").textContent.trim());
    const bytes = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
    return JSON.parse(await new Response(stream).text());
  }
  const D = await loadData();
  const C = {};
  D.cols.forEach((k, i) => { C[k] = i; });
  const ROWS = D.rows;
  // undo wheelmaint.report.page.compact: text columns by index, reasons as lists of sentences
  for (const key in D.dict) {
    const j = C[key], values = D.dict[key];
    for (const r of ROWS) r[j] = values[r[j]];
  }
  if (D.sentences) for (const r of ROWS) r[C.reason] = r[C.reason].map((k) => D.sentences[k]).join(" ");
  const KIND_RANK = {};
  D.actions.forEach((a, i) => { KIND_RANK[a] = i; });
  const RISK_RANK = { high: 0, medium: 1, low: 2 };
  const byId = new Map(ROWS.map((r, i) => [r[C.id], i]));
  const $ = (id) => document.getElementById(id);
  const table = $("wm-actions");
  const tbody = table.tBodies[0];
  const COLUMNS = Array.from(table.tHead.rows[0].cells).map((th) => ({ key: th.dataset.key, kind: th.dataset.kind, label: th.textContent, th }));
  const state = { search: "", trainset: "", car: "", risk: "", action: "", date: "", key: null, dir: 1, page: 0, size: 50 };
  let view = ROWS.map((_, i) => i);

  // --- formatting: the same as wheelmaint.report.page.cell_text ---------------------------------
  function empty(v) { return v === null || v === undefined || v === ""; }
  // numbers for people: thousands separators, a fixed number of decimals, never an exponent
  function num(v, digits) {
    return Number(v).toLocaleString("en-US", { minimumFractionDigits: digits, maximumFractionDigits: digits });
  }
  function text(kind, v) {
    if (empty(v)) return "-";
    switch (kind) {
      case "mm": return num(v, 2);
      case "kmh": return Number(v).toLocaleString("en-US", { maximumFractionDigits: 1 });
      case "km": return v <= 0 ? "now" : num(Math.round(v), 0);
      case "p": return num(v, 3);
      default: return typeof v === "number" ? v.toLocaleString("en-US", { maximumFractionDigits: 3 }) : String(v);
    }
  }
  // a km range: "now", "now to 8,000 km", "in 12,750 km" or "in 12,750-32,750 km"
  function kmRange(from, to) {
    const low = Math.round(from), high = Math.round(to);
    if (high <= 0) return "now";
    if (low <= 0) return "now to " + num(high, 0) + " km";
    return "in " + (low === high ? num(high, 0) : num(low, 0) + "-" + num(high, 0)) + " km";
  }
  function el(tag, attrs, parent, content) {
    const node = document.createElement(tag);
    if (attrs) for (const k in attrs) node.setAttribute(k, attrs[k]);
    if (content !== undefined) node.textContent = content;
    if (parent) parent.appendChild(node);
    return node;
  }
  // an action badge is coloured by the row's kind (the plan's Action), never read from its text
  function badge(kind, value, parent, key) {
    if (key === undefined) key = value;
    return el("span", { class: "wm-badge wm-" + kind + "-" + key.replace(/ /g, "-") }, parent, value || "-");
  }
  function cell(tr, col, row) {
    const v = row[C[col.key]];
    if (col.kind === "id") {
      const th = el("th", { scope: "row" }, tr);
      el("a", { href: "#ws=" + encodeURIComponent(v) }, th, v);
    } else if (col.kind === "risk" || col.kind === "action") {
      badge(col.kind, v, el("td", { class: "wm-badge-cell" }, tr), col.kind === "action" ? row[C.kind] : v);
    } else {
      const numeric = ["mm", "kmh", "km", "p"].indexOf(col.kind) >= 0;
      const td = el("td", { class: numeric ? "wm-num" : "wm-" + col.kind }, tr);
      if (col.kind === "reason") el("div", { title: v }, td, v);
      else td.textContent = text(col.kind, v);
    }
  }

  // --- filter, sort, page -------------------------------------------------------------------------
  function matches(r) {
    if (state.trainset && r[C.trainset] !== state.trainset) return false;
    if (state.car && r[C.car] !== state.car) return false;
    if (state.risk && r[C.risk] !== state.risk) return false;
    if (state.action) {
      const kind = r[C.kind];
      if (state.action === "needs action" ? kind === "keep" : kind !== state.action) return false;
    }
    if (state.date && (empty(r[C.due_date]) || r[C.due_date] > state.date)) return false;
    if (state.search) {
      const hay = (r[C.id] + "\n" + r[C.trainset] + "\n" + r[C.car] + "\n" + r[C.action] + "\n" + r[C.reason]).toLowerCase();
      if (hay.indexOf(state.search) < 0) return false;
    }
    return true;
  }
  function sortValue(key, r) {
    const v = r[C[key]];
    if (empty(v)) return null;
    if (key === "risk") return RISK_RANK[v];
    return v;
  }
  function compare(a, b) {
    const ra = ROWS[a], rb = ROWS[b];
    if (state.key === "action") {
      const ka = KIND_RANK[ra[C.kind]], kb = KIND_RANK[rb[C.kind]];
      if (ka !== kb) return (ka - kb) * state.dir;
    }
    const va = sortValue(state.key, ra), vb = sortValue(state.key, rb);
    if (va === null || vb === null) {
      if (va !== vb) return va === null ? 1 : -1; // empty cells last, either direction
    } else if (va < vb) return -state.dir;
    else if (va > vb) return state.dir;
    const ia = ra[C.id], ib = rb[C.id];
    return ia < ib ? -1 : ia > ib ? 1 : 0;
  }
  function apply() {
    view = [];
    for (let i = 0; i < ROWS.length; i++) if (matches(ROWS[i])) view.push(i);
    if (state.key) view.sort(compare); // else: the page's order, most urgent first
    const pages = Math.max(1, Math.ceil(view.length / state.size));
    state.page = Math.min(state.page, pages - 1);
    render();
  }
  function render() {
    const start = state.page * state.size;
    const shown = view.slice(start, start + state.size);
    const frag = document.createDocumentFragment();
    for (const i of shown) {
      const tr = el("tr", { "data-id": ROWS[i][C.id] }, frag);
      for (const col of COLUMNS) cell(tr, col, ROWS[i]);
    }
    tbody.replaceChildren(frag);
    const pages = Math.max(1, Math.ceil(view.length / state.size));
    const status = $("wm-status");
    status.dataset.matching = String(view.length);
    status.textContent = view.length
      ? view.length.toLocaleString("en-US") + " of " + ROWS.length.toLocaleString("en-US") + " wheelsets match; rows " +
        (start + 1).toLocaleString("en-US") + "-" + (start + shown.length).toLocaleString("en-US") + " shown" +
        (state.key ? ", sorted by " + label(state.key) + (state.dir > 0 ? " (ascending)" : " (descending)") : ", most urgent first") + "."
      : "No wheelset matches (of " + ROWS.length.toLocaleString("en-US") + ").";
    $("wm-page").textContent = "page " + (state.page + 1) + " of " + pages;
    $("wm-prev").disabled = state.page === 0;
    $("wm-next").disabled = state.page >= pages - 1;
    for (const col of COLUMNS) {
      if (col.key === state.key) col.th.setAttribute("aria-sort", state.dir > 0 ? "ascending" : "descending");
      else col.th.removeAttribute("aria-sort");
    }
  }
  function label(key) { const col = COLUMNS.find((c) => c.key === key); return col ? col.label : key; }
  // A list of more choices than this is a text box for an exact id instead: a fleet without structure
  // has one trainset per wheelset, and 100,000 options take the browser seconds to lay out.
  const MAX_OPTIONS = window.wheelmaintMaxOptions || 500;
  function options(id, values) {
    let control = $(id);
    const keep = control.value;
    const listed = values.length <= MAX_OPTIONS;
    if (listed !== (control.tagName === "SELECT")) {
      const fresh = document.createElement(listed ? "select" : "input");
      fresh.id = id;
      if (!listed) {
        fresh.type = "search";
        fresh.placeholder = values.length.toLocaleString("en-US") + " ids: type one";
      }
      control.replaceWith(fresh);
      control = fresh;
    }
    if (listed) {
      control.replaceChildren();
      el("option", { value: "" }, control, "all");
      for (const v of values) el("option", { value: v }, control, v);
    }
    control.value = values.indexOf(keep) >= 0 ? keep : "";
  }
  function unique(col, filter) {
    const seen = new Set();
    for (const r of ROWS) if (!filter || filter(r)) seen.add(r[C[col]]);
    return Array.from(seen).sort();
  }
  function carOptions() {
    options("wm-f-car", unique("car", state.trainset ? (r) => r[C.trainset] === state.trainset : null));
    state.car = $("wm-f-car").value;
  }
  function setupTable() {
    document.body.classList.add("wm-js");
    $("wm-controls").hidden = false;
    document.querySelector(".wm-pager").hidden = false;
    const note = $("wm-truncated");
    if (note) note.hidden = true;
    options("wm-f-trainset", unique("trainset"));
    carOptions();
    for (const col of COLUMNS) {
      if (col.key === "reason") continue;
      const label = col.th.textContent;
      col.th.textContent = "";
      const button = el("button", { type: "button", class: "wm-sort", title: "sort by " + label }, col.th, label);
      button.addEventListener("click", () => {
        state.dir = state.key === col.key ? -state.dir : 1;
        state.key = col.key;
        apply();
      });
    }
    // one listener on the form: a filter's control may be replaced (a list, or a text box: options())
    const filters = {};
    const bind = (id, key, handler) => { filters[id] = { key, handler }; };
    $("wm-controls").addEventListener("change", (ev) => {
      const filter = filters[ev.target.id];
      if (!filter) return;
      state[filter.key] = ev.target.value;
      state.page = 0;
      if (filter.handler) filter.handler();
      apply();
    });
    let timer = null;
    $("wm-f-search").addEventListener("input", (ev) => {
      clearTimeout(timer);
      timer = setTimeout(() => { state.search = ev.target.value.trim().toLowerCase(); state.page = 0; apply(); }, 120);
    });
    bind("wm-f-trainset", "trainset", carOptions);
    bind("wm-f-car", "car");
    bind("wm-f-risk", "risk");
    bind("wm-f-action", "action");
    if ($("wm-f-date")) bind("wm-f-date", "date");
    $("wm-size").addEventListener("change", (ev) => { state.size = Number(ev.target.value); state.page = 0; apply(); });
    $("wm-prev").addEventListener("click", () => { state.page -= 1; render(); });
    $("wm-next").addEventListener("click", () => { state.page += 1; render(); });
    $("wm-controls").addEventListener("submit", (ev) => ev.preventDefault()); // Enter in the search box
    $("wm-controls").addEventListener("reset", () => setTimeout(() => {
      Object.assign(state, { search: "", trainset: "", car: "", risk: "", action: "", date: "", key: null, dir: 1, page: 0 });
      carOptions();
      apply();
    }, 0));
    $("wm-print").addEventListener("click", () => { buildWorklist(); window.print(); });
    apply();
  }

  // --- small tables: sort by a header click ---------------------------------------------------------
  function sortable(tableNode) {
    const heads = Array.from(tableNode.tHead.rows[0].cells);
    heads.forEach((th, j) => {
      const label = th.textContent;
      th.textContent = "";
      const button = el("button", { type: "button", class: "wm-sort", title: "sort by " + label }, th, label);
      button.addEventListener("click", () => {
        const dir = th.getAttribute("aria-sort") === "ascending" ? -1 : 1;
        heads.forEach((h) => h.removeAttribute("aria-sort"));
        th.setAttribute("aria-sort", dir > 0 ? "ascending" : "descending");
        const rows = Array.from(tableNode.tBodies[0].rows);
        const key = (tr) => {
          const c = tr.cells[j];
          return c.dataset.v !== undefined ? Number(c.dataset.v) : c.textContent;
        };
        rows.sort((a, b) => { const x = key(a), y = key(b); return (x < y ? -1 : x > y ? 1 : 0) * dir; });
        tableNode.tBodies[0].replaceChildren(...rows);
      });
    });
  }

  // --- SVG plots ------------------------------------------------------------------------------------
  function svg(tag, attrs, parent, content) {
    const node = document.createElementNS(SVG, tag);
    if (attrs) for (const k in attrs) node.setAttribute(k, attrs[k]);
    if (content !== undefined) node.textContent = content;
    if (parent) parent.appendChild(node);
    return node;
  }
  function niceStep(span, count) {
    const raw = span / count, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const norm = raw / mag;
    return (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
  }
  function ticks(lo, hi, count) {
    const step = niceStep(hi - lo, count), out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9; v += step) out.push(Math.round(v / step) * step);
    return out;
  }
  function frame(parent, label, W, H) {
    return svg("svg", { class: "wm-plot", viewBox: "0 0 " + W + " " + H, width: W, height: H, role: "img", "aria-label": label }, parent);
  }
  function axes(s, box, xs, ys, xlab, ylab) {
    for (const t of ys.ticks) {
      svg("line", { class: "wm-grid", x1: box.l, x2: box.r, y1: ys.f(t), y2: ys.f(t) }, s);
      svg("text", { x: box.l - 4, y: ys.f(t) + 4, "text-anchor": "end" }, s, text("", +t.toFixed(2)));
    }
    for (const t of xs.ticks) {
      svg("line", { class: "wm-axis", x1: xs.f(t), x2: xs.f(t), y1: box.b, y2: box.b + 4 }, s);
      svg("text", { x: xs.f(t), y: box.b + 16, "text-anchor": "middle" }, s, text("", +t.toFixed(2)));
    }
    svg("rect", { x: box.l, y: box.t, width: box.r - box.l, height: box.b - box.t, fill: "none", class: "wm-axis" }, s);
    svg("text", { x: (box.l + box.r) / 2, y: box.b + 29, "text-anchor": "middle" }, s, xlab);
    svg("text", { x: 12, y: (box.t + box.b) / 2, "text-anchor": "middle", transform: "rotate(-90 12 " + (box.t + box.b) / 2 + ")" }, s, ylab);
  }
  // a diameter range [a, b] shaded over the plot's height, or (strip) as a bar along its foot
  function band(s, xs, box, a, b, cls, title, strip) {
    const x1 = Math.max(box.l, Math.min(xs.f(a), xs.f(b))), x2 = Math.min(box.r, Math.max(xs.f(a), xs.f(b)));
    if (x2 <= x1 - 0.01) return;
    const y = strip ? box.b - 9 : box.t, h = strip ? 9 : box.b - box.t;
    const r = svg("rect", { class: cls, x: x1, y: y, width: Math.max(x2 - x1, 1.5), height: h }, s);
    svg("title", null, r, title);
  }
  function vline(s, xs, box, d, cls, label, row) {
    const x = xs.f(d);
    if (x < box.l || x > box.r) return;
    svg("line", { class: cls, x1: x, x2: x, y1: box.t, y2: box.b }, s);
    svg("text", { x: x + 3, y: box.t + 11 + 12 * (row || 0) }, s, label);
  }
  function viewRange(r, level) {
    const d = r[C.d];
    const cands = [d];
    for (const k of ["pre", "turn_to"]) if (!empty(r[C[k]])) cands.push(r[C[k]]);
    if (!empty(r[C.u_to_km])) cands.push(d - r[C.u_to_km] * D.drop_mm_per_km);
    if (!empty(r[C.nw_from]) && r[C.nw_from] > d - 30) cands.push(r[C.nw_from]);
    const gmin = level.d0, gmax = level.d0 + level.step * (level.g.length - 1);
    let hi = Math.min(Math.max(...cands) + 3, D.new_mm + 2, gmax);
    let lo = Math.max(Math.min(...cands) - 3, Math.min(D.limit_mm - 2, r[C.d] - 3), gmin);
    if (hi - lo < 16) { hi = Math.min(lo + 16, gmax); lo = Math.max(hi - 16, gmin); }
    return [lo, hi];
  }
  function growthPlot(parent, r, level, planned) {
    const W = 760, H = 210, box = { l: 50, r: W - 12, t: 10, b: H - 36 };
    const [lo, hi] = viewRange(r, level);
    const i0 = Math.max(0, Math.ceil((lo - level.d0) / level.step)), i1 = Math.min(level.g.length - 1, Math.floor((hi - level.d0) / level.step));
    let vmin = Infinity, vmax = -Infinity;
    for (let i = i0; i <= i1; i++) { const g = level.g[i]; if (g !== null) { vmin = Math.min(vmin, g); vmax = Math.max(vmax, g); } }
    let ymax = Math.min(Math.max(vmax, D.high * 1.25), D.high * 4), ymin = Math.max(Math.min(vmin, D.medium - 0.5), -D.high * 3);
    if (!(ymax > ymin)) { ymin = -1; ymax = D.high * 1.25; }
    const xs = { f: (x) => box.l + (hi - x) / (hi - lo) * (box.r - box.l), ticks: ticks(lo, hi, 8) };
    const ys = { f: (y) => box.b - (Math.max(ymin, Math.min(ymax, y)) - ymin) / (ymax - ymin) * (box.b - box.t), ticks: ticks(ymin, ymax, 5) };
    const label = "Growth of the fastest polygon family against diameter at " + level.kmh + " km/h near wheelset " + r[C.id];
    const s = frame(parent, label, W, H);
    svg("title", null, s, label);
    for (const w of level.windows) if (w[1] > lo && w[0] < hi) band(s, xs, box, w[0], w[1], "wm-w-" + w[2], w[2] + "-risk window, order " + w[4] + " (family " + w[3] + "n): " + num(w[0], 2) + "-" + num(w[1], 2) + " mm");
    axes(s, box, xs, ys, "diameter [mm] (worn towards the right)", "growth [e-folds/mm]");
    svg("line", { class: "wm-th-high", x1: box.l, x2: box.r, y1: ys.f(D.high), y2: ys.f(D.high) }, s);
    svg("line", { class: "wm-th-medium", x1: box.l, x2: box.r, y1: ys.f(D.medium), y2: ys.f(D.medium) }, s);
    let path = "", pen = false;
    for (let i = i0; i <= i1; i++) {
      const g = level.g[i];
      if (g === null) { pen = false; continue; }
      path += (pen ? "L" : "M") + xs.f(level.d0 + i * level.step).toFixed(1) + " " + ys.f(g).toFixed(1);
      pen = true;
    }
    if (path) svg("path", { class: "wm-curve", d: path }, s);
    const d = r[C.d];
    if (planned) {
      const kind = r[C.kind];
      if (kind === "unscheduled turning" && !empty(r[C.u_to_km])) {
        const from = d - r[C.u_from_km] * D.drop_mm_per_km, to = d - r[C.u_to_km] * D.drop_mm_per_km;
        band(s, xs, box, d, from, "wm-wear", "natural wear until the unscheduled turning range", true);
        band(s, xs, box, from, to, "wm-range", "the unscheduled turning range", true);
        if (!empty(r[C.turn_to])) band(s, xs, box, to, r[C.turn_to], "wm-cut", "the cut of the unscheduled turning", true);
      } else if (!empty(r[C.pre])) {
        band(s, xs, box, d, r[C.pre], "wm-wear", "natural wear to the next scheduled turning", true);
        if (!empty(r[C.turn_to])) band(s, xs, box, r[C.pre], r[C.turn_to], "wm-cut", "the cut at the next scheduled turning", true);
      }
      if (!empty(r[C.nw_from])) {
        const x1 = xs.f(Math.min(r[C.nw_to], hi)), x2 = xs.f(Math.max(r[C.nw_from], lo));
        if (x2 > x1) svg("rect", { class: "wm-next", x: x1, y: box.t + 1, width: x2 - x1, height: box.b - box.t - 2 }, s);
      }
      if (!empty(r[C.turn_to])) vline(s, xs, box, r[C.turn_to], "wm-target", "turn to " + num(r[C.turn_to], 2), 1);
      else if (kind === "replace" && !empty(r[C.pre])) vline(s, xs, box, r[C.pre], "wm-target", "replace", 1);
    }
    vline(s, xs, box, d, "wm-now", "now " + num(d, 2), 0);
    return s;
  }
  function spectrumPlot(parent, m, id) {
    const W = 760, H = 200, box = { l: 50, r: W - 12, t: 10, b: H - 36 };
    const all = m.db.concat(m.model || []).filter((v) => v !== null).concat([D.measured_db, 0]);
    const ymin = Math.min(...all) - 2, ymax = Math.max(...all) + 2;
    const n0 = Math.min(...m.orders) - 1, n1 = Math.max(...m.orders) + 1;
    const xs = { f: (n) => box.l + (n - n0) / (n1 - n0) * (box.r - box.l), ticks: ticks(n0, n1, 10) };
    const ys = { f: (y) => box.b - (y - ymin) / (ymax - ymin) * (box.b - box.t), ticks: ticks(ymin, ymax, 5) };
    const label = "Measured roundness spectrum of wheelset " + id + " against the model";
    const s = frame(parent, label, W, H);
    svg("title", null, s, label);
    axes(s, box, xs, ys, "polygon order", "amplitude [dB re 1 um]");
    const half = Math.max(1, (box.r - box.l) / (n1 - n0) * 0.35);
    m.orders.forEach((n, i) => {
      const v = m.db[i];
      if (v === null) return;
      const y0 = ys.f(Math.max(ymin, 0)), y = ys.f(v);
      svg("rect", { class: "wm-bar", x: xs.f(n) - half, y: Math.min(y, y0), width: 2 * half, height: Math.abs(y0 - y) }, s);
    });
    if (m.model) {
      let path = "";
      m.orders.forEach((n, i) => { if (m.model[i] !== null) path += (path ? "L" : "M") + xs.f(n).toFixed(1) + " " + ys.f(m.model[i]).toFixed(1); });
      svg("path", { class: "wm-model", d: path }, s);
    }
    svg("line", { class: "wm-th-high", x1: box.l, x2: box.r, y1: ys.f(D.measured_db), y2: ys.f(D.measured_db) }, s);
    return s;
  }

  // --- the wheelset detail (hash route #ws=<id>) -----------------------------------------------------
  function fact(dl, label, value) { el("dt", null, dl, label); el("dd", null, dl, value); }
  function when(km, date) {
    const t = text("km", km);
    return (t === "now" || t === "-" ? t : "in " + t + " km") + (empty(date) ? "" : " (" + date + ")");
  }
  function showDetail(r) {
    const box = $("detail");
    box.replaceChildren();
    const h = el("h2", null, box, "Wheelset " + r[C.id]);
    h.id = "detail-title";
    const back = el("p", null, box);
    el("a", { href: "#actions" }, back, "back to the action table");
    const dl = el("dl", null, box);
    fact(dl, "trainset", r[C.trainset]);
    fact(dl, "car / bogie", r[C.car] + " / " + r[C.bogie]);
    fact(dl, "diameter [mm]", text("mm", r[C.d]));
    fact(dl, "km since turning [km]", text("km", r[C.km_since]));
    fact(dl, "level now [km/h]", text("kmh", r[C.now]));
    fact(dl, "risk now", r[C.risk]);
    fact(dl, "run at [km/h]", text("kmh", r[C.rec]));
    fact(dl, "action", r[C.action]);
    fact(dl, "due", when(r[C.due_km], r[C.due_date]));
    fact(dl, "p_high / p_growth over the horizon", text("p", r[C.p_high]) + " / " + text("p", r[C.p_growth]));
    fact(dl, "next scheduled turning", when(r[C.next_km], r[C.next_date]));
    fact(dl, "diameter then [mm]", text("mm", r[C.pre]));
    if (!empty(r[C.u_to_km])) {
      const dates = empty(r[C.u_from_date]) ? "" : " (" + r[C.u_from_date] + " to " + r[C.u_to_date] + ")";
      fact(dl, "unscheduled turning", kmRange(r[C.u_from_km], r[C.u_to_km]) + dates);
    }
    fact(dl, "turn to / cut [mm]", text("mm", r[C.turn_to]) + " / " + text("mm", r[C.cut]));
    if (!empty(r[C.nw_from])) fact(dl, "next high-risk window [mm]", num(r[C.nw_from], 2) + "-" + num(r[C.nw_to], 2) + " (order " + r[C.nw_order] + "), reached " + when(r[C.nw_km], r[C.nw_date]));
    el("p", { class: "wm-reason-full" }, box, r[C.reason]);
    el("h3", null, box, "Growth against diameter near the wheel, at each level");
    for (const level of D.levels) {
      const tags = [];
      if (level.kmh === r[C.now]) tags.push("runs now");
      if (level.kmh === r[C.rec]) tags.push("the plan's level");
      const lv = String(level.kmh);
      el("p", null, box, text("kmh", level.kmh) + " km/h" + (tags.length ? " (" + tags.join(", ") + ")" : "") + ": f2 " + num(level.hz, 2) + " Hz; risk now " +
        (r[C["risk@" + lv]] || "-") + ", p_high over the horizon " + text("p", r[C["p_high@" + lv]]) + ".");
      const planned = level.kmh === (empty(r[C.rec]) ? r[C.now] : r[C.rec]);
      growthPlot(box, r, level, planned).dataset.level = lv;
    }
    el("p", { class: "wm-legend" }, box, "Curve: growth of the fastest family (nominal f2); shaded: high-risk (red) and medium-risk (amber) " +
      "windows; dashed red: the high-risk threshold (" + D.high + " e-folds/mm); black: the wheel now. Bar along the foot, at the plan's " +
      "level: grey natural wear to the turning, orange the unscheduled turning range, green the cut; dashed green: the target; " +
      "red frame: the next high-risk window.");
    el("h3", null, box, "Measured spectrum");
    const m = D.measurements[r[C.id]];
    if (m && m.orders && m.orders.length) {
      el("p", null, box, "Measured" + (m.date ? " on " + m.date : "") + (m.source ? " (" + m.source + ")" : "") +
        ": bars; the model: red line; dashed: the " + D.measured_db + " dB level a depot acts on.");
      spectrumPlot(box, m, r[C.id]);
    } else {
      el("p", { class: "wm-no-measurement" }, box, "No measurement for this wheelset: the plan rests on the model alone.");
    }
    box.hidden = false;
  }
  function route() {
    const box = $("detail");
    if (location.hash.indexOf("#ws=") !== 0) { box.hidden = true; return; }
    let id = null;
    try { id = decodeURIComponent(location.hash.slice(4)); } catch (e) { id = null; }
    const i = id === null ? undefined : byId.get(id);
    if (i === undefined) {
      box.replaceChildren();
      el("p", null, box, "No wheelset with this id in the plan.");
      box.hidden = false;
    } else showDetail(ROWS[i]);
    box.scrollIntoView({ block: "start" });
  }

  // --- the printed work list: the filtered rows, one trainset per page -------------------------------
  const WORK = [["id", "wheelset", "id"], ["car", "car", "text"], ["bogie", "bogie", "text"], ["d", "D [mm]", "mm"],
    ["action", "action", "text"], ["due_km", "due in [km]", "km"], ["due_date", "due by", "date"],
    ["turn_to", "turn to [mm]", "mm"], ["cut", "cut [mm]", "mm"]];
  function buildWorklist() {
    const list = $("worklist");
    list.replaceChildren();
    const groups = new Map();
    for (const i of view) {
      const t = ROWS[i][C.trainset];
      if (!groups.has(t)) groups.set(t, []);
      groups.get(t).push(ROWS[i]);
    }
    const names = Array.from(groups.keys()).sort();
    for (const name of names) {
      const rows = groups.get(name).slice().sort((a, b) => (a[C.car] < b[C.car] ? -1 : a[C.car] > b[C.car] ? 1 : a[C.id] < b[C.id] ? -1 : 1));
      const sec = el("section", { "data-trainset": name }, list);
      el("h2", null, sec, "Work list: trainset " + name);
      el("p", { class: "wm-muted" }, sec, "Car and bogie within the trainset; every action other than keep has its reason in the line below.");
      const t = D.trainsets[name];
      el("p", null, sec, (t ? "Run at " + text("kmh", t[1]) + " km/h (now " + text("kmh", t[0]) + "); next scheduled turning " + when(t[2], t[3]) + ". " : "") +
        rows.length + " wheelsets" + (view.length < ROWS.length ? " (filtered)" : "") + ".");
      const tab = el("table", { class: "wm-table" }, sec);
      const hr = el("tr", null, el("thead", null, tab));
      for (const w of WORK) el("th", { scope: "col" }, hr, w[1]);
      el("th", { scope: "col", class: "wm-done" }, hr, "done / D after [mm]");
      const body = el("tbody", null, tab);
      for (const r of rows) {
        const tr = el("tr", null, body);
        for (const w of WORK) {
          let v = text(w[2], r[C[w[0]]]);
          if ((w[0] === "car" || w[0] === "bogie") && v.indexOf(name + "/") === 0) v = v.slice(name.length + 1);
          el(w[0] === "id" ? "th" : "td", w[2] === "text" && w[0] === "action" ? null : { class: "wm-nowrap" }, tr, v);
        }
        el("td", { class: "wm-done" }, tr, "");
        if (r[C.kind] === "keep") continue; // the reason of an action goes with it
        const why = el("tr", { class: "wm-why" }, body);
        el("td", { class: "wm-reason", colspan: String(WORK.length + 1) }, why, r[C.reason]);
      }
    }
    document.body.classList.add("wm-worklist-ready");
    return names.length;
  }
  function clearWorklist() { $("worklist").replaceChildren(); document.body.classList.remove("wm-worklist-ready"); }

  setupTable();
  document.querySelectorAll("table.wm-sortable").forEach(sortable);
  window.addEventListener("hashchange", route);
  window.addEventListener("beforeprint", buildWorklist);
  window.addEventListener("afterprint", clearWorklist);
  if (location.hash) route();
  function rowOf(id) {
    const i = byId.get(id);
    return i === undefined ? null : Object.fromEntries(D.cols.map((k, j) => [k, ROWS[i][j]]));
  }
  // for scripts and tests: the state, the ids of the filtered and sorted rows, one row, the work list
  window.wheelmaint = { state, apply, view: () => view.map((i) => ROWS[i][C.id]), row: rowOf, buildWorklist, clearWorklist };
  document.documentElement.dataset.ready = "1";
})();
