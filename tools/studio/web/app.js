// hoplite studio — the page (docs/studio.md). Plain JavaScript and SVG; everything comes from
// the studio server of `hoplite studio`: the registry (/api/registry), the symbols hoplite
// render draws (/api/symbols, /api/layout), and the model document (hoplite/netlist_json.h)
// that the server checks, runs and saves.
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);
const DOMAIN_COLOR = { hydraulic: "#1f4e9c", mechanic: "#2e7d32", rotational: "#7b1fa2",
  signal: "#c82828" };
// Display units: factor from SI (value_display = value_si / factor).
const DISPLAY_UNITS = {
  "Pa": [["Pa", 1], ["bar", 1e5], ["MPa", 1e6]],
  "m^3/s": [["m^3/s", 1], ["L/min", 1e-3 / 60]],
  "m": [["m", 1], ["mm", 1e-3]],
  "m/s": [["m/s", 1], ["mm/s", 1e-3]],
  "rad/s": [["rad/s", 1], ["rpm", Math.PI / 30]],
  "N": [["N", 1], ["kN", 1e3]],
  "m^3": [["m^3", 1], ["L", 1e-3]],
};

const st = {
  reg: null,          // registry document
  types: new Map(),   // type name -> registry entry
  sym: {},            // type name -> symbol block (render.h)
  doc: null,          // the model document
  path: "",           // the file it came from ("" for a new model)
  sys: [],            // subsystem path being shown (item names)
  layouts: new Map(), // system path -> {scale, pos: Map(name -> {x, y}), blocks: Map}
  sel: new Set(),     // selected item names (in the shown system)
  selWire: -1,
  undo: [], redo: [],
  clip: null,
  marks: new Map(),   // item name (shown system) -> "bad" | "warn"
  messages: [],
  runs: [],           // {id, label, time, vars: Map(name -> {unit, values})}
  plotVars: new Set(["gauge.out"]),
  units: {},          // SI unit -> chosen display unit
  xr: null,           // plot x range [t0, t1], null: all
  yr: null,           // plot y range [y0, y1] in the display units, null: fit the data
  busy: false,
};

// ------------------------------------------------------------------ server ----

async function api(method, url, body) {
  pending(1);
  try { return await request(method, url, body); } finally { pending(-1); }
}
// Requests under way, on the body for tests to wait on (data-pending="0": idle).
function pending(k) {
  st.pending = (st.pending || 0) + k;
  document.body.dataset.pending = String(st.pending);
}
async function request(method, url, body) {
  const opt = { method, headers: {}, credentials: "same-origin" };
  if (body !== undefined) {
    opt.body = typeof body === "string" ? body : JSON.stringify(body);
    opt.headers["Content-Type"] = "application/json";
  }
  const r = await fetch(url, opt);
  let j = null;
  try { j = await r.json(); } catch (e) { j = { error: "the server answered " + r.status }; }
  j.httpStatus = r.status;
  return j;
}

function status(text) { $("status").textContent = text; }

function toast(text) {
  let t = $("toast");
  if (!t) {
    t = document.createElement("div");
    t.id = "toast";
    t.setAttribute("role", "alert");
    document.body.appendChild(t);
  }
  t.textContent = text;
  t.hidden = false;
  clearTimeout(toast.timer);
  toast.timer = setTimeout(() => { t.hidden = true; }, 6000);
}

function showMessages(msgs, title) {
  st.messages = msgs || [];
  const box = $("messages");
  box.textContent = "";
  if (title) {
    const h = document.createElement("div");
    h.textContent = title;
    box.appendChild(h);
  }
  for (const m of st.messages) {
    const d = document.createElement("div");
    d.className = m.level;
    d.textContent = m.line;
    d.dataset.component = m.component || "";
    box.appendChild(d);
  }
  markComponents();
  showTab("messages");
}

// ------------------------------------------------------------- documents ----

function emptyDoc() {
  return { format: "hoplite-model", version: 1, name: "model",
    simulation: { start: 0, stop: 1, step: 1e-4, samples: 1001 },
    system: { name: "model", params: [], ports: [], items: [], connects: [] },
    logs: [], plugins: [] };
}

function curSys() {
  let s = st.doc.system;
  for (const n of st.sys) s = s.items.find((i) => i.name === n).system;
  return s;
}
function sysKey() { return st.sys.join("."); }
function fullName(name) { return st.sys.length ? st.sys.join(".") + "." + name : name; }
function findItem(name) { return curSys().items.find((i) => i.name === name); }

// Mark the shown system and those around it edited (file subsystems are then written
// inline, as the netlist writer does after a change).
function touchSystems() {
  let s = st.doc.system;
  for (const n of st.sys) {
    s = s.items.find((i) => i.name === n).system;
    if ("edited" in s) s.edited = true;
  }
}

function snapshot() {
  st.undo.push(JSON.stringify(st.doc));
  if (st.undo.length > 200) st.undo.shift();
  st.redo = [];
}
function change(fn) {
  snapshot();
  fn();
  touchSystems();
  st.marks.clear();
  draw();
  showProps();
  refreshBlocks();
}

// The blocks of the shown system again from the server (after a change): a connected
// parameter input becomes a port of its block, as hoplite render draws it. Positions stay.
async function refreshBlocks() {
  const key = sysKey(), lay = layoutOf();
  const seq = (refreshBlocks.seq = (refreshBlocks.seq || 0) + 1);
  const r = await api("POST", "/api/layout?system=" + encodeURIComponent(key), st.doc);
  if (!r.ok || seq !== refreshBlocks.seq || sysKey() !== key) return;
  tagTypes(r.layout.blocks, curSys());
  lay.blocks = new Map(r.layout.blocks.map((b) => [b.kind + ":" + b.name, b]));
  draw();
}
function undo() {
  if (!st.undo.length) return;
  st.redo.push(JSON.stringify(st.doc));
  st.doc = JSON.parse(st.undo.pop());
  afterHistory();
}
function redo() {
  if (!st.redo.length) return;
  st.undo.push(JSON.stringify(st.doc));
  st.doc = JSON.parse(st.redo.pop());
  afterHistory();
}
function afterHistory() {
  while (st.sys.length) {
    try { curSys(); break; } catch (e) { st.sys.pop(); }
  }
  st.sel.clear();
  st.selWire = -1;
  draw();
  showProps();
  refreshBlocks();
}

// ----------------------------------------------------------------- layout ----

// The blocks of the shown system as hoplite render lays them out (every port shown). A
// netlist's x/y hints are scaled apart by render; positions the page writes back are
// divided by the same scale, so that a model saved unchanged keeps its numbers.
async function ensureLayout(given) {
  const key = sysKey();
  if (st.layouts.has(key)) return;
  const lay = { scale: 1, pos: new Map(), blocks: new Map(), hints: false };
  const sys = curSys();
  if (sys.items.length || sys.ports.length) {
    const r = given ? { ok: true, layout: given }
      : await api("POST", "/api/layout?system=" + encodeURIComponent(key), st.doc);
    if (r.ok) {
      tagTypes(r.layout.blocks, sys);
      for (const b of r.layout.blocks) {
        lay.blocks.set(b.kind + ":" + b.name, b);
        lay.pos.set(b.kind + ":" + b.name, { x: b.x, y: b.y });
        const it = b.kind === "item" ? sys.items.find((i) => i.name === b.name)
          : sys.ports.find((p) => p.name === b.name);
        if (b.from_hints && it && Math.abs(it.x) > 1e-9) lay.scale = b.x / it.x;
        else if (b.from_hints && it && Math.abs(it.y) > 1e-9) lay.scale = b.y / it.y;
        lay.hints = lay.hints || b.from_hints;
      }
    } else {
      showMessages(r.messages, "the diagram could not be laid out:");
    }
  }
  st.layouts.set(key, lay);
}

function layoutOf() { return st.layouts.get(sysKey()); }
function tagTypes(blocks, sys) {
  const types = new Map(sys.items.map((i) => [i.name, i.type]));
  for (const b of blocks) if (b.kind === "item") b.type = types.get(b.name);
}

// Where a block is drawn (view px): the item's own x/y when it has them, else the layout.
function posOf(kind, obj) {
  const lay = layoutOf();
  if (obj.x !== undefined && obj.y !== undefined && (lay.hints || obj._placed))
    return { x: obj.x * lay.scale, y: obj.y * lay.scale };
  const p = lay.pos.get(kind + ":" + obj.name);
  if (p) return p;
  return { x: (obj.x || 0) * lay.scale, y: (obj.y || 0) * lay.scale };
}

// Store a block's view position into the document. A system laid out automatically gets
// every item's position at once (the netlist needs all of them to keep the drawing).
function setPos(kind, obj, x, y) {
  const lay = layoutOf();
  const sys = curSys();
  if (!lay.hints) {
    for (const it of sys.items) {
      const p = posOf("item", it);
      it.x = round2(p.x / lay.scale);
      it.y = round2(p.y / lay.scale);
    }
    for (const pt of sys.ports) {
      const p = posOf("port", pt);
      pt.x = round2(p.x / lay.scale);
      pt.y = round2(p.y / lay.scale);
    }
    lay.hints = true;
  }
  obj.x = round2(x / lay.scale);
  obj.y = round2(y / lay.scale);
}
function round2(v) { return Math.round(v * 100) / 100; }

// The symbol block of an item: its type's (all ports), or the layout's for a subsystem.
function blockOf(kind, obj) {
  const b = layoutOf().blocks.get(kind + ":" + obj.name);
  // a turned or mirrored block is drawn by the server (refreshBlocks), as render draws it
  const turned = (bb) => (bb.rotate || 0) === (obj.rotate || 0) && (bb.flip || "") === (obj.flip || "");
  if (kind === "item" && obj.type) {
    if (b && b.type === obj.type && turned(b)) return b;
    const s = st.sym[obj.type];
    if (s) return s;
    return { w: 80, h: 56, svg: "", ports: [] };
  }
  if (b) return b;
  if (kind === "port") return { w: 18, h: 18, svg: "", ports: [{ name: obj.name, x: 0, y: 0,
    side: "left", domain: "hydraulic", dir: "power" }] };
  const ports = (obj.system.ports || []).map((p, i) => ({ name: p.name, x: -40,
    y: -20 + 14 * i, side: "left", domain: "hydraulic", dir: "power" }));
  return { w: 80, h: Math.max(56, 16 * (ports.length + 1)), svg: "", ports };
}

// "comp.port" of the shown system -> {kind, obj, port, x, y, side, domain, dir}
function endOf(end) {
  const sys = curSys();
  const dot = end.lastIndexOf(".");
  let kind, obj, pname;
  if (dot < 0) {
    kind = "port";
    obj = sys.ports.find((p) => p.name === end);
    pname = end;
  } else {
    kind = "item";
    obj = sys.items.find((i) => i.name === end.slice(0, dot));
    pname = end.slice(dot + 1);
  }
  if (!obj) return null;
  const b = blockOf(kind, obj);
  const p = b.ports.find((q) => q.name === pname);
  if (!p) return null;
  const at = posOf(kind, obj);
  return { kind, obj, port: pname, x: at.x + p.x, y: at.y + p.y, side: p.side,
    domain: p.domain, dir: p.dir };
}

const LEAD = 14;
function lead(e) {
  const d = { left: [-1, 0], right: [1, 0], top: [0, -1], bottom: [0, 1] }[e.side] || [0, 0];
  return [e.x + d[0] * LEAD, e.y + d[1] * LEAD];
}
function wirePath(a, b) {
  const [ax, ay] = lead(a), [bx, by] = lead(b);
  const mx = (ax + bx) / 2;
  return `M${a.x} ${a.y} L${ax} ${ay} L${mx} ${ay} L${mx} ${by} L${bx} ${by} L${b.x} ${b.y}`;
}

// ------------------------------------------------------------------ drawing ----

function el(tag, attrs, parent) {
  const e = document.createElementNS(SVGNS, tag);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

function draw() {
  const sys = curSys();
  const gB = $("blocks"), gW = $("wires");
  gB.textContent = "";
  gW.textContent = "";
  sys.connects.forEach((c, i) => {
    const a = endOf(c.from), b = endOf(c.to);
    if (!a || !b) return;
    const dom = a.domain === "signal" || b.domain === "signal" ? "signal" : a.domain;
    const p = el("path", { d: wirePath(a, b), class: "wire " + dom +
      (st.selWire === i ? " sel" : ""), stroke: DOMAIN_COLOR[dom] || "#333" }, gW);
    p.dataset.index = i;
    p.dataset.from = c.from;
    p.dataset.to = c.to;
  });
  const blocks = sys.items.map((it) => ["item", it]).concat(
    sys.ports.map((p) => ["port", p]));
  for (const [kind, obj] of blocks) {
    const b = blockOf(kind, obj);
    const at = posOf(kind, obj);
    const g = el("g", { class: "blk", transform: `translate(${at.x} ${at.y})` }, gB);
    g.dataset.kind = kind;
    g.dataset.name = obj.name;
    if (obj.type) g.dataset.type = obj.type;
    if (kind === "item" && st.sel.has(obj.name)) g.classList.add("sel");
    const mark = kind === "item" ? st.marks.get(obj.name) : null;
    if (mark) g.classList.add(mark);
    el("rect", { class: "hit", x: -b.w / 2 - 3, y: -b.h / 2 - 3, width: b.w + 6,
      height: b.h + 6 }, g);
    const sym = el("g", { class: "sym" }, g);
    sym.innerHTML = b.svg;
    for (const p of b.ports) {
      const c = el("circle", { class: "pin", cx: p.x, cy: p.y, r: 6, fill: "transparent" }, g);
      c.dataset.end = kind === "item" ? obj.name + "." + p.name : p.name;
      c.dataset.domain = p.domain;
      const t = el("title", {}, c);
      t.textContent = `${c.dataset.end} (${p.domain}${p.dir === "power" ? "" : ", " + p.dir})`;
    }
    const name = el("text", { class: "cname", x: 0, y: b.h / 2 + 15 }, g);
    name.textContent = obj.name;
    if (mark) {
      const t = el("title", {}, g);
      t.textContent = st.messages.filter((m) => topOf(m.component) === obj.name)
        .map((m) => m.text).join("\n");
    }
  }
  document.body.dataset.nblocks = String(blocks.length);
  document.body.dataset.subsystems = sys.items.filter((i) => i.system).map((i) => i.name).join(",");
  crumbs();
}

function fit() {
  const bb = $("view").getBBox();
  const svg = $("canvas");
  const r = svg.getBoundingClientRect();
  const pad = 40;
  let w = Math.max(bb.width + 2 * pad, 200), h = Math.max(bb.height + 2 * pad, 150);
  const ar = r.width / Math.max(r.height, 1);
  if (w / h < ar) w = h * ar; else h = w / ar;
  const cx = bb.x + bb.width / 2, cy = bb.y + bb.height / 2;
  setViewBox(cx - w / 2, cy - h / 2, w, h);
}
function setViewBox(x, y, w, h) {
  st.vb = { x, y, w, h };
  $("canvas").setAttribute("viewBox", `${x} ${y} ${w} ${h}`);
}
function toView(ev) {
  const svg = $("canvas");
  const p = svg.createSVGPoint();
  p.x = ev.clientX;
  p.y = ev.clientY;
  return p.matrixTransform(svg.getScreenCTM().inverse());
}

function crumbs() {
  const c = $("crumbs");
  c.textContent = "";
  const parts = [st.doc.name || "model"].concat(st.sys);
  parts.forEach((n, i) => {
    const b = document.createElement("button");
    b.textContent = n;
    b.className = "crumb";
    b.disabled = i === parts.length - 1;
    b.title = i < parts.length - 1 ? "leave to " + n : "shown";
    b.onclick = () => leaveTo(i);
    c.appendChild(b);
    if (i < parts.length - 1) c.appendChild(document.createTextNode(" / "));
  });
}

async function enter(name) {
  st.sys.push(name);
  st.sel.clear();
  await ensureLayout();
  draw();
  fit();
  showProps();
}
function leaveTo(depth) {
  st.sys = st.sys.slice(0, depth);
  st.sel.clear();
  draw();
  fit();
  showProps();
}

// The item of the shown system a message's component names.
function topOf(comp) {
  if (!comp) return null;
  const pre = st.sys.length ? st.sys.join(".") + "." : "";
  if (pre && !comp.startsWith(pre)) return null;
  return comp.slice(pre.length).split(".")[0];
}
function markComponents() {
  st.marks.clear();
  for (const m of st.messages) {
    const n = topOf(m.component);
    if (!n) continue;
    if (m.level === "error") st.marks.set(n, "bad");
    else if (m.level === "warning" && !st.marks.has(n)) st.marks.set(n, "warn");
  }
  if (st.doc) draw();
}

// ---------------------------------------------------------------- palette ----

function buildPalette() {
  const q = $("search").value.trim().toLowerCase();
  const ul = $("types");
  ul.textContent = "";
  for (const t of st.reg.types) {
    if (q && !t.name.toLowerCase().includes(q) && !(t.summary || "").toLowerCase().includes(q))
      continue;
    const li = document.createElement("li");
    li.dataset.type = t.name;
    li.title = t.summary || "";
    li.innerHTML = "";
    li.appendChild(document.createTextNode(t.name));
    if (t.origin && t.origin !== "built-in") {
      const s = document.createElement("small");
      s.textContent = " (" + t.origin + ")";
      li.appendChild(s);
    }
    li.addEventListener("pointerdown", (ev) => paletteDrag(ev, t.name));
    li.addEventListener("click", () => showDoc(t.name));
    ul.appendChild(li);
  }
}

function showDoc(name) {
  const t = st.types.get(name);
  if (!t) return;
  for (const li of $("types").children) li.classList.toggle("on", li.dataset.type === name);
  const lines = [t.name + " (" + t.kind + ")", t.summary || "", ""];
  lines.push("ports:");
  for (const p of t.ports)
    lines.push(`  ${p.name}  ${p.domain} ${p.dir}${p.optional ? ", optional" : ""}` +
      `${p.multi ? ", multi" : ""}  ${p.summary || ""}`);
  lines.push("parameters:");
  for (const p of t.params)
    lines.push(`  ${p.name} = ${p.text ? p.default_text || "" : fmtNum(p.default)}` +
      ` ${p.unit || ""}  ${p.summary || ""}`);
  if (t.equations) lines.push("", t.equations);
  $("doc").textContent = lines.join("\n");
}

function uniqueName(base, taken) {
  const stem = base.replace(/_\d+$/, "");
  if (!taken.has(base)) return base;
  for (let i = 1; ; i++) if (!taken.has(stem + "_" + i)) return stem + "_" + i;
}
function takenNames() {
  const sys = curSys();
  return new Set(sys.items.map((i) => i.name).concat(sys.ports.map((p) => p.name)));
}

// Drag a type from the palette onto the canvas: placed where the pointer is let go.
function paletteDrag(ev, type) {
  ev.preventDefault();
  showDoc(type);
  const ghost = document.createElement("div");
  ghost.textContent = type;
  ghost.className = "drag-ghost";
  Object.assign(ghost.style, { position: "fixed", pointerEvents: "none", background: "#dde6f3",
    padding: "2px 6px", left: ev.clientX + "px", top: ev.clientY + "px", zIndex: 10 });
  document.body.appendChild(ghost);
  const move = (e) => { ghost.style.left = e.clientX + 8 + "px"; ghost.style.top = e.clientY + 8 + "px"; };
  const up = (e) => {
    document.removeEventListener("pointermove", move);
    document.removeEventListener("pointerup", up);
    ghost.remove();
    const r = $("canvas").getBoundingClientRect();
    if (e.clientX < r.left || e.clientX > r.right || e.clientY < r.top || e.clientY > r.bottom)
      return;
    const p = toView(e);
    place(type, p.x, p.y);
  };
  document.addEventListener("pointermove", move);
  document.addEventListener("pointerup", up);
}

function place(type, x, y) {
  const base = type.split(".").pop().replace(/^hydraulic_|^signal_/, "");
  change(() => {
    const it = { name: uniqueName(base, takenNames()), type, params: [], starts: [] };
    curSys().items.push(it);
    it._placed = true;
    setPos("item", it, x, y);
    delete it._placed;
    st.sel = new Set([it.name]);
  });
  status("placed " + [...st.sel][0]);
}

// ----------------------------------------------------------- canvas events ----

function canvasDown(ev) {
  if (ev.button === 1 || (ev.button === 0 && ev.altKey)) return panStart(ev);
  if (ev.button !== 0) return;
  const t = ev.target;
  if (t.classList.contains("pin")) return connectStart(ev, t.dataset.end);
  const g = t.closest(".blk");
  if (g && g.dataset.kind === "item") return blockDown(ev, g.dataset.name);
  if (g && g.dataset.kind === "port") return blockDown(ev, g.dataset.name, "port");
  if (t.classList.contains("wire")) {
    st.sel.clear();
    st.selWire = +t.dataset.index;
    showSel();
    showProps();
    return;
  }
  bandStart(ev);
}

function blockDown(ev, name, kind = "item") {
  // a second press on the same block soon after the first: a double click (the drawing is
  // made anew at every press, so the browser's own dblclick does not reach it)
  const now = performance.now(), last = st.lastDown || {};
  st.lastDown = { name, t: now };
  if (kind === "item" && last.name === name && now - last.t < 450) {
    const it = findItem(name);
    st.lastDown = {};
    if (it && it.system) { enter(name); return; }
  }
  if (kind === "item") {
    if (ev.shiftKey || ev.ctrlKey) {
      if (st.sel.has(name)) st.sel.delete(name); else st.sel.add(name);
    } else if (!st.sel.has(name)) {
      st.sel = new Set([name]);
    }
  }
  st.selWire = -1;
  const p0 = toView(ev);
  const sys = curSys();
  const moving = kind === "item" ? [...st.sel].map((n) => ["item", sys.items.find((i) => i.name === n)])
    : [["port", sys.ports.find((p) => p.name === name)]];
  const start = moving.map(([k, o]) => posOf(k, o));
  let moved = false;
  const move = (e) => {
    const p = toView(e);
    const dx = p.x - p0.x, dy = p.y - p0.y;
    if (!moved && Math.hypot(dx, dy) < 2) return;
    if (!moved) { snapshot(); moved = true; }
    moving.forEach(([k, o], i) => setPos(k, o, start[i].x + dx, start[i].y + dy));
    draw();
  };
  const up = () => {
    document.removeEventListener("pointermove", move);
    document.removeEventListener("pointerup", up);
    if (moved) {
      touchSystems();
      draw();
    }
  };
  document.addEventListener("pointermove", move);
  document.addEventListener("pointerup", up);
  showSel();
  showProps();
}

// The selection shown without drawing anew (a click must stay cheap on a big model).
function showSel() {
  for (const g of $("blocks").children)
    g.classList.toggle("sel", g.dataset.kind === "item" && st.sel.has(g.dataset.name));
  for (const w of $("wires").children) w.classList.toggle("sel", +w.dataset.index === st.selWire);
  document.body.dataset.selected = [...st.sel].join(",");
}

function bandStart(ev) {
  const p0 = toView(ev);
  const band = $("band");
  if (!ev.shiftKey) st.sel.clear();
  st.selWire = -1;
  const move = (e) => {
    const p = toView(e);
    band.setAttribute("x", Math.min(p0.x, p.x));
    band.setAttribute("y", Math.min(p0.y, p.y));
    band.setAttribute("width", Math.abs(p.x - p0.x));
    band.setAttribute("height", Math.abs(p.y - p0.y));
  };
  const up = (e) => {
    document.removeEventListener("pointermove", move);
    document.removeEventListener("pointerup", up);
    const p = toView(e);
    const x0 = Math.min(p0.x, p.x), x1 = Math.max(p0.x, p.x);
    const y0 = Math.min(p0.y, p.y), y1 = Math.max(p0.y, p.y);
    band.setAttribute("width", 0);
    band.setAttribute("height", 0);
    if (x1 - x0 > 3 || y1 - y0 > 3)
      for (const it of curSys().items) {
        const at = posOf("item", it);
        if (at.x >= x0 && at.x <= x1 && at.y >= y0 && at.y <= y1) st.sel.add(it.name);
      }
    draw();
    showProps();
  };
  document.addEventListener("pointermove", move);
  document.addEventListener("pointerup", up);
}

function panStart(ev) {
  ev.preventDefault();
  const x0 = ev.clientX, y0 = ev.clientY, vb = { ...st.vb };
  const r = $("canvas").getBoundingClientRect();
  const k = vb.w / r.width;
  const move = (e) => setViewBox(vb.x - (e.clientX - x0) * k, vb.y - (e.clientY - y0) * k, vb.w, vb.h);
  const up = () => {
    document.removeEventListener("pointermove", move);
    document.removeEventListener("pointerup", up);
  };
  document.addEventListener("pointermove", move);
  document.addEventListener("pointerup", up);
}

function canvasWheel(ev) {
  ev.preventDefault();
  const p = toView(ev);
  const f = ev.deltaY > 0 ? 1.15 : 1 / 1.15;
  const vb = st.vb;
  setViewBox(p.x - (p.x - vb.x) * f, p.y - (p.y - vb.y) * f, vb.w * f, vb.h * f);
}

function connectStart(ev, from) {
  ev.preventDefault();
  const a = endOf(from);
  if (!a) return;
  const ghost = $("ghost");
  const move = (e) => {
    const p = toView(e);
    ghost.setAttribute("d", `M${a.x} ${a.y} L${p.x} ${p.y}`);
  };
  const up = (e) => {
    document.removeEventListener("pointermove", move);
    document.removeEventListener("pointerup", up);
    ghost.setAttribute("d", "");
    const t = document.elementFromPoint(e.clientX, e.clientY);
    if (t && t.classList.contains("pin") && t.dataset.end !== from) tryConnect(from, t.dataset.end);
    else if (t && t.closest(".blk") && t.closest(".blk").dataset.kind === "item")
      chooseInput(from, t.closest(".blk").dataset.name, e.clientX, e.clientY);
  };
  document.addEventListener("pointermove", move);
  document.addEventListener("pointerup", up);
}

// A wire let go on a block's body: choose which of its ports or parameter inputs (Hopsan's
// input variables: a connected signal replaces the parameter's value) it goes to.
function chooseInput(from, name, x, y) {
  const it = findItem(name);
  const a = endOf(from);
  if (!it || !it.type || !a || name === from.split(".")[0]) return;
  const t = st.types.get(it.type);
  const opts = t.ports.filter((p) => p.domain === a.domain && (a.domain !== "signal" || p.dir !== a.dir))
    .map((p) => p.name);
  if (a.domain === "signal" && a.dir === "out")
    for (const p of t.params) if (p.input) opts.push(p.name);
  closeChooser();
  const box = document.createElement("div");
  box.id = "chooser";
  Object.assign(box.style, { left: x + "px", top: y + "px" });
  const h = document.createElement("div");
  h.textContent = `${from} to ${name}.`;
  box.appendChild(h);
  for (const o of opts) {
    const b = document.createElement("button");
    b.textContent = o;
    b.dataset.port = o;
    b.onclick = () => { closeChooser(); tryConnect(from, name + "." + o); };
    box.appendChild(b);
  }
  if (!opts.length) h.textContent = `${name} has no ${a.domain} input for ${from}`;
  document.body.appendChild(box);
  setTimeout(() => document.addEventListener("pointerdown", closeOutside), 0);
}
function closeOutside(e) { if (!e.target.closest("#chooser")) closeChooser(); }
function closeChooser() {
  const c = $("chooser");
  if (c) c.remove();
  document.removeEventListener("pointerdown", closeOutside);
}

// The errors of a check, as the set of their lines.
async function checkErrors(doc) {
  const r = await api("POST", "/api/check", doc);
  return (r.messages || []).filter((m) => m.level === "error");
}

// A new connection is checked by the library (hoplite check's rules and messages): it is
// refused when the model checked with it has an error the model without it has not.
async function tryConnect(from, to) {
  const sys = curSys();
  if (sys.connects.some((c) => (c.from === from && c.to === to) || (c.from === to && c.to === from)))
    return;
  const before = new Set((await checkErrors(st.doc)).map((m) => m.text));
  const cand = JSON.parse(JSON.stringify(st.doc));
  let s = cand.system;
  for (const n of st.sys) s = s.items.find((i) => i.name === n).system;
  s.connects.push({ from, to });
  const added = (await checkErrors(cand)).filter((m) => !before.has(m.text));
  if (added.length) {
    toast("connection refused: " + added[0].text);
    showMessages(added, `${from} – ${to}: connection refused`);
    status("connection refused");
    return;
  }
  change(() => { curSys().connects.push({ from, to }); });
  status(`connected ${from} – ${to}`);
}

// -------------------------------------------------------------- keyboard ----

function keydown(ev) {
  const tag = (ev.target.tagName || "").toLowerCase();
  if (tag === "input" || tag === "textarea" || tag === "select") return;
  const k = ev.key.toLowerCase();
  if ((ev.ctrlKey || ev.metaKey) && k === "z" && !ev.shiftKey) { ev.preventDefault(); undo(); }
  else if ((ev.ctrlKey || ev.metaKey) && (k === "y" || (k === "z" && ev.shiftKey))) { ev.preventDefault(); redo(); }
  else if ((ev.ctrlKey || ev.metaKey) && k === "c") copySel();
  else if ((ev.ctrlKey || ev.metaKey) && k === "v") paste();
  else if ((ev.ctrlKey || ev.metaKey) && k === "a") {
    ev.preventDefault();
    st.sel = new Set(curSys().items.map((i) => i.name));
    draw();
  } else if (k === "delete" || k === "backspace") deleteSel();
  else if ((ev.ctrlKey || ev.metaKey) && k === "g") { ev.preventDefault(); groupSel(); }
  else if (k === "r" && !ev.ctrlKey && !ev.metaKey && !ev.altKey) orientSel("rotate");
  else if (k === "f" && !ev.ctrlKey && !ev.metaKey && !ev.altKey) orientSel("flip");
  else if (k === "escape") { st.sel.clear(); st.selWire = -1; draw(); showProps(); }
}

// R turns the selected blocks a quarter clockwise, F mirrors them left-right (the netlist's
// rotate= and flip=, docs/netlist.md); undo-able like every change.
function orientSel(what) {
  const items = curSys().items.filter((i) => st.sel.has(i.name));
  if (!items.length) return;
  change(() => {
    for (const it of items) {
      if (what === "rotate") it.rotate = ((it.rotate || 0) + 90) % 360;
      else it.flip = it.flip ? "" : "h";
      if (!it.rotate) delete it.rotate;
      if (!it.flip) delete it.flip;
    }
  });
}

// Ctrl+G (or "Group"): the selected blocks become an inline subsystem of the shown system
// (the netlist's <subsystem>, docs/netlist.md), in their place. Connections between them
// go inside; each end inside joined to something outside becomes a boundary port of the
// subsystem (one per inner end, named comp_port), wired inside to that end and outside to
// what it was joined to, so the circuit's nodes stay the same. Logged variables of the
// moved blocks get the subsystem's name in front. Undo-able like every change.
function groupSel() {
  const sys = curSys();
  const moved = sys.items.filter((i) => st.sel.has(i.name));
  if (!moved.length) return;
  const inside = new Set(moved.map((i) => i.name));
  const compOf = (e) => { const k = e.lastIndexOf("."); return k < 0 ? null : e.slice(0, k); };
  const isIn = (e) => inside.has(compOf(e));
  change(() => {
    const name = uniqueName("group", takenNames());
    const sub = { name, params: [], ports: [], items: moved, connects: [] };
    const portOf = new Map(); // inner end -> boundary port name
    const boundary = (end) => {
      if (!portOf.has(end)) {
        const taken = new Set(moved.map((i) => i.name).concat(sub.ports.map((p) => p.name)));
        const pn = uniqueName(end.replace(".", "_"), taken);
        portOf.set(end, pn);
        sub.ports.push({ name: pn });
        sub.connects.push({ from: end, to: pn });
      }
      return name + "." + portOf.get(end);
    };
    const outside = [];
    for (const c of sys.connects) {
      const a = isIn(c.from), b = isIn(c.to);
      if (a && b) sub.connects.push(c);
      else if (a) outside.push({ from: boundary(c.from), to: c.to });
      else if (b) outside.push({ from: c.from, to: boundary(c.to) });
      else outside.push(c);
    }
    // inside, the blocks keep where they were drawn; the boundary ports go to their left,
    // one under the other; the subsystem's block goes where they were (their mean)
    const lay = layoutOf();
    const at = moved.map((i) => posOf("item", i));
    moved.forEach((i, k) => { i.x = round2(at[k].x / lay.scale); i.y = round2(at[k].y / lay.scale); });
    const x0 = Math.min(...moved.map((i) => i.x)) - 80, y0 = Math.min(...moved.map((i) => i.y));
    sub.ports.forEach((p, k) => { p.x = x0; p.y = round2(y0 + 40 * k); });
    const cx = at.reduce((s, p) => s + p.x, 0) / at.length, cy = at.reduce((s, p) => s + p.y, 0) / at.length;
    const item = { name, system: sub, params: [] };
    sys.items = sys.items.filter((i) => !inside.has(i.name));
    sys.items.push(item);
    sys.connects = outside;
    item._placed = true;
    setPos("item", item, cx, cy);
    delete item._placed;
    const prefix = st.sys.length ? st.sys.join(".") + "." : "";
    st.doc.logs = st.doc.logs.map((v) => {
      const rest = v.startsWith(prefix) ? v.slice(prefix.length) : null;
      return rest !== null && inside.has(rest.split(".")[0]) ? prefix + name + "." + rest : v;
    });
    st.sel = new Set([name]);
  });
  status("grouped into " + [...st.sel][0]);
}

function deleteSel() {
  if (st.selWire >= 0) {
    const i = st.selWire;
    st.selWire = -1;
    change(() => { curSys().connects.splice(i, 1); });
    return;
  }
  if (!st.sel.size) return;
  const gone = new Set(st.sel);
  const hit = (e) => gone.has(e.slice(0, Math.max(e.lastIndexOf("."), 0)));
  change(() => {
    const sys = curSys();
    sys.items = sys.items.filter((i) => !gone.has(i.name));
    sys.connects = sys.connects.filter((c) => !hit(c.from) && !hit(c.to));
    st.sel.clear();
  });
}

function copySel() {
  if (!st.sel.size) return;
  const sys = curSys();
  const names = new Set(st.sel);
  const own = (e) => names.has(e.slice(0, Math.max(e.lastIndexOf("."), 0)));
  st.clip = {
    items: sys.items.filter((i) => names.has(i.name)).map((i) => ({ item: JSON.parse(JSON.stringify(i)),
      at: posOf("item", i) })),
    connects: sys.connects.filter((c) => own(c.from) && own(c.to)).map((c) => ({ ...c })),
  };
  status(`copied ${st.clip.items.length}`);
}

function paste() {
  if (!st.clip) return;
  change(() => {
    const sys = curSys();
    const taken = takenNames();
    const rename = new Map();
    st.sel.clear();
    for (const { item, at } of st.clip.items) {
      const it = JSON.parse(JSON.stringify(item));
      it.name = uniqueName(item.name, taken);
      taken.add(it.name);
      rename.set(item.name, it.name);
      sys.items.push(it);
      it._placed = true;
      setPos("item", it, at.x + 40, at.y + 40);
      delete it._placed;
      st.sel.add(it.name);
    }
    const re = (e) => { const d = e.lastIndexOf("."); return rename.get(e.slice(0, d)) + e.slice(d); };
    for (const c of st.clip.connects) sys.connects.push({ from: re(c.from), to: re(c.to) });
  });
}

// ------------------------------------------------------------ properties ----

function fmtNum(v) {
  if (v === null || v === undefined) return "";
  if (typeof v !== "number") return String(v);
  if (v === 0) return "0";
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e6 ? String(+v.toPrecision(6)) : v.toExponential(4).replace(/\.?0+e/, "e");
}

function row(tbody, cells) {
  const tr = document.createElement("tr");
  for (const c of cells) {
    const td = document.createElement("td");
    if (c instanceof Node) td.appendChild(c); else td.textContent = c;
    tr.appendChild(td);
  }
  tbody.appendChild(tr);
  return tr;
}
function input(value, onchange, attrs = {}) {
  const i = document.createElement("input");
  i.value = value;
  for (const k in attrs) i.setAttribute(k, attrs[k]);
  i.addEventListener("change", () => onchange(i.value, i));
  return i;
}

function showProps() {
  const body = $("props-body");
  body.textContent = "";
  if (st.sel.size === 1) {
    const it = findItem([...st.sel][0]);
    if (it) return itemProps(body, it);
  }
  if (st.sel.size > 1) {
    $("props-title").textContent = `${st.sel.size} components`;
    return;
  }
  systemProps(body);
}

function paramMap(list) { return new Map((list || []).map((p) => [p.name, p.value])); }

function setParam(list, name, value) {
  const i = list.findIndex((p) => p.name === name);
  if (value === "") { if (i >= 0) list.splice(i, 1); }
  else if (i >= 0) list[i].value = value;
  else list.push({ name, value });
}

function itemProps(body, it) {
  $("props-title").textContent = it.name;
  const tb = document.createElement("table");
  body.appendChild(tb);
  row(tb, ["name", input(it.name, (v) => rename(it, v), { "data-field": "name" })]);
  if (it.type) {
    row(tb, ["type", it.type]);
    const t = st.types.get(it.type);
    const vals = paramMap(it.params);
    for (const p of (t ? t.params : [])) {
      const inp = input(vals.get(p.name) || "", (v) => {
        change(() => { setParam(findItem(it.name).params, p.name, v.trim()); });
        validate();
      }, { placeholder: p.text ? p.default_text || "" : fmtNum(p.default),
        "data-param": p.name, title: p.summary || "" });
      const lo = p.min === null ? "" : fmtNum(p.min), hi = p.max === null ? "" : fmtNum(p.max);
      const range = document.createElement("div");
      range.className = "range";
      range.textContent = lo !== "" || hi !== "" ? `[${lo || "-∞"}, ${hi || "∞"}]` : "";
      const cell = document.createElement("div");
      cell.appendChild(inp);
      cell.appendChild(range);
      const err = document.createElement("div");
      err.className = "err";
      err.dataset.errFor = p.name;
      cell.appendChild(err);
      const unit = document.createElement("span");
      unit.className = "unit";
      unit.textContent = p.unit === "*" ? "any" : p.unit || "";
      const tr = row(tb, [p.name, cell, unit]);
      tr.title = p.summary || "";
    }
  } else {
    row(tb, ["subsystem", it.system.file ? it.system.file : "(inline)"]);
    const ov = document.createElement("div");
    ov.textContent = "parameter overrides (name = value):";
    body.appendChild(ov);
    body.appendChild(pairsEditor(it.params, (list) => { change(() => { findItem(it.name).params = list; }); validate(); }));
    const b = document.createElement("button");
    b.textContent = "Enter subsystem";
    b.onclick = () => enter(it.name);
    body.appendChild(b);
  }
  markFields();
}

function rename(it, v) {
  v = v.trim();
  if (!v || v === it.name) return;
  if (takenNames().has(v)) { toast(`a component '${v}' is there already`); showProps(); return; }
  const old = it.name;
  change(() => {
    const sys = curSys();
    const item = sys.items.find((i) => i.name === old);
    item.name = v;
    const re = (e) => (e.startsWith(old + ".") ? v + e.slice(old.length) : e);
    for (const c of sys.connects) { c.from = re(c.from); c.to = re(c.to); }
    if (!st.sys.length) st.doc.logs = st.doc.logs.map(re);
    st.sel = new Set([v]);
  });
}

function pairsEditor(list, onchange) {
  const tb = document.createElement("table");
  const items = (list || []).map((p) => ({ ...p }));
  const emit = () => onchange(items.filter((p) => p.name).map((p) => ({ name: p.name, value: p.value })));
  items.forEach((p, i) => {
    const err = document.createElement("div");
    err.className = "err";
    err.dataset.errFor = p.name;
    const val = input(p.value, (v) => { items[i].value = v; emit(); }, { "data-param": p.name });
    const cell = document.createElement("div");
    cell.appendChild(val);
    cell.appendChild(err);
    row(tb, [input(p.name, (v) => { items[i].name = v.trim(); emit(); }), cell]);
  });
  const nn = input("", () => {}, { placeholder: "new name" }), nv = input("", () => {}, { placeholder: "value" });
  const add = document.createElement("button");
  add.textContent = "+";
  add.onclick = () => { if (nn.value.trim()) { items.push({ name: nn.value.trim(), value: nv.value }); emit(); } };
  row(tb, [nn, nv, add]);
  return tb;
}

function systemProps(body) {
  const sys = curSys();
  $("props-title").textContent = st.sys.length ? "subsystem " + st.sys.join(".") : "Model";
  const tb = document.createElement("table");
  body.appendChild(tb);
  if (!st.sys.length) {
    row(tb, ["name", input(st.doc.name, (v) => change(() => { st.doc.name = v; st.doc.system.name = v; }),
      { "data-field": "model-name" })]);
    const sim = st.doc.simulation;
    for (const k of ["start", "stop", "step", "samples"])
      row(tb, [k, input(fmtNum(sim[k]), (v) => {
        const n = Number(v);
        if (!Number.isFinite(n)) { toast(`${k}: not a number`); return; }
        change(() => { st.doc.simulation[k] = n; });
      }, { "data-sim": k }), k === "samples" ? "" : "s"]);
  }
  const h = document.createElement("div");
  h.textContent = "system parameters:";
  body.appendChild(h);
  body.appendChild(pairsEditor(sys.params, (list) => { change(() => { curSys().params = list; }); validate(); }));
  if (!st.sys.length) {
    const l = document.createElement("div");
    l.textContent = "logged variables (one a line):";
    body.appendChild(l);
    const ta = document.createElement("textarea");
    ta.id = "logs";
    ta.rows = 4;
    ta.cols = 32;
    ta.value = st.doc.logs.join("\n");
    ta.addEventListener("change", () => change(() => {
      st.doc.logs = ta.value.split(/\s+/).filter((x) => x);
    }));
    body.appendChild(ta);
  }
  markFields();
}

// Parameter problems of the last check on their fields: a wrong unit, a bad expression.
function markFields() {
  const selName = st.sel.size === 1 ? fullName([...st.sel][0]) : null;
  for (const inp of $("props-body").querySelectorAll("input[data-param]")) {
    const name = inp.dataset.param;
    const msgs = st.messages.filter((m) => m.level === "error" && m.variable === name &&
      (selName ? m.component === selName : !m.component || m.component === st.sys.join(".")));
    inp.classList.toggle("bad", msgs.length > 0);
    const err = inp.parentNode.querySelector(".err");
    if (err) err.textContent = msgs.map((m) => m.text).join(" ");
  }
}

async function validate() {
  const r = await api("POST", "/api/check", st.doc);
  st.messages = r.messages || [];
  markComponents();
  markFields();
  return r;
}

// ---------------------------------------------------------------- files ----

async function loadFiles() {
  const r = await api("GET", "/api/files");
  const sel = $("files");
  for (const f of r.files || []) {
    const o = document.createElement("option");
    o.value = f;
    o.textContent = f;
    sel.appendChild(o);
  }
}

async function openFile(path) {
  const t0 = performance.now();
  status("opening " + path + "…");
  const r = await api("GET", "/api/open?path=" + encodeURIComponent(path));
  if (!r.model) {
    showMessages(r.messages || [{ level: "error", line: r.error || "cannot open " + path }],
      "cannot open " + path);
    status("");
    return;
  }
  st.doc = r.model;
  st.path = path;
  st.sys = [];
  st.layouts.clear();
  st.undo = [];
  st.redo = [];
  st.sel.clear();
  st.marks.clear();
  await ensureLayout(r.layout);
  draw();
  fit();
  showProps();
  $("savepath").value = /\.xml$/.test(path) ? path : path.replace(/\.[^.]*$/, "") + ".xml";
  // until the drawing is on the screen: the frame after the next one has painted it
  await new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
  const ms = performance.now() - t0;
  document.body.dataset.serverMs = (1000 * r.load_s).toFixed(1);
  document.body.dataset.openMs = ms.toFixed(1);
  document.body.dataset.opened = path;
  status(`opened ${path} (${ms.toFixed(0)} ms)`);
  showMessages(r.messages, "");
}

async function save() {
  const path = $("savepath").value.trim();
  if (!path) { toast("give a path to save to"); return; }
  const r = await api("POST", "/api/save?path=" + encodeURIComponent(path), st.doc);
  if (r.ok) {
    status(r.written ? "saved " + path : path + " unchanged: not written");
    document.body.dataset.saved = path;
  } else {
    showMessages(r.messages || [{ level: "error", line: r.error }], "not saved:");
    status("not saved");
  }
}

// ----------------------------------------------------------------- runs ----

async function runModel() {
  if (st.busy) return;
  st.busy = true;
  status("starting…");
  const r = await api("POST", "/api/run", st.doc);
  if (!r.ok) {
    st.busy = false;
    showMessages(r.messages || [{ level: "error", line: r.error }], "the run did not start:");
    status("not run");
    return;
  }
  const id = r.run;
  const es = new EventSource("/api/events?run=" + id);
  document.body.dataset.running = String(id);
  es.addEventListener("progress", (e) => {
    const p = JSON.parse(e.data);
    $("progress").value = p.steps_total ? p.steps_done / p.steps_total : 0;
    status(`run ${id}: t = ${fmtNum(p.time)} s`);
  });
  es.addEventListener("done", async (e) => {
    es.close();
    const p = JSON.parse(e.data);
    $("progress").value = 1;
    const res = await api("GET", "/api/results?run=" + id);
    st.busy = false;
    delete document.body.dataset.running;
    if (!res.time) { status("no results"); return; }
    addRun(res);
    status(`run ${id} ${p.ok ? "done" : "stopped: " + p.status} (${fmtNum(p.wall)} s)`);
    if (res.messages && res.messages.length) showMessages(res.messages, `run ${id}:`);
    document.body.dataset.lastSteps = String(p.steps_total);
    document.body.dataset.lastRun = String(id);
    showTab("plot");
  });
  es.onerror = () => {
    if (st.busy) { es.close(); st.busy = false; status("the event stream broke"); }
  };
}

function addRun(res) {
  const vars = new Map(res.vars.map((v) => [v.name, { unit: v.unit, values: v.values }]));
  const label = `run ${res.run}`;
  st.runs.push({ id: res.run, label, time: res.time, vars, show: true });
  for (const r of st.runs.slice(0, -1)) r.overlay = r.overlay || false;
  if (![...st.plotVars].some((n) => vars.has(n))) {
    st.plotVars = new Set(res.vars.slice(0, 1).map((v) => v.name));
  }
  st.xr = null;
  st.yr = null;
  plotSide();
  plot();
}

// ----------------------------------------------------------------- plots ----

function unitChoice(si) {
  const opts = DISPLAY_UNITS[si];
  if (!opts) return [si || "", 1];
  const want = st.units[si] || (si === "Pa" ? "bar" : si === "m^3/s" ? "L/min" : si === "m" ? "mm" : opts[0][0]);
  return opts.find((o) => o[0] === want) || opts[0];
}

function plotSide() {
  const last = st.runs[st.runs.length - 1];
  const vars = $("vars"), units = $("units"), runs = $("runs");
  vars.textContent = "";
  units.textContent = "";
  runs.textContent = "";
  if (!last) return;
  const seen = new Set();
  for (const [name, v] of last.vars) {
    const lab = document.createElement("label");
    const cb = document.createElement("input");
    cb.type = "checkbox";
    cb.checked = st.plotVars.has(name);
    cb.dataset.var = name;
    cb.onchange = () => { if (cb.checked) st.plotVars.add(name); else st.plotVars.delete(name); plot(); };
    lab.appendChild(cb);
    lab.appendChild(document.createTextNode(" " + name));
    vars.appendChild(lab);
    vars.appendChild(document.createElement("br"));
    if (DISPLAY_UNITS[v.unit] && !seen.has(v.unit)) {
      seen.add(v.unit);
      const s = document.createElement("select");
      s.dataset.si = v.unit;
      for (const [u] of DISPLAY_UNITS[v.unit]) {
        const o = document.createElement("option");
        o.value = u;
        o.textContent = u;
        s.appendChild(o);
      }
      s.value = unitChoice(v.unit)[0];
      s.onchange = () => { st.units[v.unit] = s.value; st.yr = null; plot(); };
      const l = document.createElement("label");
      l.textContent = v.unit + " in ";
      l.appendChild(s);
      units.appendChild(l);
      units.appendChild(document.createTextNode(" "));
    }
  }
  for (const r of st.runs) {
    const lab = document.createElement("label");
    const cb = document.createElement("input");
    cb.type = "checkbox";
    cb.checked = r === last || r.overlay;
    cb.dataset.run = r.id;
    cb.onchange = () => { r.overlay = cb.checked; plot(); };
    lab.appendChild(cb);
    lab.appendChild(document.createTextNode(" " + r.label));
    runs.appendChild(lab);
    runs.appendChild(document.createTextNode(" "));
  }
}

function niceTicks(a, b, n) {
  if (!(b > a)) { b = a + 1; }
  const step0 = (b - a) / n, mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 5, 10].map((k) => k * mag).find((s) => s >= step0);
  const out = [];
  for (let v = Math.ceil(a / step) * step; v <= b + step * 1e-9; v += step) out.push(+v.toPrecision(12));
  return out;
}

const COLORS = ["#1f4e9c", "#c82828", "#2e7d32", "#7b1fa2", "#ef8f00", "#00838f", "#5d4037"];

function series() {
  const last = st.runs[st.runs.length - 1];
  const out = [];
  let ci = 0;
  for (const name of st.plotVars) {
    const color = COLORS[ci++ % COLORS.length];
    for (const r of st.runs) {
      if (r !== last && !r.overlay) continue;
      const v = r.vars.get(name);
      if (!v) continue;
      const [u, f] = unitChoice(v.unit);
      out.push({ name, run: r, unit: u, f, t: r.time, y: v.values, color, dash: r !== last });
    }
  }
  return out;
}

function plot() {
  const svg = $("chart");
  svg.textContent = "";
  const ss = series();
  const r = svg.getBoundingClientRect();
  const W = Math.max(r.width, 300), H = Math.max(r.height, 150);
  svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  const L = 64, R = 12, T = 10, B = 28;
  if (!ss.length) { readout(null); return; }
  let t0 = Infinity, t1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const s of ss) { t0 = Math.min(t0, s.t[0]); t1 = Math.max(t1, s.t[s.t.length - 1]); }
  if (st.xr) { t0 = st.xr[0]; t1 = st.xr[1]; }
  for (const s of ss)
    for (let i = 0; i < s.t.length; i++)
      if (s.t[i] >= t0 && s.t[i] <= t1) { const v = s.y[i] / s.f; if (v < y0) y0 = v; if (v > y1) y1 = v; }
  if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
  const pad = (y1 - y0) * 0.05;
  y0 -= pad; y1 += pad;
  if (st.yr) { y0 = st.yr[0]; y1 = st.yr[1]; }
  svg.dataset.range = JSON.stringify([t0, t1, y0, y1]);
  const X = (t) => L + (t - t0) / (t1 - t0) * (W - L - R);
  const Y = (v) => T + (1 - (v - y0) / (y1 - y0)) * (H - T - B);
  st.plotMap = { X, Y, t0, t1, y0, y1, L, R, W, H, T, B };
  for (const v of niceTicks(y0, y1, 6)) {
    el("line", { x1: L, x2: W - R, y1: Y(v), y2: Y(v), stroke: "#eee" }, svg);
    const t = el("text", { x: L - 4, y: Y(v) + 4, "text-anchor": "end", "font-size": 11 }, svg);
    t.textContent = fmtNum(v);
  }
  for (const v of niceTicks(t0, t1, 8)) {
    el("line", { x1: X(v), x2: X(v), y1: T, y2: H - B, stroke: "#eee" }, svg);
    const t = el("text", { x: X(v), y: H - B + 14, "text-anchor": "middle", "font-size": 11 }, svg);
    t.textContent = fmtNum(v);
  }
  el("rect", { x: L, y: T, width: W - L - R, height: H - T - B, fill: "none", stroke: "#999" }, svg);
  const unitsShown = [...new Set(ss.map((s) => s.unit))].join(", ");
  const yl = el("text", { x: 4, y: T + 10, "font-size": 11 }, svg);
  yl.textContent = unitsShown;
  const xl = el("text", { x: W - R, y: H - 4, "text-anchor": "end", "font-size": 11 }, svg);
  xl.textContent = "time, s";
  const clip = el("clipPath", { id: "plotclip" }, svg);
  el("rect", { x: L, y: T, width: W - L - R, height: H - T - B }, clip);
  for (const s of ss) {
    let d = "";
    for (let i = 0; i < s.t.length; i++) d += (i ? "L" : "M") + X(s.t[i]).toFixed(1) + " " + Y(s.y[i] / s.f).toFixed(1);
    const p = el("path", { d, fill: "none", stroke: s.color, "stroke-width": 1.6,
      "clip-path": "url(#plotclip)" }, svg);
    if (s.dash) p.setAttribute("stroke-dasharray", "5 3");
    p.dataset.var = s.name;
    p.dataset.run = s.run.id;
  }
  el("line", { id: "cursor", x1: -10, x2: -10, y1: T, y2: H - B, stroke: "#555" }, svg);
  readout(null);
}

// The values at time t (the nearest sample), or the final values when t is null.
function readout(t) {
  const box = $("readout");
  box.textContent = "";
  const ss = series();
  const head = document.createElement("div");
  head.textContent = t === null ? "final values" : `t = ${fmtNum(t)} s`;
  box.appendChild(head);
  for (const s of ss) {
    let i = s.t.length - 1;
    if (t !== null) {
      let lo = 0, hi = s.t.length - 1;
      while (hi - lo > 1) { const m = (lo + hi) >> 1; if (s.t[m] < t) lo = m; else hi = m; }
      i = Math.abs(s.t[lo] - t) < Math.abs(s.t[hi] - t) ? lo : hi;
    }
    const v = s.y[i] / s.f;
    const d = document.createElement("div");
    d.className = "value";
    d.dataset.var = s.name;
    d.dataset.run = s.run.id;
    d.dataset.value = String(v);
    d.dataset.unit = s.unit;
    d.textContent = `${s.name} (${s.run.label}) = ${fmtNum(+v.toPrecision(4))} ${s.unit}`;
    box.appendChild(d);
  }
}

function chartEvents() {
  const svg = $("chart");
  svg.addEventListener("pointermove", (ev) => {
    const m = st.plotMap;
    if (!m) return;
    const r = svg.getBoundingClientRect();
    const x = (ev.clientX - r.left) * (m.W / r.width);
    if (x < m.L || x > m.W - m.R) return;
    const t = m.t0 + (x - m.L) / (m.W - m.L - m.R) * (m.t1 - m.t0);
    const c = $("cursor");
    if (c) { c.setAttribute("x1", x); c.setAttribute("x2", x); }
    readout(t);
  });
  svg.addEventListener("pointerleave", () => readout(null));
  // The wheel zooms time about the pointer; with Shift, or over the y axis, it zooms the
  // values about the pointer's value (Chrome turns a Shift+wheel into deltaX).
  svg.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const m = st.plotMap;
    if (!m) return;
    const r = svg.getBoundingClientRect();
    const x = (ev.clientX - r.left) * (m.W / r.width);
    const delta = ev.deltaY || ev.deltaX;
    const f = delta > 0 ? 1.25 : 0.8;
    if (ev.shiftKey || x < m.L) {
      const y = (ev.clientY - r.top) * (m.H / r.height);
      const v = m.y0 + (1 - (y - m.T) / (m.H - m.T - m.B)) * (m.y1 - m.y0);
      st.yr = [v - (v - m.y0) * f, v + (m.y1 - v) * f];
    } else {
      const t = m.t0 + (x - m.L) / (m.W - m.L - m.R) * (m.t1 - m.t0);
      st.xr = [t - (t - m.t0) * f, t + (m.t1 - t) * f];
    }
    plot();
  });
  // Dragging pans time; with Shift it pans the values.
  svg.addEventListener("pointerdown", (ev) => {
    const m = st.plotMap;
    if (!m) return;
    const r = svg.getBoundingClientRect();
    const x0 = ev.clientX, y0 = ev.clientY, a = m.t0, b = m.t1, va = m.y0, vb = m.y1;
    const k = (b - a) / ((m.W - m.L - m.R) * r.width / m.W);
    const kv = (vb - va) / ((m.H - m.T - m.B) * r.height / m.H);
    const shift = ev.shiftKey;
    const move = (e) => {
      if (shift) { const dv = (e.clientY - y0) * kv; st.yr = [va + dv, vb + dv]; }
      else { const dt = -(e.clientX - x0) * k; st.xr = [a + dt, b + dt]; }
      plot();
    };
    const up = () => { document.removeEventListener("pointermove", move); document.removeEventListener("pointerup", up); };
    document.addEventListener("pointermove", move);
    document.addEventListener("pointerup", up);
  });
  svg.addEventListener("dblclick", () => { st.xr = null; st.yr = null; plot(); });
}

function showTab(name) {
  for (const b of $("tabs").children) b.classList.toggle("on", b.dataset.tab === name);
  for (const t of ["messages", "plot", "sweep"]) $(t).hidden = t !== name;
  if (name === "plot") plot();
}

// ----------------------------------------------------------------- start ----

async function start() {
  const [reg, sym] = await Promise.all([api("GET", "/api/registry"), api("GET", "/api/symbols")]);
  if (!reg.types) { status(reg.error || "no registry"); return; }
  st.reg = reg;
  for (const t of reg.types) st.types.set(t.name, t);
  st.sym = sym.types || {};
  buildPalette();
  $("search").addEventListener("input", buildPalette);
  const c = $("canvas");
  c.addEventListener("pointerdown", canvasDown);
  c.addEventListener("wheel", canvasWheel, { passive: false });
  document.addEventListener("keydown", keydown);
  $("undo").onclick = undo;
  $("group").onclick = groupSel;
  $("redo").onclick = redo;
  $("check").onclick = async () => {
    const r = await validate();
    showMessages(r.messages, r.ok ? "check: no problems found" : "check:");
    status(r.ok ? "checked: no problems" : "check found problems");
  };
  $("run").onclick = runModel;
  $("save").onclick = save;
  $("new").onclick = () => {
    st.doc = emptyDoc();
    st.path = "";
    st.sys = [];
    st.layouts.clear();
    st.undo = [];
    st.redo = [];
    st.sel.clear();
    ensureLayout().then(() => { draw(); setViewBox(0, 0, 800, 500); showProps(); });
  };
  $("files").onchange = () => { const v = $("files").value; if (v) openFile(v); };
  for (const b of $("tabs").children) b.onclick = () => showTab(b.dataset.tab);
  $("sw-run").onclick = sweep;
  chartEvents();
  await loadFiles();
  const open = new URLSearchParams(location.search).get("open");
  if (open) await openFile(open);
  else $("new").onclick();
  document.body.dataset.ready = "1";
}

// A parameter sweep: a batch plan of the shown model, one run per value (docs/batch.md).
async function sweep() {
  const name = $("sw-name").value.trim(), vals = $("sw-values").value.split(",").map((s) => s.trim()).filter((s) => s);
  const v = $("sw-var").value.trim();
  if (!name || !vals.length) { toast("give a parameter and its values"); return; }
  status("sweep running…");
  const r = await api("POST", "/api/sweep", { model: st.doc, param: name, values: vals, summary: v });
  const tb = $("sw-table");
  tb.textContent = "";
  if (!r.runs) { showMessages(r.messages || [{ level: "error", line: r.error }], "sweep:"); status("sweep failed"); return; }
  const head = document.createElement("tr");
  for (const h of ["run", name, "state", v + " final", v + " min", v + " max"]) {
    const th = document.createElement("th");
    th.textContent = h;
    head.appendChild(th);
  }
  tb.appendChild(head);
  for (const run of r.runs) {
    const tr = document.createElement("tr");
    for (const c of [run.name, run.value, run.state, fmtNum(run.final), fmtNum(run.min), fmtNum(run.max)]) {
      const td = document.createElement("td");
      td.textContent = c;
      tr.appendChild(td);
    }
    tb.appendChild(tr);
  }
  status(`sweep: ${r.runs.length} runs`);
}

start();
