// The form of the browser designer: built from the server's description of the design file
// (groups, keys, symbols, units, ranges, optional keys, types that pick keys). Uses app.js's state.
"use strict";

// ------------------------------------------------------------------------------------ the form

// Design-file sections that are left out of the design while none of their keys is given
// ([material] and the as-built sections; the server's description says which).
function optionalTable(section) {
  return state.schema.sections.some(s => s.section === section && s.optional_table);
}

// The design-file section a group's table sits in: a tooth family is a [rack] or a [flexspline_tooth].
function groupSection(sec) {
  const sections = [...new Set(Object.values(sec.type_sections || {}))];
  return sections.find(s => state.design[s] && typeof state.design[s] === "object") || sections[0] || sec.section;
}

function groupType(sec) {
  const table = state.design[groupSection(sec)] || {};
  return table.type ?? sec.type_default;
}

function sectionKeys(sec) {
  const variants = sec.variants || {}, section = groupSection(sec), type = groupType(sec);
  const keys = sec.keys.filter(k => k.section === section);
  if (type && variants[type]) return keys.filter(k => variants[type].includes(k.key));
  return keys;
}

function buildForm() {
  const form = $("#form");
  // A rebuilt form (another family) keeps the sections the user opened or closed.
  const wasOpen = Object.fromEntries([...form.querySelectorAll("details.section")].map(b => [b.dataset.section, b.open]));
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
    // Analysis and the optional tables the design leaves out start folded.
    box.open = wasOpen[sec.section] ?? (sec.section !== "analysis" && (!sec.optional_table || !!state.design[sec.section]));
    box.dataset.section = sec.section;
    box.innerHTML = `<summary>${sec.heading}</summary><div class="section-error error" data-key="${groupSection(sec)}"></div>`;
    form.appendChild(box);
    for (const k of sectionKeys(sec)) box.appendChild(fieldRow(sec, k));
  }
  applySliders(state.view ? state.view.sliders : {});
  showDerived();
}

function fieldRow(sec, k) {
  const full = `${k.section}.${k.key}`;
  // A section the design has no table for ([material], [errors], ...) gets one only when a key in it is given.
  const table = state.design[k.section] || {};
  const attach = () => { state.design[k.section] = table; };
  const drop = () => {
    delete table[k.key];
    if (!Object.keys(table).length && optionalTable(k.section)) delete state.design[k.section];
  };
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
    for (const c of k.choices) {
      const option = new Option(c, c);
      // A type that names a file (imported tooth, measured curve) only as the server's own design file does.
      const section = (sec.type_sections || {})[c] || k.section;
      if (k.key === "type" && (sec.variants[c] || []).includes("file") && (state.schema.design[section] || {}).type !== c) {
        option.disabled = true;
        option.textContent = `${c} (names a file: start strainwave serve with such a design file)`;
      }
      sel.append(option);
    }
    sel.value = table[k.key] ?? (k.key === "type" ? sec.type_default : (k.optional ? "" : k.choices[0]));
    sel.addEventListener("change", () => {
      if (k.key === "type") {
        // The table of the type left is kept for a switch back; a family of another section moves
        // the table ([rack] <-> [flexspline_tooth]).
        leftTables[table.type ?? sec.type_default] = JSON.parse(JSON.stringify(table));
        const section = (sec.type_sections || {})[sel.value] || k.section;
        if (section !== k.section) delete state.design[k.section];
        // A generator that sets w_0 itself (Fourier, measured): [drive] w_0 is left out, as the parser asks.
        if ((sec.sets_deformation || []).includes(sel.value) && state.design.drive)
          delete state.design.drive.max_radial_deformation;
        const kept = leftTables[sel.value];
        if (kept) state.design[section] = JSON.parse(JSON.stringify(kept));
        else {
          if (section !== k.section) state.design[section] = {};
          state.design[section].type = sel.value;
          fillVariant(sec, section);
        }
        buildForm();
      } else if (sel.value === "") drop(); else { attach(); table[k.key] = sel.value; }
      changed();
    });
    inputs.appendChild(sel);
    return row;
  }
  if (k.kind === "bool") {
    // A flag: ticked writes true, unticked leaves the key out (the parser's default, false).
    const box = document.createElement("input");
    box.type = "checkbox";
    box.name = full;
    box.checked = table[k.key] === true;
    box.title = k.optional_note ? `unticked: ${k.optional_note}` : "";
    box.addEventListener("change", () => { if (box.checked) { attach(); table[k.key] = true; } else drop(); changed(); });
    const l = document.createElement("label");
    l.className = "flag";
    l.append(box, box.checked ? "yes" : "no");
    box.addEventListener("change", () => { l.lastChild.textContent = box.checked ? "yes" : "no"; });
    inputs.appendChild(l);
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
        attach();
        table[k.key] = guess ?? (input.value.trim() !== "" ? Number(input.value) : Number(slider.value));
        input.value = table[k.key];
      } else drop();
      syncEnabled();
      changed();
    });
  }
  const syncEnabled = () => {
    const on = !auto || auto.checked;
    input.disabled = slider.disabled = !on;
    input.placeholder = on ? "" : autoText(k);
    if (!on) input.value = "";
  };
  const isList = k.kind === "list";
  if (isList) { slider.hidden = true; input.classList.add("list"); input.placeholder = "numbers, comma separated"; }
  input.value = isList ? (table[k.key] || []).join(", ") : (table[k.key] ?? "");
  syncEnabled();
  input.addEventListener("input", () => {
    const text = input.value.trim();
    if (isList) {
      const values = text.split(/[\s,;]+/).filter(Boolean).map(Number);
      if (!values.length || values.some(x => !isFinite(x))) return showInvalid(row.dataset.key, "numbers, separated by commas");
      attach();
      table[k.key] = values;
      changed();
      return;
    }
    const v = Number(text);
    if (text === "" || !isFinite(v) || (k.kind === "int" && !Number.isInteger(v)))
      return showInvalid(row.dataset.key, text === "" ? "enter a value" : (k.kind === "int" ? "must be an integer" : "must be a number"));
    attach();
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
    attach();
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
  const d = state.view && state.view.tooth_derived;
  return k.derived && d && d[k.derived] !== undefined ? Number(d[k.derived].toFixed(6)) : null;
}

// What a left-out key's field says it takes (the field is then as wide as the row: no slider).
function autoText(k) {
  return k.optional_note ? `auto: ${k.optional_note.replace(/ when left out$/, "")}` : "left out";
}

function showDerived() {
  for (const row of document.querySelectorAll(".field")) {
    if (!row.param || !row.input.disabled) continue;
    const v = derivedValue(row.param);
    const text = v !== null ? `auto: ${v}` : autoText(row.param);
    if (row.input.placeholder !== text) row.input.placeholder = text;
  }
}

function applySliders(ranges) {
  for (const row of document.querySelectorAll(".field")) {
    if (!row.slider) continue;
    const r = ranges[row.dataset.key];
    if (!r) { if (row.slider.max === "") row.slider.hidden = true; continue; }
    const [section, key] = row.dataset.key.split(".");
    const v = (state.design[section] || {})[key];
    // Only what changed is set: each write to a range input restyles it, even with the same value.
    const set = (name, value) => { if (row.slider[name] !== String(value)) row.slider[name] = value; };
    if (row.slider.hidden) row.slider.hidden = false;
    set("min", v !== undefined ? Math.min(r[0], v) : r[0]);
    set("max", v !== undefined ? Math.max(r[1], v) : r[1]);
    set("step", r[2]);
    if (v !== undefined && document.activeElement !== row.slider) set("value", v);
  }
}

// Tables of the types (tooth families, wave generators) the user switched away from, by type.
const leftTables = {};

// A variant new to this session takes the server's first values for it where it has them (a
// buildable tooth scaled to the module, view.starting; its other optional keys their defaults),
// else keeps the keys it shares with the last type; the remaining required ones come from the
// server's loaded design where it has them.
function fillVariant(sec, section) {
  const table = state.design[section];
  const keys = sec.variants[table.type] || [];
  const start = (state.view && state.view.starting || {})[table.type];
  for (const k of Object.keys(table)) if (!keys.includes(k) || (start && k !== "type")) delete table[k];
  Object.assign(table, start || {});
  const initial = state.schema.design[section] || {};
  for (const k of sec.keys.filter(k => k.section === section)) {
    if (!keys.includes(k.key) || table[k.key] !== undefined || k.optional) continue;
    if (initial[k.key] !== undefined) table[k.key] = initial[k.key];
  }
}

function loadDesign(design) {
  state.design = JSON.parse(JSON.stringify(design));
  for (const type of Object.keys(leftTables)) delete leftTables[type];
  // Keys that only restate what the others fix (the arc centre offsets) start derived.
  for (const sec of state.schema.sections)
    for (const k of sec.keys)
      if (k.prefer_derived && state.design[k.section]) delete state.design[k.section][k.key];
  buildForm();
  changed();
}
