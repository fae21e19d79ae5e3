// The planner's page: a scenario as a form and as TOML, its bore drawn to drag, every check's
// verdict in view. Everything it shows comes from the API of `edrill serve` (docs/PLANNER.md);
// nothing here computes a model.
"use strict";

const $ = (id) => document.getElementById(id);
const SVG = "http://www.w3.org/2000/svg";
const CHECKS = ["check", "plan", "pullback", "frac-out", "run"];

const doc = { name: "", text: "", etag: null, saved: "", fresh: false };
let results = {};
// The last answers kept on view, dimmed, while the scenario does not read.
let stale = false;
let fields = [];
let inflight = null;
let jobCounter = 0;

// ---- the API ----------------------------------------------------------------------------

async function api(method, path, body, { signal, job, headers = {} } = {}) {
  const init = { method, headers: { ...headers }, signal };
  if (body !== undefined) {
    if (typeof body === "string") {
      init.headers["Content-Type"] = "application/toml";
      init.body = body;
    } else {
      init.headers["Content-Type"] = "application/json";
      init.body = JSON.stringify(body);
    }
  }
  if (job) init.headers["X-Edrill-Job"] = job;
  const r = await fetch(path, init);
  const type = r.headers.get("Content-Type") || "";
  const answer = type.startsWith("application/json") ? await r.json() : await r.text();
  if (!r.ok) {
    const error = (answer && answer.error) || { kind: "request", message: String(answer) };
    error.status = r.status;
    throw error;
  }
  return { answer, etag: r.headers.get("ETag"), response: r };
}

function status(text, kind = "") {
  $("status").textContent = text;
  $("status").className = kind;
}

// ---- drawing ----------------------------------------------------------------------------

function el(tag, attrs = {}, parent = null, text = null) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

function html(tag, attrs = {}, parent = null, text = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

// A linear scale from [d0, d1] onto [r0, r1].
function scale(d0, d1, r0, r1) {
  const k = d1 === d0 ? 0 : (r1 - r0) / (d1 - d0);
  const f = (v) => r0 + (v - d0) * k;
  f.invert = (p) => (k === 0 ? d0 : d0 + (p - r0) / k);
  return f;
}

function path(points) {
  return points.map(([x, y], i) => `${i ? "L" : "M"}${x.toFixed(1)},${y.toFixed(1)}`).join("");
}

// A small line chart: series [{points: [[x, y]], cls, label}], axes labelled.
function chart(svg, series, { xlabel, ylabel, ymin = null }) {
  svg.replaceChildren();
  const [W, H, L, R, T, B] = [480, 220, 52, 10, 30, 34];
  const all = series.flatMap((s) => s.points).filter(([x, y]) => isFinite(x) && isFinite(y));
  if (!all.length) {
    el("text", { x: 20, y: 40, class: "note" }, svg, "nothing to draw");
    return;
  }
  const xs = all.map((p) => p[0]);
  const ys = all.map((p) => p[1]);
  const y0 = ymin === null ? Math.min(...ys) : Math.min(ymin, ...ys);
  const sx = scale(Math.min(...xs), Math.max(...xs), L, W - R);
  const sy = scale(y0, Math.max(...ys) * 1.05 || 1, H - B, T);
  el("line", { x1: L, y1: H - B, x2: W - R, y2: H - B, class: "axis" }, svg);
  el("line", { x1: L, y1: T, x2: L, y2: H - B, class: "axis" }, svg);
  for (const v of [sx.invert(L), sx.invert((L + W - R) / 2), sx.invert(W - R)]) {
    el("text", { x: sx(v), y: H - B + 14, class: "tick", "text-anchor": "middle" }, svg, v.toFixed(0));
  }
  for (const v of [sy.invert(H - B), sy.invert((T + H - B) / 2), sy.invert(T)]) {
    el("text", { x: L - 4, y: sy(v) + 4, class: "tick", "text-anchor": "end" }, svg, v.toPrecision(3));
  }
  el("text", { x: (L + W) / 2, y: H - 4, class: "label", "text-anchor": "middle" }, svg, xlabel);
  el("text", { x: 12, y: 12, class: "label" }, svg, ylabel);
  // The legend in one row above the plot.
  let lx = L;
  for (const s of series) {
    const pts = s.points.filter(([x, y]) => isFinite(x) && isFinite(y)).map(([x, y]) => [sx(x), sy(y)]);
    if (s.step) {
      for (const [x0, x1, y] of s.step) {
        el("rect", { x: sx(x0), y: sy(y), width: Math.max(1, sx(x1) - sx(x0)), height: H - B - sy(y), class: s.cls }, svg);
      }
    } else if (pts.length) {
      el("path", { d: path(pts), class: s.cls }, svg);
    }
    if (s.label) {
      el("text", { x: lx, y: 14, class: "legend " + s.cls }, svg, s.label);
      lx += 6.5 * s.label.length + 18;
    }
  }
}

// ---- the profile, with its handles -----------------------------------------------------

function field(path) {
  return fields.find((f) => f.path === path);
}

function number(path) {
  const f = field(path);
  return f ? parseFloat(f.value) : NaN;
}

// A length field in metres ("4 m", "400 mm"), NaN in any other unit.
function metres(path) {
  const f = field(path);
  if (!f) return NaN;
  const m = /^\s*(-?[\d.]+(?:e-?\d+)?)\s*(m|mm|cm)\s*$/.exec(f.value);
  if (!m) return NaN;
  return parseFloat(m[1]) * { m: 1, cm: 0.01, mm: 0.001 }[m[2]];
}

function drawProfile() {
  const svg = $("profile");
  svg.replaceChildren();
  const plan = results.plan;
  if (!plan) {
    el("text", { x: 20, y: 40, class: "note" }, svg, "no profile: the scenario does not read");
    return;
  }
  const prof = plan.profile;
  const [W, H, L, R, T, B] = [960, 300, 50, 16, 16, 30];
  const xs = prof.map((p) => p.horizontal_m);
  const tops = prof.map((p) => p.ground_elevation_m);
  const bottoms = prof.map((p) => -p.depth_m);
  for (const c of plan.clearances) {
    xs.push(c.position_m[0]);
    bottoms.push(-c.position_m[1] - c.diameter_m / 2 - c.required_clearance_m);
  }
  const x0 = Math.min(...xs), x1 = Math.max(...xs);
  const yTop = Math.max(...tops) + 1, yBottom = Math.min(...bottoms) - 1;
  const sx = scale(x0, x1, L, W - R);
  const sy = scale(yBottom, yTop, H - B, T);
  const exaggeration = ((H - T - B) / (yTop - yBottom)) / ((W - L - R) / (x1 - x0));
  $("exaggeration").textContent = `vertical scale × ${exaggeration.toFixed(1)}`;
  el("line", { x1: L, y1: H - B, x2: W - R, y2: H - B, class: "axis" }, svg);
  for (let i = 0; i <= 4; i++) {
    const v = x0 + (i * (x1 - x0)) / 4;
    el("text", { x: sx(v), y: H - B + 14, class: "tick", "text-anchor": "middle" }, svg, `${v.toFixed(0)} m`);
  }
  for (const v of [yTop - 1, (yTop + yBottom) / 2, yBottom + 1]) {
    el("text", { x: L - 4, y: sy(v) + 4, class: "tick", "text-anchor": "end" }, svg, `${v.toFixed(1)}`);
  }
  const ground = prof.map((p) => [sx(p.horizontal_m), sy(p.ground_elevation_m)]);
  el("path", { d: path(ground) + `L${sx(x1)},${sy(yBottom)}L${sx(x0)},${sy(yBottom)}Z`, class: "earth" }, svg);
  // Soil layers and groundwater, below the ground.
  for (let i = 0; field(`soil.layers[${i}].top`); i++) {
    const top = metres(`soil.layers[${i}].top`);
    const name = field(`soil.layers[${i}].name`);
    if (!isFinite(top) || top <= 0) continue;
    el("path", { d: path(prof.map((p) => [sx(p.horizontal_m), sy(p.ground_elevation_m - top)])), class: "layer" }, svg);
    el("text", { x: L + 6, y: sy(prof[0].ground_elevation_m - top) + 12, class: "note" }, svg, name ? name.value : `layer ${i}`);
  }
  const water = metres("crossing.frac_out.groundwater_depth");
  if (isFinite(water)) {
    el("path", { d: path(prof.map((p) => [sx(p.horizontal_m), sy(p.ground_elevation_m - water)])), class: "water" }, svg);
  }
  el("path", { d: path(ground), class: "ground" }, svg);
  // The deviation corridor: where the drilled path may stray before a clearance fails or the
  // hole reaches the ground (unbounded below: to the figure's bottom).
  const upper = prof.map((p) => [sx(p.horizontal_m), sy(-p.depth_m + p.up_m)]);
  const lower = prof.map((p) => [sx(p.horizontal_m), sy(p.down_m === null ? yBottom : Math.max(yBottom, -p.depth_m - p.down_m))]);
  el("path", { d: path(upper.concat(lower.reverse())) + "Z", class: "corridor", id: "corridor" }, svg);
  const tight = prof.filter((p) => p.down_m !== null).reduce((a, p) => (a && a.down_m <= p.down_m ? a : p), null);
  $("corridor-note").textContent = tight
    ? `Corridor (green): the path may stray ${tight.down_m.toFixed(2)} m down at s = ${tight.s_m.toFixed(1)} m before a clearance fails.`
    : "Corridor (green): no utility below the bore limits it.";
  // Failing frac-out zones along the bore.
  const frac = results["frac-out"];
  const bySm = (s) => {
    let best = prof[0];
    for (const p of prof) if (Math.abs(p.s_m - s) < Math.abs(best.s_m - s)) best = p;
    return best;
  };
  if (frac) {
    for (const z of frac.failing_zones) {
      const seg = prof.filter((p) => p.s_m >= z.from_s_m && p.s_m <= z.to_s_m);
      if (seg.length > 1) el("path", { d: path(seg.map((p) => [sx(p.horizontal_m), sy(-p.depth_m)])), class: "failing" }, svg);
    }
  }
  el("path", { d: path(prof.map((p) => [sx(p.horizontal_m), sy(-p.depth_m)])), class: "bore", id: "bore-line" }, svg);
  for (const r of plan.rods) {
    el("circle", { cx: sx(r.horizontal_m), cy: sy(-r.depth_m), r: r.too_tight ? 3.5 : 1.6, class: r.too_tight ? "rod tight" : "rod" }, svg);
  }
  // Utilities with their required clearance.
  for (const c of plan.clearances) {
    const [ux, ud] = c.position_m;
    // The required clearance around it (with the hole's radius: where the centreline may not go).
    const reach = c.diameter_m / 2 + c.required_clearance_m + plan.hole_diameter_m / 2;
    const rx = Math.abs(sx(ux + reach) - sx(ux)), ry = Math.abs(sy(-ud - reach) - sy(-ud));
    el("ellipse", { cx: sx(ux), cy: sy(-ud), rx: Math.max(2, rx), ry: Math.max(2, ry), class: c.short ? "clearance short" : "clearance" }, svg);
    el("circle", { cx: sx(ux), cy: sy(-ud), r: 3, class: "utility" }, svg);
    el("text", { x: sx(ux) + 6, y: sy(-ud) - 6, class: "note" }, svg, `${c.name}: ${c.clearance_m.toFixed(2)} m`);
    const at = bySm(c.s_m);
    el("line", { x1: sx(ux), y1: sy(-ud), x2: sx(at.horizontal_m), y2: sy(-at.depth_m), class: c.short ? "gap short" : "gap" }, svg);
  }
  drawHandles(svg, sx, sy, prof);
}

const drag = { active: null, timer: null, pending: null };

function drawHandles(svg, sx, sy, prof) {
  const length = metres("bore.design.length");
  const depth = metres("bore.design.depth");
  const entry = number("bore.design.entry_angle");
  const exit = number("bore.design.exit_angle");
  $("profile-hint").hidden = !isFinite(length);
  if (![length, depth, entry, exit].every(isFinite)) return;
  const last = prof[prof.length - 1];
  const rad = Math.PI / 180;
  // On each tangent, down to about half the depth.
  const reach = (angle) => Math.min(0.18 * length, (0.5 * depth) / Math.max(Math.sin(angle * rad), 0.02));
  const handles = [
    { id: "h-exit", x: last.horizontal_m, y: -last.depth_m, field: "bore.design.length", title: "exit point: the crossing's length" },
    { id: "h-depth", x: last.horizontal_m / 2, y: -depth, field: "bore.design.depth", title: "level run: the depth" },
    { id: "h-entry-angle", x: reach(entry) * Math.cos(entry * rad), y: -reach(entry) * Math.sin(entry * rad), field: "bore.design.entry_angle", title: "entry angle", tangent: [0, 0] },
    { id: "h-exit-angle", x: last.horizontal_m - reach(exit) * Math.cos(exit * rad), y: -last.depth_m - reach(exit) * Math.sin(exit * rad), field: "bore.design.exit_angle", title: "exit angle", tangent: [last.horizontal_m, -last.depth_m] },
  ];
  for (const h of handles.filter((h) => h.tangent)) {
    el("line", { x1: sx(h.tangent[0]), y1: sy(h.tangent[1]), x2: sx(h.x), y2: sy(h.y), class: "tangent" }, svg);
  }
  for (const h of handles) {
    const c = el("circle", { id: h.id, cx: sx(h.x), cy: sy(h.y), r: 8, class: "handle", tabindex: 0 }, svg);
    el("title", {}, c, `${h.title}: drag`);
    c.addEventListener("pointerdown", (ev) => {
      ev.preventDefault();
      svg.setPointerCapture(ev.pointerId);
      drag.active = { h, sx, sy, last, circle: c };
    });
  }
}

// The drag itself, on the figure (which stays while the profile is not redrawn): the handle
// follows the pointer, the verdicts follow the edits, the profile is redrawn on release.
function listenForDrags() {
  const svg = $("profile");
  svg.addEventListener("pointermove", (ev) => {
    if (!drag.active) return;
    const pt = svgPoint(svg, ev);
    drag.active.circle.setAttribute("cx", pt.x);
    drag.active.circle.setAttribute("cy", pt.y);
    scheduleDrag(handleValue(drag.active, pt), false);
  });
  const end = (ev) => {
    if (!drag.active) return;
    const value = handleValue(drag.active, svgPoint(svg, ev));
    drag.active = null;
    scheduleDrag(value, true);
  };
  svg.addEventListener("pointerup", end);
  svg.addEventListener("pointercancel", end);
}

function svgPoint(svg, ev) {
  const p = svg.createSVGPoint();
  p.x = ev.clientX;
  p.y = ev.clientY;
  return p.matrixTransform(svg.getScreenCTM().inverse());
}

// The field's new value for a handle dragged to `pt` (SVG coordinates).
function handleValue({ h, sx, sy, last }, pt) {
  const x = sx.invert(pt.x), y = sy.invert(pt.y);
  const deg = (dx, dy) => Math.min(35, Math.max(2, (Math.atan2(dy, dx) * 180) / Math.PI));
  switch (h.id) {
    case "h-exit":
      return [h.field, `${Math.max(10, Math.round(x * 2) / 2)} m`];
    case "h-depth":
      return [h.field, `${Math.max(0.5, Math.round(-y * 10) / 10)} m`];
    case "h-entry-angle":
      return [h.field, `${deg(x, -y).toFixed(1)} deg`];
    default:
      return [h.field, `${deg(last.horizontal_m - x, -y - last.depth_m).toFixed(1)} deg`];
  }
}

// While dragging, at most one edit every 120 ms; the last one always.
function scheduleDrag([path, value], final) {
  drag.pending = [path, value];
  if (drag.timer && !final) return;
  clearTimeout(drag.timer);
  drag.timer = setTimeout(() => {
    drag.timer = null;
    const [p, v] = drag.pending;
    setField(p, v);
  }, final ? 0 : 120);
}

// ---- the form ---------------------------------------------------------------------------

let catalogue = [];

function drawForm(errorAt = null) {
  const form = $("form");
  const focused = document.activeElement && document.activeElement.dataset.path;
  form.replaceChildren();
  let section = null, box = null;
  for (const f of fields) {
    const name = f.section || "scenario";
    if (name !== section) {
      section = name;
      box = html("fieldset", {}, form);
      html("legend", {}, box, name);
    }
    const row = html("label", { class: "field" }, box);
    html("span", { class: "key" }, row, f.path.slice(f.section ? f.section.length + 1 : 0));
    const input = html("input", { value: f.value, "data-path": f.path, "data-kind": f.kind, name: f.path });
    row.appendChild(input);
    if (catalogue.some((c) => c.field === f.path)) input.setAttribute("list", `list-${f.path}`);
    if (f.comment) html("small", { class: "comment" }, row, f.comment);
    input.addEventListener("change", () => setField(f.path, input.value));
    if (focused === f.path) setTimeout(() => input.focus(), 0);
  }
  if (errorAt) showFieldError(errorAt);
}

// The located error at its field: the input itself, or the nearest section above it.
function showFieldError(error) {
  for (const e of document.querySelectorAll("#form .field-error")) e.remove();
  for (const e of document.querySelectorAll("#form .invalid")) e.classList.remove("invalid");
  if (!error || !error.field) return;
  let target = null;
  // The field itself, else the nearest field above it (`a.b[1].c` → `a.b[1]` → `a.b` → `a`).
  for (let path = error.field; path && !target; ) {
    target = document.querySelector(`#form input[data-path="${CSS.escape(path)}"]`);
    const cut = path.search(/(\.[^.[\]]*|\[\d+\])$/);
    path = cut > 0 ? path.slice(0, cut) : "";
  }
  if (!target) {
    // A section's error: its first field.
    target = [...document.querySelectorAll("#form input")].find((i) => i.dataset.path.startsWith(error.field));
  }
  if (!target) return;
  target.classList.add("invalid");
  // The message without its place (`file:line:column: field `x`: `), shown by the field.
  const note = html("span", { class: "field-error", role: "alert" }, null, error.message.replace(/^.*?: field `[^`]*`: /, ""));
  target.parentElement.appendChild(note);
}

async function setField(path, value) {
  try {
    const { answer } = await api("POST", "/api/set", { scenario: doc.text, path, value });
    setText(answer.scenario);
  } catch (e) {
    showErrors([e]);
  }
}

// ---- the text and the checks -------------------------------------------------------------

function setText(text, { fromEditor = false } = {}) {
  doc.text = text;
  if (!fromEditor) $("toml").value = text;
  markDirty();
  recompute();
}

function markDirty() {
  const dirty = doc.text !== doc.saved;
  const state = doc.fresh ? " (not saved)" : dirty ? " (modified)" : "";
  $("file-name").textContent = (doc.name || "untitled") + state;
}

function showErrors(errors) {
  const list = $("errors");
  list.replaceChildren();
  for (const e of errors) {
    const where = e.line ? `line ${e.line}${e.column ? `, column ${e.column}` : ""}${e.field ? ` (${e.field})` : ""}: ` : "";
    const li = html("li", {}, list, where + e.message);
    if (e.line) {
      li.classList.add("link");
      li.addEventListener("click", () => selectLine(e.line));
    }
  }
}

function selectLine(line) {
  const ta = $("toml");
  const lines = ta.value.split("\n");
  const start = lines.slice(0, line - 1).join("\n").length + (line > 1 ? 1 : 0);
  ta.focus();
  ta.setSelectionRange(start, start + (lines[line - 1] || "").length);
}

async function recompute() {
  if (inflight) inflight.abort();
  const control = new AbortController();
  inflight = control;
  const text = doc.text;
  const job = `page-${++jobCounter}`;
  const signal = control.signal;
  const started = performance.now();
  const slow = setTimeout(() => watch(job, control), 300);
  status("…checking");
  try {
    let form = null;
    try {
      form = (await api("POST", "/api/form", { scenario: text }, { signal })).answer;
    } catch (e) {
      if (e.name === "AbortError") return;
      throw e;
    }
    fields = form.fields;
    const body = { scenario: text, name: doc.name || "scenario.toml" };
    const answers = await Promise.allSettled(
      CHECKS.map((c) => api("POST", `/api/${c}`, body, { signal, job: c === "check" ? job : undefined })),
    );
    if (signal.aborted) return;
    const errors = [];
    const next = {};
    answers.forEach((a, i) => {
      if (a.status === "fulfilled") next[CHECKS[i]] = a.value.answer;
      else if (a.reason.name !== "AbortError") errors.push({ ...a.reason, command: CHECKS[i] });
    });
    // One located error shown once (every command refuses the same scenario alike).
    const unique = [];
    for (const e of errors) {
      if (!unique.some((u) => u.message === e.message)) unique.push(e);
    }
    // A scenario that every command refuses keeps the last answers on view, dimmed.
    stale = unique.length > 0 && Object.keys(next).length === 0 && Object.keys(results).length > 0;
    if (!stale) results = next;
    document.body.classList.toggle("stale", stale);
    drawForm(unique.find((e) => e.field));
    showErrors(unique);
    drawAll(unique);
    if (next.run) drawOverTime(body, signal);
    const ms = performance.now() - started;
    status(unique.length ? `${unique.length} error${unique.length > 1 ? "s" : ""}` : `checked in ${ms.toFixed(0)} ms`, unique.length ? "bad" : "");
  } catch (e) {
    if (e.name === "AbortError") return;
    // A fault of the page itself (not an answer of the API) is logged as one.
    if (e instanceof Error) console.error(e);
    // Not TOML: the form and the figures stay as they were, dimmed, until the text reads.
    stale = true;
    document.body.classList.add("stale");
    showErrors([e]);
    drawVerdict([e]);
    status("the scenario does not read", "bad");
  } finally {
    clearTimeout(slow);
    if (inflight === control) {
      inflight = null;
      $("busy").hidden = true;
    }
  }
}

// A computation running long: its progress shown, Cancel stops it.
async function watch(job, control) {
  $("busy").hidden = false;
  $("cancel").onclick = async () => {
    try {
      await api("DELETE", `/api/progress/${job}`);
    } catch (_) {}
    control.abort();
    status("cancelled", "bad");
  };
  while (!control.signal.aborted && inflight === control) {
    try {
      const { answer } = await api("GET", `/api/progress/${job}`);
      $("busy-bar").value = answer.fraction;
    } catch (_) {
      break;
    }
    await new Promise((r) => setTimeout(r, 250));
  }
}

function drawAll(errors) {
  if (!drag.active) drawProfile();
  drawVerdict(errors);
  drawPullback();
  drawFrac();
  drawJob();
}

function drawVerdict(errors) {
  const v = $("verdict");
  const check = stale ? null : results.check;
  const findings = $("findings");
  findings.replaceChildren();
  $("job-summary").replaceChildren();
  $("frac-phase").textContent = "";
  if (!check) {
    v.textContent = errors.length ? "cannot check" : "…";
    v.className = "verdict fail";
    for (const e of errors) html("li", { class: "fail" }, findings, e.message);
    return;
  }
  v.textContent = check.verdict.toUpperCase().replace(/-/g, " ");
  v.className = "verdict " + check.verdict;
  for (const f of check.findings) {
    const li = html("li", { class: f.verdict }, findings);
    html("b", {}, li, `${f.check}: `);
    li.appendChild(document.createTextNode(f.message));
    if (f.fix) html("div", { class: "fix" }, li, f.fix);
  }
  for (const n of check.not_checked || []) html("li", { class: "not-checked" }, findings, `not checked: ${n}`);
  const t = $("job-summary");
  t.replaceChildren();
  const run = results.run;
  if (run) {
    for (const [k, v] of [
      ["duration", `${run.duration_h.toFixed(1)} h`],
      ["energy", `${run.energy_kwh.toFixed(1)} kWh`],
      ["peak power", `${run.peak_power_kw.toFixed(1)} kW`],
      ["lowest state of charge", run.lowest_state_of_charge === null || run.lowest_state_of_charge === undefined ? "no battery" : `${(100 * run.lowest_state_of_charge).toFixed(0)} %`],
    ]) {
      const tr = html("tr", {}, t);
      html("th", {}, tr, k);
      html("td", {}, tr, v);
    }
  }
}

function drawPullback() {
  const p = results.pullback;
  const svg = $("pull-figure");
  if (!p) {
    $("pull-points").replaceChildren();
    return chart(svg, [], {});
  }
  const pts = p.profile.map((q) => [q.pulled_in_m, q.pull_n / 1e3]);
  const len = pts.length ? pts[pts.length - 1][0] : 0;
  const series = [{ points: pts, cls: "s1", label: `pull (peak ${(p.peak_pull_n / 1e3).toFixed(1)} kN)` }];
  if (p.breakaway_link_n) series.push({ points: [[0, p.breakaway_link_n / 1e3], [len, p.breakaway_link_n / 1e3]], cls: "limit", label: "the pipe's safe pull" });
  chart(svg, series, { xlabel: "pipe pulled in [m]", ylabel: "kN", ymin: 0 });
  // The pipe's stresses at A–D (ASTM F1962), each against its allowable.
  const t = $("pull-points");
  t.replaceChildren();
  const head = html("tr", {}, t);
  for (const h of ["point", "pull [kN]", "tensile / safe [MPa]", "bending strain / allowed", "collapse / allowed [kPa]", ""]) html("th", {}, head, h);
  for (const q of p.points) {
    const s = q.stresses;
    const tr = html("tr", { class: q.pass ? "pass" : "fail" }, t);
    for (const v of [
      q.name,
      (q.pull_n / 1e3).toFixed(1),
      `${(s.tensile_stress_pa / 1e6).toFixed(2)} / ${(s.safe_pull_stress_pa / 1e6).toFixed(2)}`,
      `${s.bending_strain.toFixed(4)} / ${s.allowable_bending_strain.toFixed(4)}`,
      `${(s.external_pressure_pa / 1e3).toFixed(0)} / ${(s.allowable_collapse_pa / 1e3).toFixed(0)}`,
      q.pass ? "pass" : "FAIL",
    ]) html("td", {}, tr, v);
  }
}

function drawFrac() {
  const f = results["frac-out"];
  const svg = $("frac-figure");
  if (!f) return chart(svg, [], {});
  const phase = f.min_phase || (f.phases[0] && f.phases[0].phase);
  $("frac-phase").textContent = `${phase || ""}: lowest factor ${f.min_safety_factor ? f.min_safety_factor.toFixed(2) : "–"} (required ${f.required_safety_factor})`;
  const st = f.stations.filter((s) => s.phase === phase);
  const series = [
    { points: st.map((s) => [s.s_m, s.annular_pressure_pa / 1e5]), cls: "s1", label: "annular pressure" },
    { points: st.filter((s) => s.allowable_pressure_pa !== null && !s.in_end_zone).map((s) => [s.s_m, s.allowable_pressure_pa / 1e5 / f.required_safety_factor]), cls: "limit", label: "limit / required factor" },
  ];
  chart(svg, series, { xlabel: "along the bore [m]", ylabel: "bar", ymin: 0 });
}

function drawJob() {
  const run = results.run;
  const svg = $("power-figure");
  const t = $("phases");
  t.replaceChildren();
  if (!run) return chart(svg, [], {});
  const steps = run.phases.map((p) => [p.start_h, p.start_h + p.duration_h, p.mean_power_kw]);
  chart(svg, [{ points: steps.flatMap(([a, b, y]) => [[a, 0], [b, y]]), step: steps, cls: "bar", label: "mean power" }], { xlabel: "time [h]", ylabel: "kW", ymin: 0 });
  const head = html("tr", {}, t);
  for (const h of ["phase", "start [h]", "duration [h]", "energy [kWh]", "peak [kW]"]) html("th", {}, head, h);
  for (const p of run.phases) {
    const tr = html("tr", {}, t);
    for (const v of [p.name, p.start_h.toFixed(2), p.duration_h.toFixed(2), p.energy_kwh.toFixed(1), p.peak_power_kw.toFixed(1)]) html("td", {}, tr, v);
  }
}

// The report's own figures of the job over time, as SVG images (drawn by the server).
async function drawOverTime(body, signal) {
  for (const [name, id] of [["power", "power-over-time"], ["soc", "soc-over-time"]]) {
    const img = $(id);
    try {
      const { answer } = await api("POST", `/api/figure/${name}`, body, { signal });
      img.src = "data:image/svg+xml;base64," + btoa(unescape(encodeURIComponent(answer)));
      img.hidden = false;
    } catch (e) {
      img.hidden = true;
    }
  }
}

// ---- files ------------------------------------------------------------------------------

async function loadList() {
  const select = $("open");
  select.replaceChildren(html("option", { value: "" }, null, "…"));
  const files = (await api("GET", "/api/files")).answer.files;
  const mine = html("optgroup", { label: "this folder" }, select);
  for (const f of files) html("option", { value: "file:" + f }, mine, f);
  const examples = (await api("GET", "/api/examples")).answer;
  const ex = html("optgroup", { label: "examples" }, select);
  for (const e of examples) html("option", { value: "example:" + e.name }, ex, `${e.name}: ${e.summary}`);
}

async function open(choice) {
  const [kind, name] = [choice.slice(0, choice.indexOf(":")), choice.slice(choice.indexOf(":") + 1)];
  if (kind === "file") {
    const { answer, etag } = await api("GET", `/api/files/${encodeURIComponent(name)}`);
    Object.assign(doc, { name, etag, saved: answer, fresh: false });
    setText(answer);
  } else {
    const { answer } = await api("GET", `/api/examples/${encodeURIComponent(name)}`);
    Object.assign(doc, { name: `${name}.toml`, etag: null, saved: "", fresh: true });
    setText(answer);
  }
  status(`opened ${doc.name}`);
}

async function save(asName = null) {
  const name = asName || doc.name;
  if (!name) return saveAs();
  const headers = {};
  if (doc.fresh || asName) headers["If-None-Match"] = "*";
  else if (doc.etag) headers["If-Match"] = doc.etag;
  try {
    const { answer, etag } = await api("PUT", `/api/files/${encodeURIComponent(name)}`, doc.text, { headers });
    Object.assign(doc, { name, etag, saved: doc.text, fresh: false });
    markDirty();
    status(`saved ${name}` + (answer.backup ? ` (the old one kept as ${answer.backup})` : ""), "good");
    await loadList();
  } catch (e) {
    if (e.status === 412 && (doc.fresh || asName)) {
      status(`${name} exists already: Save as… another name`, "bad");
    } else {
      status(e.message, "bad");
      showErrors([e]);
    }
  }
}

function saveAs() {
  const name = prompt("Save as (a .toml file in the folder served):", doc.name || "crossing.toml");
  if (name) save(name);
}

async function downloadReport() {
  status("making the report…");
  try {
    const r = await fetch("/api/report", {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify({ scenario: doc.text, name: doc.name || "scenario.toml" }),
    });
    if (!r.ok) throw (await r.json()).error;
    const blob = await r.blob();
    const a = html("a", { href: URL.createObjectURL(blob), download: (doc.name || "scenario").replace(/\.toml$/, "") + "-report.html" }, document.body);
    a.click();
    a.remove();
    status("report downloaded", "good");
  } catch (e) {
    status(e.message || String(e), "bad");
  }
}

// ---- a new crossing ---------------------------------------------------------------------

function newCrossing() {
  const dialog = $("new-dialog");
  $("new-error").textContent = "";
  dialog.showModal();
}

async function makeCrossing(ev) {
  ev.preventDefault();
  const data = new FormData($("new-form"));
  const body = {};
  for (const k of ["length", "depth", "pipe", "soil", "groundwater", "exit_zone", "name"]) {
    const v = (data.get(k) || "").trim();
    if (v) body[k] = v;
  }
  try {
    const { answer } = await api("POST", "/api/new", body);
    $("new-dialog").close();
    Object.assign(doc, { name: data.get("file"), etag: null, saved: "", fresh: true });
    setText(answer.toml);
  } catch (e) {
    $("new-error").textContent = e.message;
  }
}

// ---- start ------------------------------------------------------------------------------

async function start() {
  try {
    catalogue = (await api("GET", "/api/catalogue")).answer;
    for (const c of catalogue) {
      const list = $(`list-${c.field}`);
      if (list) for (const n of c.names) html("option", { value: n }, list);
    }
    await loadList();
  } catch (e) {
    status(e.message, "bad");
    return;
  }
  $("open").addEventListener("change", (ev) => ev.target.value && open(ev.target.value).catch((e) => status(e.message, "bad")));
  $("save").addEventListener("click", () => save());
  $("save-as").addEventListener("click", saveAs);
  $("report-btn").addEventListener("click", downloadReport);
  $("new-btn").addEventListener("click", newCrossing);
  $("new-make").addEventListener("click", makeCrossing);
  listenForDrags();
  let typing = null;
  $("toml").addEventListener("input", () => {
    clearTimeout(typing);
    typing = setTimeout(() => setText($("toml").value, { fromEditor: true }), 250);
  });
  await open("example:crossing");
}

start();
