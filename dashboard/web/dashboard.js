// The dashboard's page: draws the plant from /api/geometry once, then redraws
// what changes on every server-sent event of /api/events. EventSource
// reconnects by itself after a lost connection.
"use strict";

const NS = "http://www.w3.org/2000/svg";
let geo = null;       // /api/geometry
let canAct = false;   // the server has a token configured
const cells = [];     // [column][shelf] -> rect
const grippers = [];  // [column] -> {ring, label}
const playerDots = [];
const postBoxes = [];
let carouselGroup = null;
const slotDots = [];

function el(name, attrs, parent) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}
function text(parent, x, y, s, attrs) {
  const t = el("text", Object.assign({ x, y, fill: "#dfe6ee", "font-size": geo.pitch * 3.2, "text-anchor": "middle", "dominant-baseline": "middle" }, attrs || {}), parent);
  t.textContent = s;
  return t;
}
// The geometry's y points up; the screen's down.
const X = (p) => p[0];
const Y = (p) => -p[1];

function human_s(s) {
  if (s === null || s === undefined || s < 0) return "–";
  if (s < 10) return s.toFixed(1) + " s";
  if (s < 60) return Math.round(s) + " s";
  const m = Math.floor(s / 60), r = Math.round(s - 60 * m);
  if (m < 60) return m + " min " + String(r).padStart(2, "0") + " s";
  return Math.floor(m / 60) + " h " + String(m % 60).padStart(2, "0") + " min";
}
function human_ms(ms) {
  if (ms === undefined || ms === null) return "–";
  if (ms < 1) return (ms * 1000).toFixed(0) + " µs";
  if (ms < 10) return ms.toFixed(2) + " ms";
  if (ms < 1000) return ms.toFixed(0) + " ms";
  return (ms / 1000).toFixed(2) + " s";
}
function heat(plays, max) {
  // Blue (never asked for) to amber (the most played disc on view).
  const f = max > 0 ? Math.min(1, plays / max) : 0;
  const a = [47, 93, 138], b = [240, 180, 41];
  const c = a.map((v, i) => Math.round(v + f * (b[i] - v)));
  return "rgb(" + c.join(",") + ")";
}

function drawPlant() {
  const svg = document.getElementById("plant");
  const E = geo.extent, p = geo.pitch;
  const postsHeight = p * 14;
  svg.setAttribute("viewBox", [-E, -E, 2 * E, 2 * E + postsHeight].join(" "));
  const width = p * 6;
  // The columns: each shelf a cell along its arm, coloured by what it holds.
  for (const col of geo.columns) {
    const g = el("g", { transform: "rotate(" + -col.angle_deg + ")", "data-column": col.column }, svg);
    el("rect", { x: geo.carousel_radius, y: -width / 2 - p, width: col.shelf_radius[col.shelf_radius.length - 1] - geo.carousel_radius + p, height: width + 2 * p, fill: "#121a22", stroke: "#26323f", "stroke-width": p * 0.2 }, g);
    cells[col.column] = col.shelf_radius.map((r, shelf) =>
      el("rect", { x: r - p * 0.45, y: -width / 2, width: p * 0.9, height: width, fill: "#1d2733", "data-shelf": shelf }, g));
    const end = col.shelf_radius[col.shelf_radius.length - 1] + p * 14;
    const label = text(g, end, 0, "column " + col.column, { "font-size": p * 4, fill: "#8696a7" });
    label.setAttribute("transform", "rotate(" + col.angle_deg + " " + end + " 0)");
    el("circle", { cx: X(col.port), cy: Y(col.port), r: p * 1.2, fill: "#58a6ff", opacity: 0.6 }, svg);
  }
  // The carousel and its slots: the slots turn with the carousel's angle.
  el("circle", { cx: 0, cy: 0, r: geo.carousel_radius, fill: "#141d26", stroke: "#34475b", "stroke-width": p * 0.4 }, svg);
  carouselGroup = el("g", { id: "carousel" }, svg);
  geo.slot_angles_deg.forEach((a, i) => {
    const rad = (a * Math.PI) / 180;
    const cx = geo.slot_radius * Math.cos(rad), cy = -geo.slot_radius * Math.sin(rad);
    const dot = el("circle", { cx, cy, r: p * 2.2, fill: "#1d2733", stroke: "#34475b", "stroke-width": p * 0.3, "data-slot": i }, carouselGroup);
    const t = text(carouselGroup, cx, cy, "", { "font-size": p * 2.2 });
    slotDots[i] = { dot, t };
  });
  const centre = text(svg, 0, 0, "carousel", { "font-size": p * 3.5, fill: "#8696a7", id: "carousel-label" });
  centre.setAttribute("y", 0);
  // The players, at their levels beyond the shelves; side by side across
  // the arm, as their levels are a pitch apart.
  const perColumn = geo.players.filter((pl) => pl.column === 0).length;
  for (const pl of geo.players) {
    const col = geo.columns[pl.column];
    const a = (col.angle_deg * Math.PI) / 180;
    const side = (pl.player % perColumn) - (perColumn - 1) / 2;
    const cx = X(pl.at) - Math.sin(a) * side * p * 6, cy = Y(pl.at) - Math.cos(a) * side * p * 6;
    const dot = el("circle", { cx, cy, r: p * 2.6, fill: "#26323f", stroke: "#8696a7", "stroke-width": p * 0.3, "data-player": pl.player }, svg);
    const t = text(svg, cx, cy, String(pl.player), { "font-size": p * 2.4 });
    const title = el("title", {}, dot);
    playerDots[pl.player] = { dot, t, title };
  }
  // The grippers, over the shelves.
  for (const col of geo.columns) {
    const g = el("g", { transform: "rotate(" + -col.angle_deg + ")" }, svg);
    const ring = el("circle", { cx: geo.level0_radius, cy: 0, r: width * 0.75, fill: "none", stroke: "#ffffff", "stroke-width": p * 0.6, id: "gripper-" + col.column, "data-level": "" }, g);
    const held = el("circle", { cx: geo.level0_radius, cy: 0, r: width * 0.4, fill: "#f85149", visibility: "hidden" }, g);
    grippers[col.column] = { ring, held, title: el("title", {}, ring) };
  }
  // The listening posts, a row under the plant.
  const n = geo.posts, w = (2 * E) / n;
  const y0 = E + p * 4;
  text(svg, -E + w * 2, y0 - p * 2.5, "posts", { "font-size": p * 3, fill: "#8696a7" });
  for (let i = 0; i < n; ++i) {
    const x = -E + i * w;
    const box = el("rect", { x: x + w * 0.08, y: y0, width: w * 0.84, height: p * 7, rx: p, fill: "#1d2733", stroke: "#26323f", "stroke-width": p * 0.2, "data-post": i }, svg);
    const t = text(svg, x + w / 2, y0 + p * 3.5, String(i), { "font-size": p * 2.6, fill: "#8696a7" });
    postBoxes[i] = { box, t };
  }
}

function renderPlant(s) {
  const out = new Set(s.agents.filter((a) => !a.in_service).map((a) => a.agent));
  let max = 0;
  for (const c of s.columns) for (const n of c.plays) max = Math.max(max, n);
  for (const c of s.columns) {
    const row = cells[c.column];
    c.contents.forEach((disc, shelf) => {
      const fill = disc < 0 ? "#1d2733" : heat(c.plays[shelf], max);
      if (row[shelf].getAttribute("fill") !== fill) row[shelf].setAttribute("fill", fill);
    });
    const g = grippers[c.column];
    const r = geo.level0_radius + geo.pitch * c.level;
    g.ring.setAttribute("cx", r);
    g.held.setAttribute("cx", r);
    g.ring.setAttribute("data-level", c.level.toFixed(2));
    g.ring.setAttribute("data-holding", c.holding);
    g.ring.setAttribute("stroke", out.has("linear_element/" + c.column) ? "#f85149" : "#ffffff");
    g.held.setAttribute("visibility", c.holding >= 0 ? "visible" : "hidden");
    g.title.textContent = "gripper " + c.column + ": level " + c.level.toFixed(1) + (c.holding >= 0 ? ", holds disc " + c.holding : ", empty");
  }
  if (s.carousel && s.carousel.slots) {
    carouselGroup.setAttribute("transform", "rotate(" + -s.carousel.angle_deg + ")");
    carouselGroup.setAttribute("data-angle", s.carousel.angle_deg);
    s.carousel.slots.forEach((disc, i) => {
      slotDots[i].dot.setAttribute("fill", disc >= 0 ? "#2f5d8a" : "#1d2733");
      slotDots[i].t.textContent = disc >= 0 ? String(disc) : "";
    });
    document.getElementById("carousel-label").textContent = Math.round(s.carousel.angle_deg) + "°";
  }
  const modeFill = { empty: "#26323f", tray: "#2f5d8a", loaded: "#58a6ff", playing: "#3fb950", unknown: "#3d1414" };
  for (const pl of s.players) {
    const d = playerDots[pl.player];
    d.dot.setAttribute("fill", modeFill[pl.mode] || "#26323f");
    d.dot.setAttribute("data-mode", pl.mode);
    d.dot.setAttribute("stroke", out.has("player/" + pl.player) ? "#f85149" : "#8696a7");
    d.dot.setAttribute("stroke-width", geo.pitch * (out.has("player/" + pl.player) ? 0.8 : 0.3));
    d.title.textContent = "player " + pl.player + ": " + pl.mode + (pl.disc >= 0 ? ", disc " + pl.disc : "") + (pl.post >= 0 ? ", post " + pl.post : "");
  }
  s.posts.forEach((player, i) => {
    postBoxes[i].box.setAttribute("fill", player >= 0 ? "#12351f" : "#1d2733");
    postBoxes[i].t.textContent = player >= 0 ? i + "→" + player : String(i);
  });
}

function cell(tr, value, cls) {
  const td = document.createElement("td");
  td.textContent = value;
  if (cls) td.className = cls;
  tr.appendChild(td);
  return td;
}
function button(td, label, action) {
  const b = document.createElement("button");
  b.className = "act";
  b.type = "button";
  b.textContent = label;
  if (!canAct) b.title = "read-only: the dashboard has no token file";
  b.addEventListener("click", () => act(action));
  td.appendChild(b);
}
function fill(tableId, rows, make) {
  const body = document.querySelector("#" + tableId + " tbody");
  const frag = document.createDocumentFragment();
  for (const r of rows) {
    const tr = document.createElement("tr");
    make(tr, r);
    frag.appendChild(tr);
  }
  body.replaceChildren(frag);
}

function renderTables(s) {
  fill("queue", s.queue, (tr, q) => {
    tr.dataset.request = q.id;
    tr.dataset.state = q.state;
    cell(tr, q.id); cell(tr, q.user); cell(tr, q.disc); cell(tr, q.post);
    cell(tr, q.state, "state-" + q.state); cell(tr, human_s(q.wait_s)); cell(tr, q.reason, "reason");
    button(cell(tr, ""), "cancel", { kind: "cancel", request: q.id });
  });
  document.getElementById("queue-count").textContent = s.queue.length + " open";
  fill("ended", s.ended, (tr, q) => {
    cell(tr, q.id); cell(tr, q.user); cell(tr, q.disc); cell(tr, q.state, "state-" + q.state); cell(tr, q.reason, "reason");
  });
  fill("players", s.players.filter((p) => p.disc >= 0 || p.post >= 0), (tr, p) => {
    tr.dataset.player = p.player;
    tr.dataset.mode = p.mode;
    cell(tr, p.player); cell(tr, p.disc >= 0 ? p.disc : "–"); cell(tr, p.mode, "mode-" + p.mode);
    cell(tr, p.post >= 0 ? p.post : "–"); cell(tr, p.user || "");
  });
  const out = s.agents.filter((a) => !a.in_service).length;
  document.getElementById("agents-count").textContent = (s.agents.length - out) + " in service, " + out + " out";
  const sorted = s.agents.slice().sort((a, b) => (a.in_service === b.in_service ? 0 : a.in_service ? 1 : -1));
  fill("agents", sorted, (tr, a) => {
    tr.dataset.agent = a.agent;
    tr.dataset.inService = a.in_service;
    cell(tr, a.agent);
    cell(tr, a.in_service ? "in service" : "out: " + a.reason, a.in_service ? "in" : "out");
    cell(tr, a.state || "–"); cell(tr, a.actions_done ?? "–"); cell(tr, a.actions_failed ?? "–");
    button(cell(tr, ""), a.in_service ? "take out" : "put back", { kind: "service", agent: a.agent, in_service: !a.in_service });
  });
}

function renderFigures(s) {
  const f = s.figures;
  const figs = [
    ["served", f.served], ["queued", f.queued], ["playing", f.playing], ["abandoned", f.abandoned + " (" + f.abandonment_pct + " %)"],
    ["mean wait", human_s(f.wait_mean_s)], ["p50 wait", human_s(f.wait_p50_s)], ["p99 wait", human_s(f.wait_p99_s)],
    ["dispatch p50 / p99", human_ms(f.request_to_command.p50_ms) + " / " + human_ms(f.request_to_command.p99_ms)],
  ];
  const box = document.getElementById("figures");
  box.replaceChildren(...figs.map(([k, v]) => {
    const d = document.createElement("div");
    d.className = "fig";
    d.innerHTML = '<div class="v"></div><div class="k"></div>';
    d.firstChild.textContent = v;
    d.lastChild.textContent = k;
    return d;
  }));
  box.title = "dispatch: from a request's arrival in the manager to its first command; after a report: " +
    human_ms(f.report_to_command.p50_ms) + " / " + human_ms(f.report_to_command.p99_ms);
  // The recent waits, oldest left.
  const chart = document.getElementById("waits");
  const w = f.recent_waits_s, W = 300, H = 90;
  chart.setAttribute("viewBox", "0 0 " + W + " " + H);
  chart.setAttribute("preserveAspectRatio", "none");
  chart.replaceChildren();
  const max = Math.max(1, ...w);
  const bw = W / 60;
  w.forEach((v, i) => {
    const h = ((H - 16) * v) / max;
    el("rect", { x: i * bw + 1, y: H - h, width: bw - 2, height: h, fill: "#58a6ff" }, chart);
  });
  document.getElementById("waits-label").textContent =
    w.length ? "recent waits, oldest left (" + w.length + "), highest " + human_s(max) : "no wait yet";
}

function render(s) {
  document.getElementById("clock").textContent = s.manager_heard
    ? "updated " + new Date().toLocaleTimeString()
    : "no manager heard yet";
  renderPlant(s);
  renderTables(s);
  renderFigures(s);
}

function notice(message, ok) {
  const n = document.getElementById("notice");
  n.hidden = false;
  n.className = ok ? "notice ok" : "notice";
  n.textContent = message;
}

async function act(action) {
  try {
    const token = document.getElementById("token").value;
    const headers = { "Content-Type": "application/json" };
    if (token) headers["X-MHM-Token"] = token;
    const res = await fetch("/api/action", { method: "POST", headers, body: JSON.stringify(action) });
    const reply = await res.json();
    if (reply.ok) notice(describe(action) + ": done" + (reply.text ? "\n" + reply.text : ""), true);
    else notice(describe(action) + " refused: " + reply.reason, false);
  } catch (e) {
    notice(describe(action) + ": no answer from the dashboard (" + e.message + ")", false);
  }
}
function describe(a) {
  if (a.kind === "service") return (a.in_service ? "putting back " : "taking out ") + a.agent;
  if (a.kind === "cancel") return "cancelling request " + a.request;
  return a.kind;
}

async function start() {
  const [g, c] = await Promise.all([fetch("/api/geometry").then((r) => r.json()), fetch("/api/config").then((r) => r.json())]);
  geo = g;
  canAct = c.actions;
  document.getElementById("access-text").textContent = canAct ? "actions need the token" : "read-only: " + c.why_read_only;
  document.getElementById("token").hidden = !canAct;
  document.getElementById("audit").addEventListener("click", () => act({ kind: "audit" }));
  drawPlant();
  const link = document.getElementById("link");
  const events = new EventSource("/api/events");
  events.onopen = () => { link.textContent = "live"; link.className = "pill up"; };
  events.onerror = () => { link.textContent = "reconnecting"; link.className = "pill down"; };
  events.onmessage = (e) => render(JSON.parse(e.data));
  fetch("/api/state").then((r) => r.text()).then((t) => { if (t) render(JSON.parse(t)); });
}

start();
