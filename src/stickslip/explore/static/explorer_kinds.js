// stickslip explorer: the further result kinds (after explorer.js, in the same script).
// Torque and drag (profiles against depth, plan and section), a log analysis (tracks against depth
// or time, stick-slip shaded), a bit–rock (rgd) run (WOB, torque, depth of cut; lifted and stuck
// shaded) and a wave run's depth–time picture of the speed along the string.
"use strict";

const OP_COLORS = {rotating: "#1f77b4", pick_up: "#d62728", slack_off: "#2ca02c", rotating_on_bottom: "#ff7f0e", break_off: "#9467bd"};
const LOG_REGIME_COLORS = {"n/a": "#d9d9d9", steady: "#2ca02c", oscillating: "#ff7f0e", "stick-slip": "#d62728"};

function panelTitle(text) { return {text: text, font: {size: 14}, x: 0.01, xanchor: "left"}; }
// the runs of true values of a mask: [[first, last], ...]
function runsOf(mask) {
  const out = [];
  let a = -1;
  mask.forEach((on, i) => { if (on && a < 0) a = i; if (!on && a >= 0) { out.push([a, i - 1]); a = -1; } });
  if (a >= 0) out.push([a, mask.length - 1]);
  return out;
}

// ------------------------------------------------------------------ torque and drag
const TD_PROFILES = [["tension", "tension", "force"], ["normal_force", "normal force", "force_per_length"], ["torque", "torque", "torque"]];

function tdTraces(p) {
  const ul = U(p, "length"), depth = scale(Array.from(f64(p.depth)), ul[1]), t = [];
  TD_PROFILES.forEach(([v, name, dim], a) => {
    const u = U(p, dim);
    p.operations.forEach((op, i) => t.push({x: scale(Array.from(f64(p.profiles[v][i])), u[1]), y: depth, mode: "lines",
      xaxis: a ? `x${a + 1}` : "x", yaxis: "y", name: op.replace(/_/g, " "), legendgroup: op, showlegend: a === 0,
      line: {width: 1.6, color: OP_COLORS[op] || "#444"},
      hovertemplate: `${op.replace(/_/g, " ")}: ${name} %{x:.4g} ${u[0]}<br>measured depth: %{y:.5g} ${ul[0]}<extra></extra>`}));
  });
  const n = Array.from(f64(p.path.north)), e = Array.from(f64(p.path.east));
  t.push({x: scale(e, ul[1]), y: scale(n, ul[1]), xaxis: "x4", yaxis: "y2", mode: "lines", name: "plan", showlegend: false,
          line: {color: "#000", width: 1.5}, hovertemplate: `east: %{x:.5g} ${ul[0]}<br>north: %{y:.5g} ${ul[0]}<extra>plan</extra>`});
  t.push({x: scale(Array.from(f64(p.path.departure)), ul[1]), y: scale(Array.from(f64(p.path.tvd)), ul[1]), xaxis: "x5", yaxis: "y3",
          mode: "lines", name: "section", showlegend: false, line: {color: "#000", width: 1.5},
          hovertemplate: `departure: %{x:.5g} ${ul[0]}<br>TVD: %{y:.5g} ${ul[0]}<extra>section</extra>`});
  return t;
}

function tdLayout(p) {
  const ul = U(p, "length"), uf = U(p, "force"), um = U(p, "torque");
  const dom = [[0, 0.17], [0.2, 0.37], [0.4, 0.57], [0.63, 0.8], [0.85, 1]], lay = {};
  TD_PROFILES.forEach(([, name, dim], a) => {
    lay[a ? `xaxis${a + 1}` : "xaxis"] = {domain: dom[a], anchor: "y", title: {text: label(name, U(p, dim))}, zeroline: a === 0};
  });
  lay.xaxis4 = {domain: dom[3], anchor: "y2", title: {text: label("east", ul)}};
  lay.xaxis5 = {domain: dom[4], anchor: "y3", title: {text: label("horizontal departure", ul)}};
  lay.yaxis = {title: {text: label("measured depth", ul)}, autorange: "reversed"};
  lay.yaxis2 = {anchor: "x4", title: {text: label("north", ul)}, scaleanchor: "x4"};
  lay.yaxis3 = {anchor: "x5", title: {text: label("TVD", ul)}, autorange: "reversed", scaleanchor: "x5"};
  const s = p.summary, sum = p.operations.map((op, i) => `${op.replace(/_/g, " ")}: hook load ${fmt(s.hookload[i], uf[1])} ${uf[0]}, ` +
    `surface torque ${fmt(s.surface_torque[i], um[1])} ${um[0]}`);
  const shapes = p.casing_shoe > 0 ? [{type: "line", xref: "paper", x0: 0, x1: 0.57, yref: "y", y0: p.casing_shoe * ul[1],
                                       y1: p.casing_shoe * ul[1], line: {dash: "dot", color: "#888", width: 1}}] : [];
  return Object.assign(lay, {title: panelTitle(`${p.name}: torque and drag (${p.subtitle})`), height: 580, shapes: shapes,
    margin: {l: 60, r: 10, t: 40, b: 180}, legend: {orientation: "h", y: -0.17, font: {size: 10}},
    annotations: [{text: sum.join("<br>"), xref: "paper", yref: "paper", x: 0, y: -0.27, xanchor: "left", yanchor: "top",
                   showarrow: false, font: {size: 10}, align: "left"}]});
}

CSV["torque and drag"] = (p) => {
  const ul = U(p, "length"), depth = Array.from(f64(p.depth)), head = [label("depth", ul)], cols = [];
  TD_PROFILES.forEach(([v, , dim]) => { const u = U(p, dim); p.operations.forEach((op, i) => {
    head.push(label(`${v} ${op}`, u)); cols.push(Array.from(f64(p.profiles[v][i]), (x) => x * u[1])); }); });
  return csvRows(head, depth.map((d, j) => [d * ul[1], ...cols.map((c) => c[j])]));
};

// ------------------------------------------------------------------ log analysis
const LOG_AXES = {rpm: ["RPM", "angular_speed"], torque: ["torque", "torque"], wob: ["WOB", "force"], severity: ["severity", "dimensionless"]};
const LOG_COLORS = ["#000", "#1f77b4", "#9467bd", "#d62728"];

// the samples drawn: on-bottom drilling against hole depth (all, if none), or every sample against time
function logAxis(p) {
  const act = f32(p.activity), depth = f32(p.depth), time = Array.from(f64(p.time));
  if (p.against === "time") return {y: time, ix: time.map((_, i) => i), unit: ["s", 1], name: "time"};
  let ix = act.map((a, i) => i).filter((i) => act[i] === 1);
  if (!ix.length) ix = depth.map((d, i) => i).filter((i) => depth[i] !== null);
  return {y: ix.map((i) => depth[i]), ix: ix, unit: U(p, "length"), name: "hole depth"};
}

function logTraces(p) {
  const ax = logAxis(p), y = scale(ax.y, ax.unit[1]), t = [], count = {};
  const names = Object.keys(LOG_AXES);
  p.tracks.forEach((tr) => {
    const a = names.indexOf(tr.track), u = U(p, tr.dim), v = f32(tr.values), k = (count[tr.track] = (count[tr.track] || 0) + 1) - 1;
    t.push({x: ax.ix.map((i) => (v[i] === null ? null : v[i] * u[1])), y: y, xaxis: a ? `x${a + 1}` : "x", yaxis: "y",
            mode: "lines", name: tr.label, line: {width: 1, color: LOG_COLORS[k % 4]},
            hovertemplate: `${tr.label}: %{x:.4g} ${u[0]}<br>${ax.name}: %{y:.5g} ${ax.unit[0]}<extra></extra>`});
  });
  return t;
}

function logLayout(p) {
  const ax = logAxis(p), lay = {}, names = Object.keys(LOG_AXES), w = 0.2, reg = f32(p.regime);
  names.forEach((n, a) => {
    const [text, dim] = LOG_AXES[n];
    lay[a ? `xaxis${a + 1}` : "xaxis"] = {domain: [a * (w + 0.02), a * (w + 0.02) + w], anchor: "y", title: {text: label(text, U(p, dim))}};
  });
  const f = ax.unit[1], order = ax.ix.map((_, j) => j).sort((a, b) => ax.y[a] - ax.y[b]);
  const stick = order.map((j) => reg[ax.ix[j]] === 3), shapes = [];
  runsOf(stick).forEach(([a, b]) => shapes.push({type: "rect", xref: "paper", x0: 0, x1: 4 * w + 0.06, yref: "y",
    y0: ax.y[order[a]] * f, y1: ax.y[order[b]] * f, fillcolor: "rgba(214,39,40,0.13)", line: {width: 0}, layer: "below"}));
  const ann = [];
  p.stands.forEach((s, i) => {
    const [y0, y1] = p.against === "time" ? [s.start, s.end] : [s.depth_top, s.depth_bottom];
    shapes.push({type: "rect", xref: "paper", x0: 0.9, x1: 1, yref: "y", y0: y0 * f, y1: y1 * f,
                 fillcolor: LOG_REGIME_COLORS[s.regime] || "#ccc", opacity: 0.6, line: {width: 0.5, color: "#555"}});
    ann.push({xref: "paper", x: 0.95, yref: "y", y: 0.5 * (y0 + y1) * f, showarrow: false, font: {size: 9},
              text: `stand ${i + 1}<br>${s.regime}${s.predicted ? "<br>model: " + s.predicted : ""}`});
  });
  return Object.assign(lay, {title: panelTitle(`${p.name}: ${p.source}, stick-slip windows shaded`), height: 560,
    yaxis: {title: {text: label(ax.name, ax.unit)}, autorange: "reversed"}, shapes: shapes, annotations: ann,
    margin: {l: 60, r: 10, t: 40, b: 90}, legend: {orientation: "h", y: -0.14, font: {size: 10}}});
}

EXTRA_CONTROLS["log analysis"] = (p, c) => {
  p.against = p.against || "depth";
  c.append(select(["depth", "time"], p.against, (v) => { p.against = v; draw(p); }, "against"));
};

CSV["log analysis"] = (p) => {
  const time = Array.from(f64(p.time)), depth = f32(p.depth), ul = U(p, "length"), us = p.tracks.map((tr) => U(p, tr.dim));
  const cols = p.tracks.map((tr) => f32(tr.values)), reg = f32(p.regime);
  return csvRows(["time (s)", label("hole_depth", ul), ...p.tracks.map((tr, j) => label(tr.var, us[j])), "regime"],
    time.map((t, i) => [t, depth[i] === null ? null : depth[i] * ul[1], ...cols.map((c, j) => (c[i] === null ? null : c[i] * us[j][1])),
                        reg[i] === null ? null : p.regime_names[reg[i]]]));
};

DRAW["torque and drag"] = [tdTraces, tdLayout];
DRAW["log analysis"] = [logTraces, logLayout];

// ------------------------------------------------------------------ a bit–rock (rgd) run
// series, hover name, axis label, dimension, colour
const RGD_AXES = [["wob", "weight on bit", "WOB", "force", "#1f77b4"], ["bit_torque", "torque on bit", "torque", "torque", "#2ca02c"],
                  ["depth_of_cut", "depth of cut per revolution", "depth of cut", "depth_of_cut", "#8c564b"],
                  ["bit_speed", "bit speed", "bit speed", "angular_speed", "#d62728"]];

function drawRgdRun(p) {
  const run = p.run, d = run.data, box = p.el.querySelector(".run"), n = RGD_AXES.length, lay = {}, ts = [];
  RGD_AXES.forEach(([v, name, short, dim, color], a) => {
    const u = U(p, dim), yk = a ? `yaxis${a + 1}` : "yaxis";
    ts.push({x: d.time, y: scale(d[v], u[1]), yaxis: a ? `y${a + 1}` : "y", name: name, line: {width: 1.1, color: color},
             hovertemplate: `${name}: %{y:.4g} ${u[0]}<br>time: %{x:.4g} s<extra></extra>`});
    lay[yk] = {domain: [(n - 1 - a) / n + 0.02, (n - a) / n - 0.02], title: {text: label(short, u), font: {size: 11}}};
  });
  const shapes = [];
  [["stuck", "rgba(120,120,120,0.28)"], ["lifted", "rgba(214,39,40,0.25)"]].forEach(([v, color]) => {
    if (!d[v]) return;
    runsOf(d[v].map((x) => x > 0.5)).forEach(([a, b]) => shapes.push({type: "rect", xref: "x", yref: "paper", x0: d.time[a],
      x1: d.time[Math.min(b + 1, d.time.length - 1)], y0: 0, y1: 1, fillcolor: color, line: {width: 0}, layer: "below"}));
  });
  box.querySelector(".run-title").textContent = `${run.title}; stuck (grey) and lifted (red, bit bounce) shaded`;
  Plotly.react(box.querySelector(".ts"), ts, Object.assign(lay, {height: 560, margin: {l: 70, r: 10, t: 30, b: 50}, shapes: shapes,
    xaxis: {title: {text: "time (s)"}, anchor: `y${n}`}, showlegend: false}), {displaylogo: false, responsive: true});
  const us = U(p, "angular_speed");
  Plotly.react(box.querySelector(".phase"), [{x: d.twist, y: scale(d.bit_speed, us[1]), mode: "lines", name: "bit speed vs twist",
    line: {width: 1.1, color: "#d62728"}, hovertemplate: `bit speed: %{y:.4g} ${us[0]}<br>twist: %{x:.4g} rad<extra></extra>`}],
    {title: {text: "phase portrait", font: {size: 12}}, height: 560, margin: {l: 60, r: 10, t: 40, b: 50},
     xaxis: {title: {text: "twist from the top X (rad)"}}, yaxis: {title: {text: label("bit speed", us)}}}, {displaylogo: false, responsive: true});
  p.runDrawn = state.units;
}

// ------------------------------------------------------------------ a wave run: speed along the string
function drawDepthTime(p) {
  const dt = p.depth_time, us = U(p, "angular_speed"), ul = U(p, "length");
  const z = dt.depth.map((_, j) => q16row(dt.speed, j).map((v) => v * us[1]));
  const time = Array.from(f64(dt.time)), depth = scale(dt.depth, ul[1]);
  const tr = [{type: "heatmap", x: time, y: depth, z: z, colorscale: "Viridis", colorbar: {title: {text: label("speed", us)}},
               hovertemplate: `time: %{x:.4g} s<br>measured depth: %{y:.5g} ${ul[0]}<br>speed: %{z:.4g} ${us[0]}<extra></extra>`}];
  const tw = dt.wave_time;
  if (tw) {
    const L = depth[depth.length - 1], t0 = time[0];
    tr.push({x: [0, 1, 2, 3, 4].map((q) => t0 + q * tw), y: [0, L, 0, L, 0], mode: "lines", name: `Σ L/c = ${fmt(tw)} s, down and back`,
             line: {dash: "dash", color: "#fff", width: 1}, hoverinfo: "skip"});
  }
  Plotly.react(p.el.querySelector(".depth"), tr, {title: panelTitle(`speed along the string (${dt.elements} elements, wave solver)`),
    height: 420, margin: {l: 70, r: 10, t: 40, b: 50}, xaxis: {title: {text: "time (s)"}},
    yaxis: {title: {text: label("measured depth", ul)}, autorange: "reversed"}, legend: {orientation: "h", y: -0.2}},
    {displaylogo: false, responsive: true});
}
