// Small SVG line charts for the live plots: axes with ticks, polylines, shaded bands, reference
// lines; wheel zooms about the pointer, drag pans, double click (or the ⟲ button) resets the view.
// An equal-aspect chart keeps one mm the same length on both axes (the tooth view).
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";

function svgEl(name, attrs, parent) {
  const e = document.createElementNS(SVGNS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

function niceTicks(lo, hi, count) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / count, p = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map(f => f * p).find(s => s >= raw);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function fmtTick(v, ticks) {
  const step = ticks.length > 1 ? Math.abs(ticks[1] - ticks[0]) : Math.abs(v) || 1;
  const d = Math.max(0, Math.min(10, -Math.floor(Math.log10(step) + 1e-9)));
  return v.toFixed(d);
}

class Chart {
  // opts: {xLabel, yLabel, equal, home: () => [x0, x1, y0, y1] or null}
  constructor(host, opts) {
    this.host = host;
    this.opts = opts;
    this.view = null;          // [x0, x1, y0, y1] the user zoomed to, null: the home view
    this.layers = [];
    this.extras = {};
    this.svg = svgEl("svg", {class: "chart", role: "img"}, host);
    this.legend = document.createElement("div");
    this.legend.className = "legend";
    host.appendChild(this.legend);
    const reset = document.createElement("button");
    reset.className = "reset";
    reset.title = "reset the view (or double click the plot)";
    reset.textContent = "⟲";
    reset.onclick = () => { this.view = null; this.render(); };
    // In the figure's caption where it has one: over the plot it would hide the data and labels there.
    const caption = host.closest("figure") && host.closest("figure").querySelector("figcaption");
    (caption || host).appendChild(reset);
    this._interact();
    this.size = null;         // [width, height] of the svg as last laid out
    this.axesKey = null;      // what the drawn axes show: kept while the range and size stay
    // The size comes from the observer, so a redraw never asks for a layout in the middle of an
    // update (four charts asking in turn would lay the page out four times).
    new ResizeObserver(entries => {
      const box = entries[entries.length - 1].contentRect;
      this.size = [box.width, box.height];
      this.render();
    }).observe(this.svg);
  }

  // layers: [{xy: [x0, y0, ...], color, width, dash, name, opacity}] and extras
  // {bands: [[x0, x1, color]], hlines: [[y, color, dash, label]], vlines: [[x, color, dash, label]]}
  draw(layers, extras) {
    this.layers = layers;
    this.extras = extras || {};
    this.render();
  }

  _data() {
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const l of this.layers) {
      if (l.noFit) continue;
      const a = l.xy;
      for (let i = 0; i < a.length; i += 2) {
        if (a[i + 1] === null) continue;
        if (a[i] < x0) x0 = a[i]; if (a[i] > x1) x1 = a[i];
        if (a[i + 1] < y0) y0 = a[i + 1]; if (a[i + 1] > y1) y1 = a[i + 1];
      }
    }
    if (!isFinite(x0)) return [0, 1, 0, 1];
    const px = (x1 - x0) * 0.04 || 1, py = (y1 - y0) * 0.06 || 1;
    return [x0 - px, x1 + px, y0 - py, y1 + py];
  }

  _range() {
    let r = this.view || (this.opts.home && this.opts.home()) || this._data();
    const w = this.width - this.m.l - this.m.r, h = this.height - this.m.t - this.m.b;
    if (this.opts.equal) {
      // Widen the shorter span so that x and y have one scale.
      let [x0, x1, y0, y1] = r;
      const s = Math.max((x1 - x0) / w, (y1 - y0) / h);
      const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
      r = [cx - s * w / 2, cx + s * w / 2, cy - s * h / 2, cy + s * h / 2];
    }
    return r;
  }

  render() {
    if (!this.size) { const box = this.svg.getBoundingClientRect(); this.size = [box.width, box.height]; }
    if (!this.size[0]) return;
    [this.width, this.height] = this.size;
    this.m = {l: 58, r: 12, t: 8, b: 38};
    const [x0, x1, y0, y1] = this.range = this._range();
    const W = this.width - this.m.l - this.m.r, H = this.height - this.m.t - this.m.b;
    const X = x => this.m.l + (x - x0) / (x1 - x0) * W;
    const Y = y => this.m.t + (y1 - y) / (y1 - y0) * H;
    this.toData = (px, py) => [x0 + (px - this.m.l) / W * (x1 - x0), y1 - (py - this.m.t) / H * (y1 - y0)];
    const svg = this.svg;
    const axesKey = [this.width, this.height, x0, x1, y0, y1].join(" ");
    if (axesKey !== this.axesKey) {
      this.axesKey = axesKey;
      svg.setAttribute("viewBox", `0 0 ${this.width} ${this.height}`);
      svg.replaceChildren();
      const clipId = "clip" + Math.random().toString(36).slice(2);
      const defs = svgEl("defs", {}, svg);
      svgEl("rect", {x: this.m.l, y: this.m.t, width: W, height: H}, svgEl("clipPath", {id: clipId}, defs));
      const axes = svgEl("g", {class: "axes"}, svg);
      const xt = niceTicks(x0, x1, Math.max(3, W / 80)), yt = niceTicks(y0, y1, Math.max(3, H / 45));
      for (const v of xt) {
        svgEl("line", {x1: X(v), x2: X(v), y1: this.m.t, y2: this.m.t + H, class: "grid"}, axes);
        svgEl("text", {x: X(v), y: this.m.t + H + 14, "text-anchor": "middle"}, axes).textContent = fmtTick(v, xt);
      }
      for (const v of yt) {
        svgEl("line", {x1: this.m.l, x2: this.m.l + W, y1: Y(v), y2: Y(v), class: "grid"}, axes);
        svgEl("text", {x: this.m.l - 5, y: Y(v) + 4, "text-anchor": "end"}, axes).textContent = fmtTick(v, yt);
      }
      svgEl("rect", {x: this.m.l, y: this.m.t, width: W, height: H, class: "frame"}, axes);
      svgEl("text", {x: this.m.l + W / 2, y: this.height - 6, "text-anchor": "middle", class: "label"}, axes)
        .textContent = this.opts.xLabel;
      svgEl("text", {x: 12, y: this.m.t + H / 2, "text-anchor": "middle", class: "label",
                     transform: `rotate(-90 12 ${this.m.t + H / 2})`}, axes).textContent = this.opts.yLabel;
      this.plot = svgEl("g", {"clip-path": `url(#${clipId})`}, svg);
    }
    const plot = this.plot;
    plot.replaceChildren();
    const ex = this.extras;
    for (const [a, b, color] of ex.bands || [])
      svgEl("rect", {x: X(a), y: this.m.t, width: Math.max(1, X(b) - X(a)), height: H, fill: color, class: "band"}, plot);
    // The reference lines' labels go on top of the curves (drawn last), on a white halo (style.css).
    const labels = [];
    for (const [y, color, dash, label] of ex.hlines || []) {
      svgEl("line", {x1: this.m.l, x2: this.m.l + W, y1: Y(y), y2: Y(y), stroke: color, "stroke-dasharray": dash || "", class: "ref"}, plot);
      if (label) labels.push([{x: this.m.l + W - 4, y: Y(y) - 3, "text-anchor": "end", class: "reflabel", fill: color}, label]);
    }
    for (const [x, color, dash, label] of ex.vlines || []) {
      svgEl("line", {x1: X(x), x2: X(x), y1: this.m.t, y2: this.m.t + H, stroke: color, "stroke-dasharray": dash || "", class: "ref"}, plot);
      // Right of the line, or left of it in the plot's last third (where the label would run out).
      const right = X(x) < this.m.l + 0.67 * W;
      if (label) labels.push([{x: X(x) + (right ? 3 : -3), y: this.m.t + 11, "text-anchor": right ? "start" : "end",
                               class: "reflabel", fill: color}, label]);
    }
    // Consecutive layers drawn alike (the CS space's parts, the swept positions) share one path.
    const legend = [];
    let path = null, style = null;
    for (const l of this.layers) {
      const a = l.xy, look = [l.color, l.width || 1.5, l.dash || "", l.opacity ?? 1, l.name || ""].join("|");
      let d = "", pen = false;
      for (let i = 0; i < a.length; i += 2) {
        if (a[i + 1] === null) { pen = false; continue; }
        // A tenth of a pixel (Math.round: several times cheaper than toFixed on thousands of points).
        d += (pen ? "L" : "M") + Math.round(X(a[i]) * 10) / 10 + " " + Math.round(Y(a[i + 1]) * 10) / 10;
        pen = true;
      }
      if (look === style) path.d += d;
      else {
        if (path) path.flush();
        style = look;
        path = {d, flush() { svgEl("path", {d: this.d, fill: "none", stroke: l.color, "stroke-width": l.width || 1.5,
                                             "stroke-dasharray": l.dash || "", opacity: l.opacity ?? 1,
                                             "stroke-linejoin": "round", "data-name": l.name || ""}, plot); }};
      }
      if (l.name && !legend.some(e => e[0] === l.name)) legend.push([l.name, l.color, l.dash]);
    }
    if (path) path.flush();
    for (const [attrs, label] of labels) svgEl("text", attrs, plot).textContent = label;
    const legendKey = JSON.stringify(legend);
    if (legendKey === this.legendKey) return;
    this.legendKey = legendKey;
    this.legend.replaceChildren(...legend.map(([name, color, dash]) => {
      const s = document.createElement("span");
      s.innerHTML = `<svg width="22" height="8"><line x1="0" x2="22" y1="4" y2="4" stroke="${color}" stroke-width="2.5" stroke-dasharray="${dash || ""}"/></svg>`;
      s.append(name);
      return s;
    }));
  }

  _interact() {
    const svg = this.svg;
    const at = ev => { const b = svg.getBoundingClientRect(); return this.toData(ev.clientX - b.left, ev.clientY - b.top); };
    svg.addEventListener("wheel", ev => {
      ev.preventDefault();
      const [px, py] = at(ev), f = Math.exp(ev.deltaY * 0.0015);
      const [x0, x1, y0, y1] = this.range;
      // Between a millionth and a hundred times the home view: beyond, the ticks could not tell their
      // values apart, or the data would shrink to a dot.
      const home = (this.opts.home && this.opts.home()) || this._data();
      const span = Math.max(x1 - x0, y1 - y0) * f, homeSpan = Math.max(home[1] - home[0], home[3] - home[2]);
      if (span < 1e-6 * homeSpan || span > 100 * homeSpan) return;
      this.view = [px + (x0 - px) * f, px + (x1 - px) * f, py + (y0 - py) * f, py + (y1 - py) * f];
      this.render();
    }, {passive: false});
    let drag = null;
    svg.addEventListener("pointerdown", ev => {
      drag = {cx: ev.clientX, cy: ev.clientY, r: this.range};
      svg.setPointerCapture(ev.pointerId);
    });
    svg.addEventListener("pointermove", ev => {
      if (!drag) return;
      const [x0, x1, y0, y1] = drag.r;
      const W = this.width - this.m.l - this.m.r, H = this.height - this.m.t - this.m.b;
      const dx = (ev.clientX - drag.cx) / W * (x1 - x0), dy = (ev.clientY - drag.cy) / H * (y1 - y0);
      this.view = [x0 - dx, x1 - dx, y0 + dy, y1 + dy];
      this.render();
    });
    svg.addEventListener("pointerup", () => { drag = null; });
    svg.addEventListener("dblclick", () => { this.view = null; this.render(); });
  }
}

window.Chart = Chart;
