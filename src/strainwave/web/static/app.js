// The browser designer's state, its live re-evaluation (one request in flight, the newest design
// sent next; the gap's sensitivity once edits pause) and its actions (open, save, report, exports,
// optimise, pin). The form is form.js, the tables and plots views.js, the charts plot.js.
"use strict";

const $ = (sel, root = document) => root.querySelector(sel);
const state = {
  schema: null, design: null, view: null, pinned: null, error: null, invalid: null,
  inflight: false, pending: false, seq: 0, changedAt: null, latency: [], timing: [],
};
window.designer = state;   // the browser test reads latencies here

async function api(path, body, method, marks) {
  const r = await fetch(path, {method: method || (body === undefined ? "GET" : "POST"),
    headers: {"Content-Type": "application/json"}, body: body === undefined ? undefined : JSON.stringify(body)});
  if (marks) {
    marks.answered = performance.now();
    marks.bytes = Number(r.headers.get("content-length")) || null;
    const handler = /handler;dur=([\d.]+)/.exec(r.headers.get("server-timing") || "");
    marks.handler = handler ? Number(handler[1]) : null;
  }
  const type = r.headers.get("content-type") || "";
  const data = type.includes("json") ? await r.json() : await r.blob();
  return {ok: r.ok, status: r.status, data, headers: r.headers};
}

// After the browser has painted what the last update drew: a frame's callback runs before its
// style, layout and paint; a task queued from it runs once they are done.
function afterPaint() {
  return new Promise(resolve => requestAnimationFrame(() => setTimeout(resolve, 0)));
}

function fmt(v, unit) {
  if (v === null || v === undefined) return "n/a";
  if (typeof v === "boolean") return v ? "yes" : "no";
  if (typeof v !== "number") return String(v);
  if (unit === "mm" && Math.abs(v) < 0.01) return v === 0 ? "0 µm" : (v * 1e3).toPrecision(4) + " µm";
  const s = Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : v.toPrecision(5);
  return s.replace(/(\.\d*?)0+($|e)/, "$1$2").replace(/\.($|e)/, "$1") + (unit && unit !== "mm" ? " " + unit : unit ? " mm" : "");
}

function decimalsOf(step) { return Math.max(0, Math.min(8, -Math.floor(Math.log10(step) + 1e-9))); }

// ------------------------------------------------------------------------------------ evaluation

function changed() {
  state.invalid = null;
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
  const marks = {sent: performance.now()};
  try { r = await api("/api/evaluate", {design: state.design}, undefined, marks); }
  catch (e) { r = {ok: false, data: {error: {key: "", line: "the server does not answer: " + e}}}; }
  marks.parsed = performance.now();
  if (r.ok) showView(r.data, marks); else showError(r.data.error || {key: "", line: "unexpected answer " + r.status});
  // A value refused on the page since this request went out: the answer is for the design before it.
  if (state.invalid) showError(state.invalid);
  marks.drawn = performance.now();
  if (seq === state.seq) {
    await afterPaint();
    // From the input event to the update painted; its parts: waiting for an earlier request, the
    // request (of it the server's handler, of that the live view, of that the evaluation; the rest
    // is transport), reading the JSON, tables and fields, plots, layout and paint.
    const done = performance.now(), ms = done - t0, ev = r.ok ? r.data : {};
    state.latency.push(ms);
    state.timing.push({total: ms, waited: marks.sent - t0, request: (marks.answered || marks.parsed) - marks.sent,
                       json: marks.parsed - (marks.answered || marks.parsed), tables: (marks.applied || marks.drawn) - marks.parsed,
                       plots: marks.drawn - (marks.applied || marks.drawn), paint: done - marks.drawn,
                       evaluate: r.ok ? ev.evaluate_ms : null, server: r.ok ? ev.server_ms : null, handler: marks.handler,
                       bytes: marks.bytes});
    if (r.ok && !state.invalid) setStatus(ev.passed ? "pass" : "fail",
      `updated in ${ms.toFixed(0)} ms (server ${ev.server_ms.toFixed(0)} ms, of which evaluation ${ev.evaluate_ms.toFixed(0)} ms)`);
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

// Only what shows an error is touched: a write, even of the same text, makes the page lay out anew.
function clearErrors() {
  for (const e of document.querySelectorAll(".error")) if (e.firstChild) e.textContent = "";
  for (const e of document.querySelectorAll(".bad")) e.classList.remove("bad");
  if (!$("#design-error").hidden) $("#design-error").hidden = true;
}

function showError(err) {
  clearErrors();
  state.error = err;
  const key = err.key || "";
  let target = key && document.querySelector(`.error[data-key="${CSS.escape(key)}"]`);
  if (!target && key.includes(".")) target = document.querySelector(`.error[data-key="${CSS.escape(key.split(".")[0])}"]`);
  if (target) {
    const row = target.closest(".field");
    const optional = row && row.param && row.param.optional && row.param.optional_note;
    target.textContent = (err.message || err.line) + (optional ? ` (or untick “set”: ${row.param.optional_note})` : "");
    target.closest(".field, .section")?.classList.add("bad");
    const sec = target.closest("details");
    if (sec) sec.open = true;
    // The message sits below its field: bring it into view when the field is at the column's foot.
    (row || target).scrollIntoView({block: "nearest"});
  }
  const banner = $("#design-error");
  banner.hidden = false;
  banner.textContent = "Cannot evaluate: " + err.line + " (the plots show the last design that could be built)";
  setStatus("error", "not evaluated");
  $("#results").classList.add("stale");
}

// A value the page refuses before sending (empty, not a number): nothing is evaluated, so the
// results are the last good design's, said as for the server's refusals.
function showInvalid(key, message) {
  state.seq += 1;                      // an answer still in flight is for the design before
  state.invalid = {key, line: `${key}: ${message}`, message};
  showError(state.invalid);
}

function showView(view, marks) {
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
  // The live checks judge the design as drawn; [errors] and [load] are the drive as built's.
  const built = ["errors", "load"].filter(k => state.design[k] && Object.keys(state.design[k]).length);
  $("#scope-note").hidden = !built.length;
  $("#scope-note").textContent = built.length ? `The checks judge the design as drawn: its ${built.map(k => `[${k}]`).join(" and ")} ` +
    "are read by “analyse as built” (backlash, interference and transmission error with them)." : "";
  renderChecks();
  renderFigures();
  const w = $("#warnings");
  w.replaceChildren(...view.warnings.map(t => { const li = document.createElement("li"); li.textContent = t; return li; }));
  $("#warnings-box").hidden = !view.warnings.length;
  $("#warn-count").textContent = `${view.warnings.length} warning${view.warnings.length === 1 ? "" : "s"}`;
  if (marks) marks.applied = performance.now();
  drawPlots();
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

// A message about the last action; a good one fades after a while so that it does not read as news later.
let noteTimer = null;
function note(text, kind) {
  const n = $("#note");
  n.textContent = text;
  n.className = "note " + (kind || "");
  clearTimeout(noteTimer);
  if (kind === "good") noteTimer = setTimeout(() => { n.textContent = ""; n.className = "note"; }, 15000);
}

async function downloadToml() {
  const r = await api("/api/toml", {design: state.design});
  if (!r.ok) return note(r.data.error.line, "bad");
  const m = /filename="([^"]+)"/.exec(r.headers.get("content-disposition") || "");
  download(r.data, m ? m[1] : "design.toml");
  note("design file downloaded");
}

async function save(target) {
  note("");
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
  $("#source").textContent = `${file.name} (opened` + (state.schema.file ? `; save to file writes ${state.schema.file})` : ")");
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
  note("");
  // A report, exports or an analysis of a design that cannot be built would only fail later (the
  // optimiser may still start from one: its first step can mend it).
  const refused = state.invalid || (kind !== "optimise" && state.error);
  if (refused) return note(`${kind}: the design cannot be evaluated (${refused.line}); fix it first`, "bad");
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
    $(".job-state", box).textContent = s.state + (s.state === "running" ? ` ${(100 * s.share).toFixed(0)} %`
      : s.state === "queued" ? (s.ahead ? `, ${s.ahead} ahead` : ", next") : verdict);
    $(".job-line", box).textContent = s.error || s.last;
    if (s.state === "running" || s.state === "queued") return setTimeout(poll, 500);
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
    }
    if (s.summary) {
      const pre = document.createElement("details");
      pre.innerHTML = `<summary>${kind === "optimise" ? "optimiser's" : "the analysis'"} summary</summary><pre></pre>`;
      $("pre", pre).textContent = s.summary;
      pre.open = kind === "analyse";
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
  $("#analyse").onclick = () => startJob("analyse");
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

document.addEventListener("DOMContentLoaded", main);
