// The browser designer: a form built from the server's description of the design file, live
// re-evaluation on every change (one request in flight, the newest design sent next), checks, key
// figures, plots, actions (open, save, report, exports, optimise) and a pinned design to compare.
"use strict";

const $ = (sel, root = document) => root.querySelector(sel);
const state = {
  schema: null, design: null, view: null, pinned: null, error: null,
  inflight: false, pending: false, seq: 0, changedAt: null, latency: [], timing: [],
};
window.designer = state;   // the browser test reads latencies here

async function api(path, body, method) {
  const r = await fetch(path, {method: method || (body === undefined ? "GET" : "POST"),
    headers: {"Content-Type": "application/json"}, body: body === undefined ? undefined : JSON.stringify(body)});
  const type = r.headers.get("content-type") || "";
  const data = type.includes("json") ? await r.json() : await r.blob();
  return {ok: r.ok, status: r.status, data, headers: r.headers};
}

function fmt(v, unit) {
  if (v === null || v === undefined) return "n/a";
  if (typeof v === "boolean") return v ? "yes" : "no";
  if (typeof v !== "number") return String(v);
  if (unit === "mm" && Math.abs(v) < 0.01 && v !== 0) return (v * 1e3).toPrecision(4) + " µm";
  const s = Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : v.toPrecision(5);
  return s.replace(/(\.\d*?)0+($|e)/, "$1$2").replace(/\.($|e)/, "$1") + (unit && unit !== "mm" ? " " + unit : unit ? " mm" : "");
}

function decimalsOf(step) { return Math.max(0, Math.min(8, -Math.floor(Math.log10(step) + 1e-9))); }

// ------------------------------------------------------------------------------------ the form

function sectionKeys(sec) {
  const variants = sec.variants || {};
  const type = (state.design[sec.section] || {}).type;
  if (type && variants[type]) return sec.keys.filter(k => variants[type].includes(k.key));
  return sec.keys;
}

function buildForm() {
  const form = $("#form");
  form.replaceChildren();
  const name = document.createElement("label");
  name.className = "name";
  name.innerHTML = `<span>design name</span><input id="f-name" type="text" spellcheck="false">`;
  form.appendChild(name);
  const nameInput = $("input", name);
  nameInput.value = state.design.name || "";
  nameInput.addEventListener("input", () => { state.design.name = nameInput.value; changed(); });
  for (const sec of state.schema.sections) {
    const box = document.createElement("details");
    box.className = "section";
    box.open = sec.section !== "analysis";
    box.dataset.section = sec.section;
    box.innerHTML = `<summary>${sec.heading}</summary><div class="section-error error" data-key="${sec.section}"></div>`;
    form.appendChild(box);
    for (const k of sectionKeys(sec)) box.appendChild(fieldRow(sec, k));
  }
  applySliders(state.view ? state.view.sliders : {});
  showDerived();
}

function fieldRow(sec, k) {
  const full = `${sec.section}.${k.key}`;
  const table = state.design[sec.section] || (state.design[sec.section] = {});
  const row = document.createElement("div");
  row.className = "field";
  row.dataset.key = full;
  const sym = k.symbol ? `<span class="sym">${k.symbol.replace(/_(\w+)/, "<sub>$1</sub>")}</span>` : "";
  const unit = k.unit ? `<span class="unit">${k.unit}</span>` : "";
  const title = [k.rule && `allowed: ${k.rule}`, k.optional_note && `left out: ${k.optional_note}`].filter(Boolean).join("; ");
  row.innerHTML = `<div class="head"><span class="lab" title="${title}">${sym}${k.label}</span>${unit}</div>
    <div class="inputs"></div><div class="rule">${k.rule ? "allowed: " + k.rule : ""}</div>
    <div class="error" data-key="${full}"></div>`;
  const inputs = $(".inputs", row);
  if (k.choices && k.choices.length) {
    const sel = document.createElement("select");
    sel.name = full;
    if (k.optional) sel.append(new Option(`(default) ${k.optional_note}`, ""));
    for (const c of k.choices) sel.append(new Option(c, c));
    sel.value = table[k.key] ?? (k.optional ? "" : k.choices[0]);
    sel.addEventListener("change", () => {
      if (sel.value === "") delete table[k.key]; else table[k.key] = sel.value;
      if (k.key === "type") { fillVariant(sec); buildForm(); }
      changed();
    });
    inputs.appendChild(sel);
    return row;
  }
  const input = document.createElement("input");
  input.type = "text";
  input.inputMode = "decimal";
  input.name = full;
  input.spellcheck = false;
  input.className = "num";
  const slider = document.createElement("input");
  slider.type = "range";
  slider.className = "slider";
  slider.tabIndex = -1;
  let auto = null;
  if (k.optional) {
    auto = document.createElement("input");
    auto.type = "checkbox";
    auto.className = "set";
    auto.title = `ticked: the value is given; unticked: ${k.optional_note}`;
    auto.checked = table[k.key] !== undefined;
    const l = document.createElement("label");
    l.className = "setbox";
    l.append(auto, "set");
    inputs.appendChild(l);
    auto.addEventListener("change", () => {
      if (auto.checked) {
        const guess = derivedValue(k);
        table[k.key] = guess ?? Number(input.value) ?? 0;
        input.value = table[k.key];
      } else delete table[k.key];
      syncEnabled();
      changed();
    });
  }
  const syncEnabled = () => {
    const on = !auto || auto.checked;
    input.disabled = slider.disabled = !on;
    input.placeholder = on ? "" : `auto: ${k.optional_note}`;
    if (!on) input.value = "";
  };
  const isList = k.kind === "list";
  if (isList) { slider.hidden = true; input.classList.add("list"); input.placeholder = "numbers, comma separated"; }
  input.value = isList ? (table[k.key] || []).join(", ") : (table[k.key] ?? "");
  syncEnabled();
  input.addEventListener("input", () => {
    const text = input.value.trim();
    const err = $(".error", row);
    if (isList) {
      const values = text.split(/[\s,;]+/).filter(Boolean).map(Number);
      if (!values.length || values.some(x => !isFinite(x))) {
        err.textContent = "numbers, separated by commas"; row.classList.add("bad"); return;
      }
      table[k.key] = values;
      changed();
      return;
    }
    const v = Number(text);
    if (text === "" || !isFinite(v) || (k.kind === "int" && !Number.isInteger(v))) {
      err.textContent = text === "" ? "enter a value" : (k.kind === "int" ? "must be an integer" : "must be a number");
      row.classList.add("bad");
      return;
    }
    setValue(table, k.key, v);
    if (slider.max !== "" && (v < +slider.min || v > +slider.max)) {
      slider.min = Math.min(v, +slider.min); slider.max = Math.max(v, +slider.max);
    }
    slider.value = v;
    changed();
  });
  input.addEventListener("keydown", ev => {
    // Up / down step the value by the slider's step (ten steps with Shift).
    if ((ev.key !== "ArrowUp" && ev.key !== "ArrowDown") || !slider.step || input.disabled) return;
    ev.preventDefault();
    const step = +slider.step * (ev.shiftKey ? 10 : 1) * (ev.key === "ArrowUp" ? 1 : -1);
    const next = Number((Number(input.value) + step).toFixed(decimalsOf(+slider.step)));
    if (!isFinite(next)) return;
    input.value = next;
    input.dispatchEvent(new Event("input"));
  });
  slider.addEventListener("input", () => {
    const v = Number(Number(slider.value).toFixed(decimalsOf(+slider.step || 1)));
    setValue(table, k.key, v);
    input.value = v;
    changed();
  });
  inputs.append(input, slider);
  row.slider = slider;
  row.input = input;
  row.param = k;
  return row;
}

// A new FS tooth count keeps the tooth difference Z_G - Z_R (two waves, usually 2): the CS count
// follows, so that moving Z_R alone gives a buildable drive.
function setValue(table, key, v) {
  if (table === state.design.drive && key === "flexspline_teeth" && Number.isInteger(table.flexspline_teeth)) {
    const diff = table.circular_spline_teeth - table.flexspline_teeth;
    table.circular_spline_teeth = v + diff;
    const zg = document.querySelector('.field[data-key="drive.circular_spline_teeth"]');
    if (zg) { zg.input.value = v + diff; zg.slider.value = v + diff; }
  }
  table[key] = v;
}

function derivedValue(k) {
  const d = state.view && state.view.rack_derived;
  return k.derived && d && d[k.derived] !== undefined ? Number(d[k.derived].toFixed(6)) : null;
}

function showDerived() {
  for (const row of document.querySelectorAll(".field")) {
    if (!row.param || !row.input.disabled) continue;
    const v = derivedValue(row.param);
    row.input.placeholder = v !== null ? `auto: ${v}` : `auto: ${row.param.optional_note}`;
  }
}

function applySliders(ranges) {
  for (const row of document.querySelectorAll(".field")) {
    if (!row.slider) continue;
    const r = ranges[row.dataset.key];
    if (!r) { if (row.slider.max === "") row.slider.hidden = true; continue; }
    const [section, key] = row.dataset.key.split(".");
    const v = (state.design[section] || {})[key];
    row.slider.hidden = false;
    row.slider.min = v !== undefined ? Math.min(r[0], v) : r[0];
    row.slider.max = v !== undefined ? Math.max(r[1], v) : r[1];
    row.slider.step = r[2];
    if (v !== undefined && document.activeElement !== row.slider) row.slider.value = v;
  }
}

// A new variant (tooth family, wave generator) keeps the keys both share and takes the rest from
// the server's loaded design where it has them.
function fillVariant(sec) {
  const table = state.design[sec.section];
  const keys = sec.variants[table.type] || [];
  for (const k of Object.keys(table)) if (!keys.includes(k)) delete table[k];
  const initial = state.schema.design[sec.section] || {};
  for (const k of sec.keys) {
    if (!keys.includes(k.key) || table[k.key] !== undefined || k.optional) continue;
    if (initial[k.key] !== undefined) table[k.key] = initial[k.key];
    else if (k.key === "beta_deg") table[k.key] = 25.0;
  }
}

function loadDesign(design) {
  state.design = JSON.parse(JSON.stringify(design));
  // Keys that only restate what the others fix (the arc centre offsets) start derived.
  for (const sec of state.schema.sections)
    for (const k of sec.keys)
      if (k.prefer_derived && state.design[sec.section]) delete state.design[sec.section][k.key];
  buildForm();
  changed();
}

// ------------------------------------------------------------------------------------ evaluation

function changed() {
  state.changedAt = performance.now();
  state.seq += 1;
  if (state.inflight) { state.pending = true; return; }
  evaluateNow();
}

async function evaluateNow() {
  state.inflight = true;
  state.pending = false;
  const seq = state.seq, t0 = state.changedAt;
  setStatus("busy", "evaluating …");
  let r;
  const sent = performance.now();
  try { r = await api("/api/evaluate", {design: state.design}); }
  catch (e) { r = {ok: false, data: {error: {key: "", line: "the server does not answer: " + e}}}; }
  const answered = performance.now();
  if (r.ok) showView(r.data); else showError(r.data.error || {key: "", line: "unexpected answer " + r.status});
  if (seq === state.seq) {
    const done = performance.now(), ms = done - t0;
    state.latency.push(ms);
    state.timing.push({total: ms, waited: sent - t0, request: answered - sent, page: done - answered,
                       evaluate: r.ok ? r.data.evaluate_ms : null, server: r.ok ? r.data.server_ms : null});
    if (r.ok) setStatus(r.data.passed ? "pass" : "fail",
      `updated in ${ms.toFixed(0)} ms (evaluation ${r.data.evaluate_ms.toFixed(0)} ms, server ${r.data.server_ms.toFixed(0)} ms)`);
  }
  state.inflight = false;
  if (state.pending) evaluateNow();
  else if (r.ok) scheduleSensitivity(seq);
}

// The gap's sensitivity (four more envelope runs) once the edits have paused: it says how far the
// ill-conditioned gap's verdict can be trusted, and is not worth slowing every update for.
let sensitivityTimer = null;
function scheduleSensitivity(seq) {
  clearTimeout(sensitivityTimer);
  $("#sensitivity").textContent = "";
  if (!state.view || !state.view.plots.gap.R.length) return;
  sensitivityTimer = setTimeout(async () => {
    if (seq !== state.seq || state.inflight) return;
    $("#sensitivity").textContent = "gap sensitivity: computing …";
    const r = await api("/api/sensitivity", {design: state.design});
    if (seq !== state.seq) return;
    if (!r.ok) { $("#sensitivity").textContent = ""; return; }
    const um = v => v === null ? "n/a" : (v * 1e3).toFixed(3);
    const parts = Object.entries(r.data.sensitivity).map(([k, g]) =>
      `${k.replace("max_radial_deformation", "w_0").replace("neutral_radius", "r")}: ${um(g.gap_addendum_outside_mm)} / ${um(g.gap_dedendum_outside_mm)}`);
    $("#sensitivity").textContent = `E_A outside / E_D outside (µm) now ${um(r.data.gap_addendum_outside_mm)} / ${um(r.data.gap_dedendum_outside_mm)}; with ${parts.join(" · ")}`;
  }, 400);
}

function setStatus(kind, text) {
  const s = $("#status");
  s.className = "status " + kind;
  s.textContent = text;
}

function clearErrors() {
  for (const e of document.querySelectorAll(".error")) e.textContent = "";
  for (const e of document.querySelectorAll(".bad")) e.classList.remove("bad");
  $("#design-error").hidden = true;
}

function showError(err) {
  clearErrors();
  state.error = err;
  const key = err.key || "";
  let target = key && document.querySelector(`.error[data-key="${CSS.escape(key)}"]`);
  if (!target && key.includes(".")) target = document.querySelector(`.error[data-key="${CSS.escape(key.split(".")[0])}"]`);
  if (target) {
    target.textContent = err.message || err.line;
    target.closest(".field, .section")?.classList.add("bad");
    const sec = target.closest("details");
    if (sec) sec.open = true;
  }
  const banner = $("#design-error");
  banner.hidden = false;
  banner.textContent = "Cannot evaluate: " + err.line + " (the plots show the last design that could be built)";
  setStatus("error", "not evaluated");
  $("#results").classList.add("stale");
}

function showView(view) {
  clearErrors();
  state.error = null;
  state.view = view;
  $("#results").classList.remove("stale");
  applySliders(view.sliders);
  showDerived();
  const failed = view.checks.filter(c => !c.passed);
  const verdict = $("#verdict");
  verdict.className = "verdict " + (failed.length ? "fail" : "pass");
  verdict.textContent = failed.length
    ? `${failed.length} of ${view.checks.length} checks fail: ${failed.map(c => c.name).join(", ")}`
    : `All ${view.checks.length} checks pass`;
  $("#title").textContent = view.name;
  renderChecks();
  renderFigures();
  const w = $("#warnings");
  w.replaceChildren(...view.warnings.map(t => { const li = document.createElement("li"); li.textContent = t; return li; }));
  $("#warnings-box").hidden = !view.warnings.length;
  $("#warn-count").textContent = view.warnings.length;
  drawPlots();
}

function checkCells(c) {
  if (!c) return `<td></td><td></td>`;
  return `<td class="${c.passed ? "ok" : "no"}">${c.passed ? "pass" : "FAIL"}</td><td class="v">${fmt(c.value)}</td>`;
}

function renderChecks() {
  const v = state.view, p = state.pinned;
  const head = `<tr><th>check</th><th></th><th>value</th>${p ? `<th class="pin">pinned</th><th class="pin">value</th>` : ""}<th>limit</th><th>margin</th></tr>`;
  const rows = v.checks.map((c, i) => {
    const pc = p && p.checks.find(x => x.name === c.name);
    return `<tr title="${c.note || ""}"><td>${c.name}</td>${checkCells(c)}${p ? checkCells(pc).replace(/<td/g, '<td data-pin="1"') : ""}<td class="lim">${c.limit}</td><td class="v">${c.margin === null || c.margin === undefined ? "" : fmt(c.margin)}</td></tr>`;
  }).join("");
  $("#checks").innerHTML = head + rows;
}

function renderFigures() {
  const v = state.view, p = state.pinned;
  const head = `<tr><th>figure</th><th>value</th>${p ? `<th class="pin">pinned</th>` : ""}</tr>`;
  const rows = v.key_figures.map(f => {
    const pf = p && p.key_figures.find(x => x.key === f.key);
    return `<tr><td>${f.label}</td><td class="v">${fmt(f.value, f.unit)}</td>${p ? `<td class="v pin">${pf ? fmt(pf.value, pf.unit) : ""}</td>` : ""}</tr>`;
  }).join("");
  const iv = v.contact_intervals_deg.map(([a, b]) => `${a.toFixed(2)}–${b.toFixed(2)}°`).join(", ") || "none";
  $("#figures").innerHTML = head + rows + `<tr><td>contact intervals φ</td><td class="v" colspan="${p ? 2 : 1}">${iv}</td></tr>`;
  const d = v.derived;
  $("#derived").textContent = `ratio ${d.ratio.toFixed(1)} · r2 ${d.r2.toFixed(4)} · r_aR ${d.r_aR.toFixed(4)} · r_G ${d.r_G.toFixed(4)} · r_aG ${d.r_aG.toFixed(4)} mm · m(Z_G−Z_R)/2 = ${d.nominal_w0.toPrecision(4)} mm`;
}

// ------------------------------------------------------------------------------------ plots

const charts = {};
const PIN = "#8a8a8a";

function zip(x, y) { const out = new Array(2 * x.length); for (let i = 0; i < x.length; i++) { out[2 * i] = x[i]; out[2 * i + 1] = y[i]; } return out; }
function rot(xy, a) {  // turn points by a (rad) from y towards x, as the core's rotate()
  const c = Math.cos(a), s = Math.sin(a), out = new Array(xy.length);
  for (let i = 0; i < xy.length; i += 2) { out[i] = xy[i] * c + xy[i + 1] * s; out[i + 1] = -xy[i] * s + xy[i + 1] * c; }
  return out;
}
function place(xy, turn, ox, oy) {  // tooth frame -> CS frame: Rot(Phi) p + o
  const out = rot(xy, turn);
  for (let i = 0; i < out.length; i += 2) { out[i] += ox; out[i + 1] += oy; }
  return out;
}

function poseIndex(t) {
  const want = Number($("#phi").value);
  let best = 0;
  t.poses.phi_deg.forEach((p, i) => { if (Math.abs(p - want) < Math.abs(t.poses.phi_deg[best] - want)) best = i; });
  return best;
}

function teethLayers(t, pinned) {
  const out = [];
  for (const k of [-1, 0, 1])
    for (const row of t.cs)
      out.push({xy: rot(row.xy, k * t.space_angle), color: pinned ? PIN : "#111", width: pinned ? 1.2 : 2,
                dash: pinned ? "4 3" : "", name: pinned ? "pinned CS / FS" : (k === 0 ? "CS" : ""), noFit: pinned});
  const i = poseIndex(t), P = t.poses;
  if ($("#ghosts").checked && !pinned) {
    // The swept positions every 5 deg, each outline thinned to every 4th point (context only).
    const outline = [].concat(...t.fs.map(r => r.xy)), thin = [];
    for (let q = 0; q < outline.length; q += 8) thin.push(outline[q], outline[q + 1]);
    thin.push(outline[outline.length - 2], outline[outline.length - 1]);
    for (let j = 0; j < P.phi_deg.length; j += 5)
      if (j !== i) out.push({xy: place(thin, P.turn[j], P.x[j], P.y[j]), color: "#c9c9c9", width: 0.7, noFit: true});
  }
  for (const row of t.fs)
    out.push({xy: place(row.xy, P.turn[i], P.x[i], P.y[i]), color: pinned ? PIN : (t.colours[row.part] || "#d62728"),
              width: pinned ? 1.2 : 1.8, dash: pinned ? "4 3" : "", name: pinned ? "pinned CS / FS" : row.part, noFit: true});
  return out;
}

// A chart is redrawn only when what it shows changed (a rack change leaves the wave generator's).
const drawn = {};
function drawIfChanged(name, key, draw) {
  if (drawn[name] === key) return;
  drawn[name] = key;
  draw();
}

function drawPlots() {
  const v = state.view, p = state.pinned;
  if (!v) return;
  const t = v.plots.teeth;
  $("#phi-value").textContent = `${t.poses.phi_deg[poseIndex(t)].toFixed(0)}°`;
  const circ = [[t.circles.r_aG, "#888", "2 3", "r_aG"], [t.circles.r_G, "#bbb", "6 3", "r_G"]];
  charts.teeth.draw([...(p ? teethLayers(p.plots.teeth, true) : []), ...teethLayers(t, false)], {hlines: circ});

  const c = v.plots.clearance;
  const cl = [
    {xy: zip(c.phi_deg, c.tooth), color: "#bdbdbd", width: 5, name: "tooth (smaller of both flanks)"},
    {xy: zip(c.phi_deg, c.right), color: "#d62728", width: 1.3, name: "right flank"},
    {xy: zip(c.phi_deg, c.left), color: "#1f77b4", width: 1.3, name: "left flank"},
  ];
  if (p) cl.unshift({xy: zip(p.plots.clearance.phi_deg, p.plots.clearance.tooth), color: PIN, width: 1.5, dash: "5 3", name: "pinned tooth"});
  const vl = c.meshing_start_deg !== null ? [[c.meshing_start_deg, "#000", "2 2", `meshing start ${c.meshing_start_deg.toFixed(2)}°`]] : [];
  charts.clearance.draw(cl, {bands: c.intervals_deg.map(([a, b]) => [a, b, "#ffd27f"]),
                             hlines: [[c.tolerance_um, "#555", "4 3", `contact tolerance ${c.tolerance_um} µm`], [0, "#999", ""]], vlines: vl});

  const g = v.plots.gap;
  const gl = [{xy: zip(g.R, g.gap_um), color: "#111", width: 1.8, name: "E_A − E_D (normal distance)"}];
  if (p && p.plots.gap.R.length) gl.unshift({xy: zip(p.plots.gap.R, p.plots.gap.gap_um), color: PIN, width: 1.5, dash: "5 3", name: "pinned"});
  const gh = g.limit_um === null ? [] : [[g.limit_um, "#d62728", "5 3", `gap limit ${g.limit_um.toFixed(2)} µm`],
                                        [-g.containment_um, "#1f77b4", "5 3", `E_D outside E_A limit ${g.containment_um} µm`], [0, "#999", ""]];
  charts.gap.draw(gl, {hlines: gh, vlines: g.r_aG ? [[g.r_aG, "#888", "2 3", "r_aG"]] : []});
  $("#gap-none").hidden = g.R.length > 0;

  const w = v.plots.wave;
  const wl = [{xy: zip(w.phi_deg, w.w), color: "#1f77b4", width: 1.6, name: "w radial"},
              {xy: zip(w.phi_deg, w.v), color: "#2ca02c", width: 1.6, name: "v tangential"}];
  if (p) wl.unshift({xy: zip(p.plots.wave.phi_deg, p.plots.wave.w), color: PIN, width: 1.4, dash: "5 3", name: "pinned w"});
  const forces = w.beta_deg === null ? [] : [w.beta_deg, 180 - w.beta_deg, 180 + w.beta_deg, 360 - w.beta_deg]
    .map((x, i) => [x, "#ff7f0e", "5 3", i ? "" : `forces at ±β = ${w.beta_deg}°`]);
  drawIfChanged("wave", JSON.stringify([w, p && p.plots.wave.w]), () =>
    charts.wave.draw(wl, {hlines: [[0, "#999", ""]], vlines: [...[90, 180, 270].map(x => [x, "#ddd", ""]), ...forces]}));
}

function makeCharts() {
  charts.teeth = new Chart($("#plot-teeth"), {xLabel: "x_g (mm)", yLabel: "y_g (mm), CS frame", equal: true,
    home: () => {
      const t = state.view && state.view.plots.teeth;
      if (!t) return null;
      const half = t.space_angle / 2, r = t.circles.r_root;
      return [-2.1 * half * r, 2.1 * half * r, r - 1.15 * (r - t.circles.r_aG) - 0.6, r + 0.04];
    }});
  charts.clearance = new Chart($("#plot-clearance"), {xLabel: "wave-generator angle φ (deg)", yLabel: "clearance (µm)",
    home: () => {
      const c = state.view && state.view.plots.clearance;
      if (!c) return null;
      if ($("#clear-full").checked) return null;
      return [0, 90, -0.5 * c.tolerance_um, 12 * c.tolerance_um];
    }});
  charts.gap = new Chart($("#plot-gap"), {xLabel: "R (mm), from the common centre", yLabel: "signed gap (µm)"});
  charts.wave = new Chart($("#plot-wave"), {xLabel: "φ (deg) from the major axis", yLabel: "deformation (mm)"});
}

// ------------------------------------------------------------------------------------ actions

function download(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

function note(text, kind) {
  const n = $("#note");
  n.textContent = text;
  n.className = "note " + (kind || "");
}

async function downloadToml() {
  const r = await api("/api/toml", {design: state.design});
  if (!r.ok) return note(r.data.error.line, "bad");
  const m = /filename="([^"]+)"/.exec(r.headers.get("content-disposition") || "");
  download(r.data, m ? m[1] : "design.toml");
  note("design file downloaded");
}

async function save(target) {
  let r = await api("/api/save", {design: state.design, target});
  if (r.status === 409 && confirm(`${r.data.exists} exists. Overwrite it?`))
    r = await api("/api/save", {design: state.design, target, overwrite: true});
  if (r.status === 409) return note("not saved");
  if (!r.ok) return note(r.data.error.line, "bad");
  note(`saved ${r.data.path}`, "good");
}

async function openFile(file) {
  const text = await file.text();
  const r = await api("/api/parse", {text});
  if (!r.ok) return note(`${file.name}: ${r.data.error.line}`, "bad");
  loadDesign(r.data.design);
  note(`opened ${file.name}`, "good");
}

function jobBox(kind) {
  const box = document.createElement("div");
  box.className = "job";
  box.innerHTML = `<b>${kind}</b><progress max="1" value="0"></progress><span class="job-state">starting</span>
    <span class="job-line"></span><button class="cancel">cancel</button>`;
  $("#jobs").prepend(box);
  return box;
}

async function startJob(kind) {
  const body = {kind, design: state.design};
  if (kind === "optimise") {
    body.method = $("#opt-method").value;
    body.max_evaluations = Number($("#opt-budget").value);
  }
  const r = await api("/api/jobs", body);
  if (!r.ok) return note(r.data.error.line, "bad");
  const box = jobBox(kind), id = r.data.id;
  $(".cancel", box).onclick = () => api(`/api/jobs/${id}`, undefined, "DELETE");
  const poll = async () => {
    const s = (await api(`/api/jobs/${id}`)).data;
    $("progress", box).value = s.share;
    const verdict = s.state === "done" && kind === "optimise"
      ? (s.passed ? ": the result passes every check" : ": no design found passes every check; the best one is kept") : "";
    $(".job-state", box).textContent = s.state + (s.state === "running" ? ` ${(100 * s.share).toFixed(0)} %` : verdict);
    $(".job-line", box).textContent = s.error || s.last;
    if (s.state === "running") return setTimeout(poll, 500);
    $(".cancel", box).remove();
    if (s.state !== "done") return;
    const actions = document.createElement("div");
    actions.className = "job-actions";
    const get = document.createElement("a");
    get.href = `/api/jobs/${id}/file`;
    get.textContent = "download";
    get.setAttribute("download", "");
    actions.appendChild(get);
    if (state.schema.out) {
      const keep = document.createElement("button");
      keep.textContent = "save to output folder";
      keep.onclick = async () => { const q = await api(`/api/jobs/${id}/save`, {}); note(q.ok ? `saved ${q.data.path}` : q.data.error.line, q.ok ? "good" : "bad"); };
      actions.appendChild(keep);
    }
    if (kind === "optimise") {
      const load = document.createElement("button");
      load.textContent = "pin current, load result";
      load.onclick = () => { pin(); loadDesign(s.design); };
      actions.appendChild(load);
      const pre = document.createElement("details");
      pre.innerHTML = `<summary>optimiser's summary</summary><pre></pre>`;
      $("pre", pre).textContent = s.summary;
      actions.appendChild(pre);
    }
    box.appendChild(actions);
  };
  poll();
}

function pin() {
  if (!state.view) return;
  state.pinned = JSON.parse(JSON.stringify(state.view));
  $("#pin").textContent = `unpin “${state.pinned.name}”`;
  $("#pin-note").textContent = `compared with pinned “${state.pinned.name}” (grey, dashed)`;
  showView(state.view);
}

function togglePin() {
  if (state.pinned) {
    state.pinned = null;
    $("#pin").textContent = "pin for comparison";
    $("#pin-note").textContent = "";
    showView(state.view);
  } else pin();
}

async function main() {
  const r = await api("/api/schema");
  state.schema = r.data;
  $("#source").textContent = r.data.file ? r.data.file : "the paper's example (read only)";
  $("#save-file").hidden = !r.data.file;
  $("#save-out").hidden = !r.data.out;
  if (r.data.out) $("#save-out").title = `write <name>.toml into ${r.data.out}`;
  makeCharts();
  $("#open").addEventListener("change", ev => { if (ev.target.files[0]) openFile(ev.target.files[0]); ev.target.value = ""; });
  $("#download").onclick = downloadToml;
  $("#save-file").onclick = () => save("file");
  $("#save-out").onclick = () => save("out");
  $("#report").onclick = () => startJob("report");
  $("#exports").onclick = () => startJob("exports");
  $("#optimise").onclick = () => startJob("optimise");
  $("#pin").onclick = togglePin;
  $("#phi").addEventListener("input", drawPlots);
  $("#phi-start").onclick = () => {
    const start = state.view && state.view.plots.clearance.meshing_start_deg;
    if (start !== null && start !== undefined) { $("#phi").value = Math.round(start); drawPlots(); }
  };
  $("#ghosts").addEventListener("change", drawPlots);
  $("#clear-full").addEventListener("change", () => { charts.clearance.view = null; drawPlots(); });
  loadDesign(r.data.design);
}

main();
