// The results of the browser designer: checks and key figures tables (with the pinned design's
// column) and the four live plots (the pinned design grey and dashed). Uses app.js's state.
"use strict";

// A table is rebuilt only when its text changed (a rebuilt table is laid out anew).
function setHTML(element, html) {
  if (element.shownHTML === html) return;
  element.shownHTML = html;
  element.innerHTML = html;
}

// A check's unit as shown beside its value ("count": a plain number).
function checkUnit(c) { return c.unit === "count" ? "" : c.unit; }

function checkCells(c) {
  if (!c) return `<td></td><td></td>`;
  const verdict = c.applicable === false ? ["na", "n/a"] : c.passed ? ["ok", "pass"] : ["no", "FAIL"];
  return `<td class="${verdict[0]}">${verdict[1]}</td><td class="v">${fmt(c.value, checkUnit(c))}</td>`;
}

function renderChecks() {
  const v = state.view, p = state.pinned;
  const head = `<tr><th>check</th><th></th><th>value</th>${p ? `<th class="pin">pinned</th><th class="pin">value</th>` : ""}<th>limit</th><th>margin</th></tr>`;
  const rows = v.checks.map((c, i) => {
    const pc = p && p.checks.find(x => x.name === c.name);
    return `<tr title="${c.note || ""}"><td>${c.name}</td>${checkCells(c)}${p ? checkCells(pc).replace(/<td/g, '<td data-pin="1"') : ""}<td class="lim">${c.rule ?? c.limit}</td><td class="v">${c.margin === null || c.margin === undefined ? "" : fmt(c.margin, checkUnit(c))}</td></tr>`;
  }).join("");
  setHTML($("#checks"), head + rows);
  // With the pinned design's columns the checks need the whole width: the figures go below them.
  $("#checks").closest(".tables").classList.toggle("wide", !!p);
}

function renderFigures() {
  const v = state.view, p = state.pinned;
  const head = `<tr><th>figure</th><th>value</th>${p ? `<th class="pin">pinned</th>` : ""}</tr>`;
  const rows = v.key_figures.map(f => {
    const pf = p && p.key_figures.find(x => x.key === f.key);
    return `<tr><td>${f.label}</td><td class="v">${fmt(f.value, f.unit)}</td>${p ? `<td class="v pin">${pf ? fmt(pf.value, pf.unit) : ""}</td>` : ""}</tr>`;
  }).join("");
  const intervals = x => x.contact_intervals_deg.map(([a, b]) => `${a.toFixed(2)}–${b.toFixed(2)}°`).join(", ") || "none";
  setHTML($("#figures"), head + rows + `<tr><td>contact intervals φ</td><td class="v">${intervals(v)}</td>` +
    (p ? `<td class="v pin">${intervals(p)}</td>` : "") + "</tr>");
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
    out.push({xy: place(row.xy, P.turn[i], P.x[i], P.y[i]), color: pinned ? PIN : (t.colours[row.part] || "#555555"),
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
                             hlines: [[c.tolerance_um, "#555", "4 3", `near-contact band ${c.tolerance_um} µm`], [0, "#999", ""]], vlines: vl});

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
  $("#wave-reading").textContent = w.kinematics === "exact"
    ? "exact reading: the exact neutral curve, w = ρ − r and v = r (ψ − φ) at the material angle φ"
    : "paper's reading: the small-displacement form (Eq. 2-4)";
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
