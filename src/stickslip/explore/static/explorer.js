// stickslip explorer: draws the panels of the embedded payload with Plotly (no network).
// The page holds three embedded parts: plotly.js (gzip, base64), the panels (JSON, SI values)
// and a binary blob (gzip, base64) with the runs' series (16-bit levels, delta-encoded).
"use strict";

const REGIMES = ["steady", "stick-slip", "oscillating", "stuck", "unknown"];
const REGIME_COLORS = {"steady": "#b8e0a8", "stick-slip": "#f4a582", "oscillating": "#fde28b",
                       "stuck": "#7f7f7f", "unknown": "#ffffff"};
const BRANCH_COLORS = {"rest": "#222222", "up": "#1f77b4", "down": "#d62728"};
const LEVELS = 65535;
const state = {units: "metric", panels: [], linking: false, buf: null, live: null};
// the drawing of further result kinds (explorer_kinds.js): controls and CSV by kind
const EXTRA_CONTROLS = {}, CSV = {};

async function gunzip(b64) {
  const bin = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const stream = new Blob([bin]).stream().pipeThrough(new DecompressionStream("gzip"));
  return await new Response(stream).arrayBuffer();
}

function f64(spec) { return new Float64Array(state.buf, spec.f64, spec.n); }
function f32(spec) { return Array.from(new Float32Array(state.buf, spec.f32, spec.n), (v) => (isNaN(v) ? null : v)); }

// row k of a 16-bit series (see blob.py): v = lo + q (hi - lo) / 65535, q a running sum mod 2^16
function q16row(spec, k) {
  const d = new Uint16Array(state.buf, spec.q16 + 2 * k * spec.cols, spec.cols);
  const lo = f64(spec.lo)[k], hi = f64(spec.hi)[k], step = hi > lo ? (hi - lo) / LEVELS : 0;
  const out = new Array(spec.cols);
  let q = 0;
  for (let i = 0; i < spec.cols; i++) { q = (q + d[i]) & 0xffff; out[i] = lo + q * step; }
  return out;
}

function U(p, dim) {
  const t = p.units[dim];
  return t ? (t[state.units] || t.SI) : ["", 1];
}
function label(name, u) { return u[0] ? `${name} (${u[0]})` : name; }
function fmt(v, f) {
  if (v === null || v === undefined || !isFinite(v)) return "–";
  const x = v * (f === undefined ? 1 : f);
  return Math.abs(x) < 1e-9 ? "0" : String(Number(x.toPrecision(4)));
}
function scale(a, f) { return a.map((v) => (v === null ? null : v * f)); }
function message(text, isError) {
  const m = document.getElementById("message");
  m.textContent = text || "";
  m.className = isError ? "error" : "";
}

// ------------------------------------------------------------------ runs
function storedRun(p, k) {
  const s = p.runs.series, run = {};
  for (const name in s) run[name] = q16row(s[name], k);
  return run;
}

function findStored(p, idx, branch) {
  const r = p.runs;
  if (!r) return null;
  let best = -1, bestD = Infinity;
  for (let k = 0; k < r.index.length; k++) {
    if (r.branch[k] !== branch) continue;
    let d = 0;
    for (let a = 0; a < idx.length; a++) d += (r.index[k][a] - idx[a]) ** 2;
    if (d < bestD) { bestD = d; best = k; }
  }
  return best < 0 ? null : {k: best, exact: bestD === 0};
}

function pointText(p, idx) {
  const ax = [p.x, p.y].slice(0, idx.length);
  return ax.map((a, i) => { const u = U(p, a.dim); return `${a.name} ${fmt(a.values[idx[i]], u[1])} ${u[0]}`; }).join(", ");
}

// the clicked point's ring: the last trace of a map or diagram, restyled (not the whole figure redrawn)
function markSelection(p) {
  const t = p.kind === "map" ? mapTraces(p) : bifTraces(p), last = t[t.length - 1];
  Plotly.restyle(p.plot, {x: [last.x], y: [last.y]}, [p.plot.data.length - 1]);
}

async function showPoint(p, idx, branch, clickedAt) {
  p.sel = {idx: idx, branch: branch};
  p.clickedAt = clickedAt || performance.now();
  if (state.live) { await liveRun(p, idx, branch); markSelection(p); return; }
  const hit = findStored(p, idx, branch);
  if (!hit) { message(`no run stored in ${p.name} (compute it with --store-runs N, or explore --serve)`, true); return; }
  const r = p.runs, k = hit.k;
  const at = pointText(p, r.index[k]);
  const note = hit.exact ? "" : ` (nearest stored run to the clicked ${pointText(p, idx)})`;
  p.run = {data: storedRun(p, k), title: `${at}, ${r.branch[k]}: ${r.regime[k]}${note}`, source: "stored", k: k};
  message("");
  drawRun(p);
  p.run.shownAt = performance.now();
  markSelection(p);
}

async function liveRun(p, idx, branch) {
  const changes = {};
  const ax = [p.x, p.y].slice(0, idx.length);
  ax.forEach((a, i) => { changes[a.key] = String(a.values[idx[i]]); });
  await requestRun(p, changes, branch, pointText(p, idx), p.clickedAt);
}

// one live run: the server's answer (its own engine and handling times in it), then the drawing;
// the times are kept in p.run.timing and shown, and "stickslip:run-shown" is dispatched once drawn
async function requestRun(p, changes, branch, what, clickedAt) {
  const t0 = performance.now();
  message(`running ${what} …`);
  let res;
  try {
    res = await fetch("/api/run", {method: "POST", headers: {"Content-Type": "application/json"},
                                   body: JSON.stringify({panel: p.name, changes: changes, branch: branch})});
  } catch (e) { message(`the server does not answer (${e})`, true); return; }
  const body = await res.json();
  if (!res.ok) { message(body.error || `error ${res.status}`, true); return; }
  const t1 = performance.now();
  p.run = {data: body.series, title: `${what}${branch ? ", " + branch : ""}: ${body.regime} (live run, engine ${fmt(body.elapsed * 1e3)} ms)`,
           source: "live"};
  drawRun(p);
  const t2 = performance.now(), start = clickedAt || t0;
  p.run.shownAt = t2;
  p.run.timing = {total: t2 - start, handler: t0 - start, answer: t1 - t0, server: body.server * 1e3, engine: body.elapsed * 1e3,
                  transfer: t1 - t0 - body.server * 1e3, draw: t2 - t1};
  const T = p.run.timing, ms = (v) => `${Math.round(v)} ms`;
  message(`ran ${what} in ${ms(T.total)}: engine ${ms(T.engine)}, server ${ms(T.server)} in all, ` +
          `answer received ${ms(T.answer)} after the request, drawing ${ms(T.draw)}`);
  document.dispatchEvent(new CustomEvent("stickslip:run-shown", {detail: Object.assign({panel: p.name}, T)}));
}

function drawRun(p) {
  const run = p.run, box = p.el.querySelector(".run");
  if (!run) return;
  box.style.display = "";
  if (run.variant === "rgd") return drawRgdRun(p);
  if (run.source === "live" && p.runDrawn === state.units) return updateRun(p);
  const us = U(p, "angular_speed"), ut = U(p, "torque"), d = run.data;
  const tq = p.model === "test_rig" ? "motor torque" : "surface torque";
  const hov = (name, u) => `${name}: %{y:.4g} ${u[0]}<br>time: %{x:.4g} s<extra></extra>`;
  const ts = [
    {x: d.time, y: scale(d.bit_speed, us[1]), name: "bit speed", line: {width: 1.2, color: "#1f77b4"}, hovertemplate: hov("bit speed", us)},
    {x: d.time, y: scale(d.top_speed, us[1]), name: "top speed", line: {width: 1.2, color: "#ff7f0e"}, hovertemplate: hov("top speed", us)},
    {x: d.time, y: scale(d.bit_torque, ut[1]), name: "torque on bit", yaxis: "y2", line: {width: 1.2, color: "#2ca02c"},
     hovertemplate: hov("torque on bit", ut)},
    {x: d.time, y: scale(d.surface_torque, ut[1]), name: tq, yaxis: "y2", line: {width: 1.2, color: "#9467bd"}, hovertemplate: hov(tq, ut)},
    {x: d.twist, y: scale(d.bit_speed, us[1]), xaxis: "x2", yaxis: "y3", name: "bit speed vs twist", mode: "lines", showlegend: false,
     line: {width: 1.2, color: "#d62728"}, hovertemplate: `bit speed: %{y:.4g} ${us[0]}<br>twist: %{x:.4g} rad<extra></extra>`},
  ];
  box.querySelector(".run-title").textContent = run.title;
  // one figure (one redraw): the time series left, the phase portrait right
  const lay = {height: 420, margin: {l: 60, r: 10, t: 40, b: 50},
               xaxis: {title: {text: "time (s)"}, anchor: "y2", domain: [0, 0.56]},
               yaxis: {title: {text: label("speed", us)}, domain: [0.55, 1]},
               yaxis2: {title: {text: label("torque", ut)}, domain: [0, 0.45]},
               xaxis2: {title: {text: "twist φ2 − φ1 (rad)"}, anchor: "y3", domain: [0.66, 1]},
               yaxis3: {title: {text: label("bit speed", us)}, anchor: "x2", domain: [0, 1]},
               annotations: [{text: "phase portrait", xref: "x2 domain", yref: "paper", x: 0.5, y: 1.06, showarrow: false, font: {size: 12}}],
               legend: {orientation: "h", x: 0, y: 1.02, yanchor: "bottom", font: {size: 10}}};
  Plotly.react(box.querySelector(".ts"), ts, lay, {displaylogo: false, responsive: true});
  p.runDrawn = state.units;
  if (p.depth_time && run.source === undefined) drawDepthTime(p);
}

// a live run into the figure already made: new data and title only (one update)
function updateRun(p) {
  const d = p.run.data, box = p.el.querySelector(".run"), us = U(p, "angular_speed"), ut = U(p, "torque");
  Plotly.update(box.querySelector(".ts"), {x: [d.time, d.time, d.time, d.time, d.twist],
    y: [scale(d.bit_speed, us[1]), scale(d.top_speed, us[1]), scale(d.bit_torque, ut[1]), scale(d.surface_torque, ut[1]),
        scale(d.bit_speed, us[1])]},
    {"xaxis.autorange": true, "yaxis.autorange": true, "yaxis2.autorange": true, "xaxis2.autorange": true, "yaxis3.autorange": true},
    [0, 1, 2, 3, 4]);
  box.querySelector(".run-title").textContent = p.run.title;
}

// ------------------------------------------------------------------ maps
function cellPolys(p, mask, ux, uy) {
  const xe = p.x.edges, ye = p.y.edges, xs = [], ys = [];
  mask.forEach((row, j) => row.forEach((on, i) => {
    if (!on) return;
    const x0 = xe[i] * ux, x1 = xe[i + 1] * ux, y0 = ye[j] * uy, y1 = ye[j + 1] * uy;
    xs.push(x0, x1, x1, x0, x0, null); ys.push(y0, y0, y1, y1, y0, null);
  }));
  return [xs, ys];
}

function mapTraces(p) {
  const ux = U(p, p.x.dim), uy = U(p, p.y.dim), us = U(p, "angular_speed");
  const x = scale(p.x.values, ux[1]), y = scale(p.y.values, uy[1]), c = p.cells[p.branch];
  const cd = c.regime.map((row, j) => row.map((r, i) => [r, fmt(c.severity[j][i]), fmt(c.bit_speed_max[j][i], us[1]),
    fmt(c.bit_speed_min[j][i], us[1]), fmt(c.bit_speed_mean[j][i], us[1]), fmt(c.period[j][i]),
    fmt(c.stick_fraction[j][i], 100), c.status[j][i], fmt(x[i]), fmt(y[j])]));
  const hover = `${p.x.name}: %{customdata[8]} ${ux[0]}<br>${p.y.name}: %{customdata[9]} ${uy[0]}<br>regime: %{customdata[0]}` +
    `<br>severity: %{customdata[1]}<br>bit speed max / min / mean: %{customdata[2]} / %{customdata[3]} / %{customdata[4]} ${us[0]}` +
    `<br>period: %{customdata[5]} s, stuck %{customdata[6]} %<br>status: %{customdata[7]}<extra>${p.branch}</extra>`;
  const traces = [];
  if (p.colour === "severity") {
    const z = c.severity.map((row, j) => row.map((v, i) => (["stick-slip", "oscillating"].includes(c.regime[j][i]) ? v : null)));
    traces.push({type: "heatmap", x: x, y: y, z: z, customdata: cd, hovertemplate: hover, colorscale: "YlOrRd", reversescale: true,
                 colorbar: {title: {text: "severity"}, len: 0.8}, hoverongaps: true, name: "severity"});
  } else {
    const n = REGIMES.length, cs = [];
    REGIMES.forEach((r, k) => { cs.push([k / n, REGIME_COLORS[r]], [(k + 1) / n, REGIME_COLORS[r]]); });
    const z = c.regime.map((row) => row.map((r) => (REGIMES.includes(r) ? REGIMES.indexOf(r) : n - 1)));
    traces.push({type: "heatmap", x: x, y: y, z: z, zmin: -0.5, zmax: n - 0.5, colorscale: cs, showscale: false,
                 customdata: cd, hovertemplate: hover, name: "regime"});
    const seen = new Set(c.regime.flat());
    REGIMES.filter((r) => seen.has(r)).forEach((r) => traces.push({x: [null], y: [null], mode: "markers", name: r,
      marker: {symbol: "square", size: 12, color: REGIME_COLORS[r], line: {width: 1, color: "#888"}}, hoverinfo: "skip"}));
  }
  if (p.bistable && p.bistable.flat().some(Boolean)) {
    const [bx, by] = cellPolys(p, p.bistable, ux[1], uy[1]);
    traces.push({x: bx, y: by, mode: "lines", fill: "toself", fillcolor: "rgba(0,0,0,0)", line: {width: 0},
                 fillpattern: {shape: "/", fgcolor: "#222", bgcolor: "rgba(0,0,0,0)", size: 8, solidity: 0.15},
                 name: "bistable (up ≠ down)", hoverinfo: "skip"});
  }
  const nx = [], ny = [];
  c.status.forEach((row, j) => row.forEach((s, i) => { if (s !== "converged") { nx.push(x[i]); ny.push(y[j]); } }));
  if (nx.length) traces.push({x: nx, y: ny, mode: "markers", name: "not converged / failed", hoverinfo: "skip",
                              marker: {symbol: "x-thin", size: 7, line: {width: 1.5, color: "#333"}}});
  (p.overlays || []).forEach((o, k) => traces.push({x: scale(o.x, ux[1]), y: scale(o.y, uy[1]), mode: "lines+markers", name: o.name,
    line: {width: 2.5, color: ["#2ca02c", "#d62728", "#9467bd", "#8c564b"][k % 4]}, marker: {size: 4}, hoverinfo: "x+y+name"}));
  traces.push({x: p.sel ? [x[p.sel.idx[0]]] : [], y: p.sel ? [y[p.sel.idx[1]]] : [], mode: "markers", name: "clicked",
               hoverinfo: "skip", showlegend: false, marker: {symbol: "circle-open", size: 14, line: {width: 2.5, color: "#000"}}});
  return traces;
}

function mapLayout(p) {
  const ux = U(p, p.x.dim), uy = U(p, p.y.dim);
  const what = p.branches.length > 1 ? ` (colours: ${p.branch} sweep)` : "";
  return {title: {text: `${p.name}${what}`, font: {size: 14}, x: 0.01, xanchor: "left"}, height: 460, uirevision: p.name,
          margin: {l: 60, r: 10, t: 40, b: 50}, legend: {orientation: "h", y: -0.18, font: {size: 10}},
          xaxis: {title: {text: label(p.x.name, ux)}, range: rangeOf(p, "x", p.x.edges, ux[1])},
          yaxis: {title: {text: label(p.y.name, uy)}, range: rangeOf(p, "y", p.y.edges, uy[1])}};
}

function rangeOf(p, axis, edges, f) {
  const r = p.view && p.view[axis];
  if (r) return [r[0] * f, r[1] * f];
  if (!edges) return undefined;
  return [edges[0] * f, edges[edges.length - 1] * f];
}

// ------------------------------------------------------------------ bifurcation diagrams
function bifTraces(p) {
  const ux = U(p, p.x.dim), us = U(p, "angular_speed"), x = scale(p.x.values, ux[1]), t = [];
  p.branches.forEach((br) => {
    const c = p.cells[br], size = br === "down" ? 6 : 9;
    ["bit_speed_max", "bit_speed_min"].forEach((v, n) => {
      const ok = c.status.map((s) => s === "converged");
      for (const good of [true, false]) {
        const ix = x.map((_, i) => i).filter((i) => ok[i] === good);
        if (!ix.length) continue;
        t.push({x: ix.map((i) => x[i]), y: ix.map((i) => (c[v][i] === null ? null : c[v][i] * us[1])), mode: "markers",
                name: good ? `${br}: ${v === "bit_speed_max" ? "max" : "min"}` : `${br}: not converged / failed`,
                legendgroup: br + good, showlegend: n === 0 || !good,
                marker: {color: BRANCH_COLORS[br] || "#222", size: size, symbol: good ? "circle" : "x"},
                customdata: ix.map((i) => [i, br, c.regime[i], c.status[i], fmt(c.period[i]), fmt(x[i]),
                                           fmt(c[v][i], us[1])]),
                hovertemplate: `${p.x.name}: %{customdata[5]} ${ux[0]}<br>bit speed: %{customdata[6]} ${us[0]}<br>regime: %{customdata[2]}` +
                  `<br>period: %{customdata[4]} s<br>status: %{customdata[3]}<extra>${br}</extra>`});
      }
    });
  });
  const c = p.sel ? p.cells[p.sel.branch] : null, i = p.sel ? p.sel.idx[0] : 0;
  t.push({x: c ? [x[i], x[i]] : [], y: c ? [c.bit_speed_max[i] * us[1], c.bit_speed_min[i] * us[1]] : [], mode: "markers",
          name: "clicked", hoverinfo: "skip", showlegend: false,
          marker: {symbol: "circle-open", size: 16, line: {width: 2.5, color: "#000"}}});
  return t;
}

function bifLayout(p) {
  const ux = U(p, p.x.dim), us = U(p, "angular_speed"), shapes = [];
  if (p.bistable) p.bistable.forEach((on, i) => {
    if (on) shapes.push({type: "rect", xref: "x", yref: "paper", x0: p.x.edges[i] * ux[1], x1: p.x.edges[i + 1] * ux[1],
                         y0: 0, y1: 1, fillcolor: "rgba(120,120,120,0.18)", line: {width: 0}, layer: "below"});
  });
  return {title: {text: p.name, font: {size: 14}, x: 0.01, xanchor: "left"}, height: 440, uirevision: p.name, shapes: shapes,
          margin: {l: 60, r: 10, t: 40, b: 50}, legend: {orientation: "h", y: -0.2, font: {size: 10}},
          xaxis: {title: {text: label(p.x.name, ux)}, range: rangeOf(p, "x", p.x.edges, ux[1])},
          yaxis: {title: {text: label("bit speed after transients", us)}}};
}

// ------------------------------------------------------------------ continuation diagrams
function contTraces(p) {
  const ux = U(p, p.x.dim), us = U(p, "angular_speed"), q = p.points, t = [];
  const branches = [...new Set(q.branch)], shown = new Set();
  branches.forEach((b) => {
    const on = q.branch.map((v) => v === b), kind = q.kind[q.branch.indexOf(b)];
    const color = kind === "periodic" ? "#1f77b4" : "#222";
    for (const stable of [true, false]) for (const v of ["bit_speed_max", "bit_speed_min"]) {
      if (kind !== "periodic" && v === "bit_speed_min") continue;
      const y = q[v].map((w, i) => (on[i] && q.stable[i] === stable && w !== null ? w * us[1] : null));
      if (!y.some((w) => w !== null)) continue;
      t.push({x: scale(q.value, ux[1]), y: y, mode: "lines", connectgaps: false, legendgroup: `${kind}${stable}`,
              name: `${kind}, ${stable ? "stable" : "unstable"}`, showlegend: !shown.has(`${kind}${stable}`) && !!shown.add(`${kind}${stable}`),
              line: {color: color, width: stable ? 2.2 : 1.4, dash: stable ? "solid" : "dash"},
              hovertemplate: `${p.x.name}: %{x:.4g} ${ux[0]}<br>bit speed: %{y:.4g} ${us[0]}<extra>branch ${b}</extra>`});
    }
  });
  const sym = {hopf: "diamond", fold: "triangle-up", grazing: "star", "period doubling": "square"};
  const kinds = [...new Set(p.special.map((s) => s.kind))];
  kinds.forEach((k) => {
    const s = p.special.filter((v) => v.kind === k);
    t.push({x: s.map((v) => v.value * ux[1]), y: s.map((v) => (v.bit_speed_max === null ? null : v.bit_speed_max * us[1])),
            mode: "markers+text", text: s.map(() => k), textposition: "top center", name: k,
            marker: {size: 11, symbol: sym[k] || "circle", color: "#d62728", line: {width: 1, color: "#000"}},
            hovertemplate: `${k} at %{x:.5g} ${ux[0]}<extra></extra>`});
  });
  return t;
}

function contLayout(p) {
  const ux = U(p, p.x.dim), us = U(p, "angular_speed");
  return {title: {text: p.name, font: {size: 14}, x: 0.01, xanchor: "left"}, height: 440, uirevision: p.name, margin: {l: 60, r: 10, t: 40, b: 50},
          legend: {orientation: "h", y: -0.2, font: {size: 10}}, xaxis: {title: {text: label(p.x.name, ux)}},
          yaxis: {title: {text: label("bit speed (max, min over the orbit)", us)}}};
}

// ------------------------------------------------------------------ sensitivity
// the unit of the output (Morris' μ*, σ, μ carry it; Sobol' indices are fractions of the variance)
function sensUnit(p) { return p.output_units === "rad/s" ? U(p, "angular_speed") : [p.output_units === "1" ? "" : p.output_units, 1]; }
const DIMENSIONAL = ["mu_star", "sigma", "mu"];

function sensTraces(p) {
  const t = [], names = {S1: "first-order S1", ST: "total ST", mu_star: "μ*", sigma: "σ", mu: "μ"}, u = sensUnit(p);
  for (const k in p.indices) {
    const v = p.indices[k], dim = DIMENSIONAL.includes(k), g = dim ? u[1] : 1, unit = dim && u[0] ? " " + u[0] : "";
    t.push({type: "bar", x: p.params, y: scale(v.value, g), name: names[k] || k,
            error_y: v.conf ? {type: "data", array: scale(v.conf, g), visible: true} : undefined,
            customdata: v.value.map((x, j) => [fmt(x, g), v.conf ? fmt(v.conf[j], g) : ""]),
            hovertemplate: `%{x}: %{customdata[0]}${v.conf ? " ± %{customdata[1]}" : ""}${unit}<extra>${names[k] || k}</extra>`});
  }
  return t;
}

function sensLayout(p) {
  const u = sensUnit(p), dim = Object.keys(p.indices).some((k) => DIMENSIONAL.includes(k));
  return {title: {text: `${p.name}: ${p.method} indices of ${p.output}${u[0] ? " (" + u[0] + ")" : ""}`, font: {size: 14}, x: 0.01, xanchor: "left"},
          barmode: "group", height: 400, margin: {l: 60, r: 10, t: 40, b: 80}, yaxis: {title: {text: dim ? label("index", u) : "index"}},
          legend: {orientation: "h", y: -0.25}};
}

// ------------------------------------------------------------------ panels
function runPanel(p) {
  const d = {};
  for (const k in p.series) d[k] = q16row(p.series[k], 0);
  p.run = {data: d, title: `${p.name}: ${p.regime}${p.period ? ", period " + fmt(p.period) + " s" : ""} (${p.status})`, variant: p.variant};
}

const DRAW = {map: [mapTraces, mapLayout], bifurcation: [bifTraces, bifLayout], continuation: [contTraces, contLayout],
              sensitivity: [sensTraces, sensLayout]};

function draw(p) {
  if (p.kind === "run") return drawRun(p);
  const [traces, layout] = DRAW[p.kind];
  Plotly.react(p.plot, traces(p), layout(p), {displaylogo: false, responsive: true});
}

function link(p) {
  p.plot.on("plotly_relayout", (ev) => {
    if (state.linking) return;
    const ux = U(p, p.x.dim)[1], uy = p.y ? U(p, p.y.dim)[1] : 1;
    const view = Object.assign({}, p.view || {});
    if (ev["xaxis.range[0]"] !== undefined) view.x = [ev["xaxis.range[0]"] / ux, ev["xaxis.range[1]"] / ux];
    if (ev["yaxis.range[0]"] !== undefined && p.y) view.y = [ev["yaxis.range[0]"] / uy, ev["yaxis.range[1]"] / uy];
    if (ev["xaxis.autorange"]) { delete view.x; delete view.y; }
    const peers = state.panels.filter((q) => q.kind === p.kind && q.keys && q.keys.join() === p.keys.join());
    state.linking = true;
    peers.forEach((q) => { q.view = Object.assign({}, view); if (q !== p) draw(q); });
    state.linking = false;
  });
}

function controls(p) {
  const c = document.createElement("div");
  c.className = "controls";
  if (p.kind === "map") {
    c.append(select(["regime", "severity"], p.colour, (v) => { p.colour = v; draw(p); }, "colour"));
    if (p.branches.length > 1) c.append(select(p.branches, p.branch, (v) => { p.branch = v; draw(p); }, "branch"));
  } else if (p.kind === "bifurcation" && p.branches.length > 1) {
    c.append(select(p.branches, p.branch, (v) => { p.branch = v; }, "clicked branch"));
  }
  if (EXTRA_CONTROLS[p.kind]) EXTRA_CONTROLS[p.kind](p, c);
  c.append(button("CSV", () => download(`${p.name}.csv`, csv(p), "text/csv")));
  c.append(button("PNG", () => Plotly.downloadImage(p.kind === "run" ? p.el.querySelector(".ts") : p.plot,
                                                   {format: "png", filename: p.name, width: 1100, height: 600})));
  if (p.runs || state.live) c.append(span(state.live ? "click a point: it runs live" : `click a point: its stored run (${p.runs.index.length} stored)`));
  return c;
}

function select(options, value, onChange, name) {
  const s = document.createElement("select");
  s.className = name.replace(/ /g, "-");
  options.forEach((o) => { const e = document.createElement("option"); e.value = o; e.textContent = o; s.append(e); });
  s.value = value;
  s.onchange = () => onChange(s.value);
  const l = document.createElement("label");
  l.append(`${name} `, s);
  return l;
}
function button(text, onClick) { const b = document.createElement("button"); b.textContent = text; b.onclick = onClick; return b; }
function span(text) { const s = document.createElement("span"); s.className = "hint"; s.textContent = text; return s; }

function download(name, text, type) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], {type: type}));
  a.download = name;
  document.body.append(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 0);
}

function csvRows(header, rows) {
  const q = (v) => (typeof v === "string" && /[",\n]/.test(v) ? `"${v.replace(/"/g, '""')}"` : v === null ? "" : v);
  return [header.join(","), ...rows.map((r) => r.map(q).join(","))].join("\n") + "\n";
}

function csv(p) {
  if (CSV[p.kind]) return CSV[p.kind](p);
  const us = U(p, "angular_speed");
  if (p.kind === "map" || p.kind === "bifurcation") {
    const axes = p.kind === "map" ? [p.x, p.y] : [p.x], u = axes.map((a) => U(p, a.dim)), rows = [];
    const head = [...axes.map((a, i) => label(a.key, u[i])), "branch", "regime", "severity", label("bit_speed_max", us),
                  label("bit_speed_min", us), label("bit_speed_mean", us), "period (s)", "stick_fraction", "status"];
    p.branches.forEach((br) => {
      const c = p.cells[br];
      const get = (v, i, j) => (p.kind === "map" ? c[v][j][i] : c[v][i]);
      const ny = p.kind === "map" ? p.y.values.length : 1;
      for (let j = 0; j < ny; j++) for (let i = 0; i < p.x.values.length; i++) {
        const xs = p.kind === "map" ? [p.x.values[i] * u[0][1], p.y.values[j] * u[1][1]] : [p.x.values[i] * u[0][1]];
        rows.push([...xs, br, get("regime", i, j), get("severity", i, j), ...["bit_speed_max", "bit_speed_min", "bit_speed_mean"]
          .map((v) => (get(v, i, j) === null ? null : get(v, i, j) * us[1])), get("period", i, j), get("stick_fraction", i, j),
          get("status", i, j)]);
      }
    });
    return csvRows(head, rows);
  }
  if (p.kind === "continuation") {
    const ux = U(p, p.x.dim), q = p.points;
    return csvRows([label(p.x.key, ux), "branch", "kind", "stable", label("bit_speed_max", us), label("bit_speed_min", us), "period (s)"],
      q.value.map((v, i) => [v * ux[1], q.branch[i], q.kind[i], q.stable[i], q.bit_speed_max[i] === null ? null : q.bit_speed_max[i] * us[1],
                             q.bit_speed_min[i] === null ? null : q.bit_speed_min[i] * us[1], q.period[i]]));
  }
  if (p.kind === "sensitivity") {
    const ks = Object.keys(p.indices);
    return csvRows(["param", ...ks.flatMap((k) => [k, `${k}_conf`])],
      p.params.map((n, j) => [n, ...ks.flatMap((k) => [p.indices[k].value[j], p.indices[k].conf ? p.indices[k].conf[j] : null])]));
  }
  return runCsv(p);
}

// a run's series (those it has) in the shown units
const RUN_DIMS = {time: "time", bit_speed: "angular_speed", top_speed: "angular_speed", bit_torque: "torque",
                  surface_torque: "torque", twist: "angle", wob: "force", depth_of_cut: "depth_of_cut", lifted: "dimensionless",
                  stuck: "dimensionless"};
function runCsv(p) {
  const d = p.run.data, names = Object.keys(RUN_DIMS).filter((k) => d[k]), u = names.map((k) => U(p, RUN_DIMS[k]));
  return csvRows(names.map((k, j) => label(k, u[j])), d.time.map((_, i) => names.map((k, j) => (d[k][i] === null ? null : d[k][i] * u[j][1]))));
}

function build(p) {
  const el = document.createElement("section");
  el.className = `panel kind-${p.kind}`;
  el.dataset.name = p.name;
  p.el = el;
  p.branch = p.branches ? (p.branches.includes("up") ? "up" : p.branches[0]) : null;
  p.colour = "regime";
  el.append(controls(p));
  if (p.kind !== "run") { p.plot = document.createElement("div"); p.plot.className = "plot"; el.append(p.plot); }
  const run = document.createElement("div");
  run.className = "run";
  // a bit–rock run's four stacked series and its phase portrait side by side; else one figure of both
  run.innerHTML = '<div class="run-title"></div>' + (p.variant === "rgd" ? '<div class="ts"></div><div class="phase"></div>' : '<div class="ts wide"></div>') +
    (p.depth_time ? '<div class="depth"></div>' : "");
  if (p.kind !== "run") run.style.display = "none";
  el.append(run);
  return el;
}

function wire(p) {
  if (p.kind === "run") { runPanel(p); return drawRun(p); }
  draw(p);
  if (state.live) {  // live: the run's figure drawn now (the server's warm-up run), so that a click only updates it
    const w = state.live.warm;
    p.run = {data: w ? w.series : {time: [], bit_speed: [], top_speed: [], bit_torque: [], surface_torque: [], twist: []},
             title: w ? `the config's own point (the server's warm-up run): ${w.regime}; click a point to run it` : "click a point to run it"};
    drawRun(p);
    p.run = null;
  }
  if (p.x && p.keys) link(p);
  p.plot.on("plotly_click", (ev) => {
    const pt = ev.points[0], at = performance.now();
    if (p.kind === "map" && pt.data.type === "heatmap") showPoint(p, [pt.pointIndex[1], pt.pointIndex[0]], p.branch, at);
    if (p.kind === "bifurcation" && pt.customdata) showPoint(p, [pt.customdata[0]], pt.customdata[1], at);
  });
}

function redrawAll() {
  state.panels.forEach((p) => { if (p.kind !== "run") draw(p); if (p.run) drawRun(p); });
  const f = document.getElementById("live-form");
  if (f) f.dispatchEvent(new Event("unitschange"));
}

async function main() {
  const plotly = await gunzip(document.getElementById("plotly-gz").textContent.trim());
  const s = document.createElement("script");
  s.textContent = new TextDecoder().decode(plotly);
  document.head.append(s);
  const data = JSON.parse(document.getElementById("explorer-data").textContent);
  const blob = document.getElementById("explorer-blob").textContent.trim();
  state.buf = blob ? await gunzip(blob) : new ArrayBuffer(0);
  state.live = data.live || null;
  state.units = data.default_units;
  state.panels = data.panels;
  const units = document.getElementById("units");
  for (const k in data.systems) { const o = document.createElement("option"); o.value = k; o.textContent = data.systems[k]; units.append(o); }
  units.value = state.units;
  units.onchange = () => { state.units = units.value; redrawAll(); };
  const main = document.getElementById("panels");
  main.style.setProperty("--columns", String(Math.max(1, Math.min(3, data.columns || state.panels.length))));
  state.panels.forEach((p) => main.append(build(p)));
  state.panels.forEach(wire);
  if (state.live && state.live.form) liveForm(state.live.form);
  window.stickslipExplorer = state;
  document.body.dataset.ready = "1";
}

// ------------------------------------------------------------------ live mode: the form
function liveForm(fields) {
  const f = document.getElementById("live-form");
  f.style.display = "";
  f.innerHTML = "";
  fields.forEach((fd) => {
    const l = document.createElement("label");
    const i = document.createElement("input");
    i.name = fd.key;
    i.value = fd.value;
    i.size = 12;
    l.append(`${fd.key} `, i);
    f.append(l);
  });
  const b = button("run", (e) => { e.preventDefault(); submit(); });
  b.type = "submit";
  f.append(b);
  f.onsubmit = (e) => { e.preventDefault(); submit(); };
  function submit() {
    const changes = {};
    f.querySelectorAll("input").forEach((i) => { changes[i.name] = i.value; });
    let p = state.panels.find((q) => q.kind === "run");
    if (!p) p = state.panels[0];
    requestRun(p, changes, null, Object.entries(changes).map(([k, v]) => `${k} = ${v}`).join(", "));
  }
}


