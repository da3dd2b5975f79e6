// The script of the results page of `awefarm report` (docs/figures.md, "The results page").
// It draws, with plotly.js (inlined into the page before this script), the data that the C++
// report code computed and embedded as JSON (#awefarm-data); it computes no result itself.
// With the page's address ending in #selftest it moves the time slider and writes what it drew
// into a pre element with the id selftest (read by tests/apps/cli_report_page_test.cpp through
// chromium --dump-dom).
(function () {
  'use strict';
  const DATA = JSON.parse(document.getElementById('awefarm-data').textContent);
  const KITE_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b',
                        '#e377c2', '#17becf'];
  const FONT = {family: 'DejaVu Sans, Helvetica, Arial, sans-serif', size: 13};
  const CONFIG = {responsive: true, displaylogo: false};
  const REEL_OUT_FILL = 'rgba(255, 190, 0, 0.13)';
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message)));
  const consoleError = console.error.bind(console);
  console.error = (...args) => { errors.push(args.map(String).join(' ')); consoleError(...args); };
  const views = [];  // one per solution: {index, setIndex(i), sceneDiv, solution}
  const drawn = [];  // the promises of Plotly.newPlot and of the slider's restyles
  const seriesPlots = [];  // {label, group, div}: the time-series figures (read by the self-test)
  const convergencePlots = [];  // {label, div, offScale}: the convergence figures (self-test)
  const newPlot = (...args) => { const p = Plotly.newPlot(...args); drawn.push(p); return p; };

  // ---- small helpers ----
  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k === 'html') e.innerHTML = v;
      else e.setAttribute(k, v);
    }
    for (const c of children) if (c !== null && c !== undefined)
      e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    return e;
  }
  function num(v, digits) {
    if (v === null || v === undefined || typeof v !== 'number' || !isFinite(v)) return '–';
    return v.toFixed(digits === undefined ? 3 : digits);
  }
  function sci(v) {
    return (typeof v === 'number' && isFinite(v)) ? v.toExponential(1) : '–';
  }
  function section(parent, title, id, level) {
    const s = el('section', {id: id, class: 'awefarm-section'});
    s.appendChild(el(level || 'h3', {text: title}));
    parent.appendChild(s);
    return s;
  }
  function plotDiv(parent, cls, height) {
    const d = el('div', {class: 'plot ' + (cls || '')});
    d.style.height = height + 'px';
    parent.appendChild(d);
    return d;
  }
  function baseLayout(extra) {
    return Object.assign({font: FONT, margin: {l: 70, r: 20, t: 30, b: 50},
                          paper_bgcolor: 'white', plot_bgcolor: 'white',
                          legend: {orientation: 'h', y: 1.02, yanchor: 'bottom', x: 0}},
                         extra || {});
  }
  function table(headers, rows, cls) {
    const t = el('table', {class: cls || ''});
    const tr = el('tr');
    for (const h of headers) tr.appendChild(el('th', {html: h}));
    t.appendChild(tr);
    for (const r of rows) {
      const row = el('tr', r.cls ? {class: r.cls} : {});
      for (const c of r.cells) row.appendChild(el('td', {html: String(c)}));
      t.appendChild(row);
    }
    const wrap = el('div', {class: 'table-wrap'});
    wrap.appendChild(t);
    return wrap;
  }
  function esc(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;',
                                                  '"': '&quot;'}[c]));
  }
  /// Intervals [t0, t1] of the reel-out phase (phase 0) on the grid.
  function reelOutIntervals(time, phase) {
    const out = [];
    let start = null;
    for (let j = 0; j < time.length; ++j) {
      if (phase[j] === 0 && start === null) start = j > 0 ? time[j - 1] : time[j];
      if (phase[j] !== 0 && start !== null) { out.push([start, time[j - 1]]); start = null; }
    }
    if (start !== null) out.push([start, time[time.length - 1]]);
    return out;
  }
  function kiteColour(sol, node) {
    const kites = sol.nodes.filter((n) => n.kite).map((n) => n.label);
    const k = kites.indexOf(node);
    return k >= 0 ? KITE_COLOURS[k % KITE_COLOURS.length] : '#444';
  }

  // ---- one solution ----
  function renderSolution(host, sol, index) {
    const id = 'sol' + (index + 1);
    const root = section(host, 'Solution ' + sol.label, id, 'h2');
    const s = sol.summary || {};
    const ver = sol.verification;
    let verText = 'not run';
    if (ver && ver.ran) verText = ver.passed ? 'passed (max state defect ' + sci(ver.max_state_defect) + ')'
                                             : '<b class="bad">FAILED</b>';
    const iterations = (sol.stages || []).reduce((a, st) => a + (st.iterations || 0), 0);
    root.appendChild(el('p', {html:
      (sol.succeeded ? 'converged' : '<b class="bad">not converged</b>') +
      '; P̄ ' + num(s.average_power_W / 1e3, 2) + ' kW, PD ' + num(s.power_density_W_per_m2, 2) +
      ' MW/km², R ' + num(s.radius_m, 1) + ' m, θ<sub>e</sub> ' + num(s.elevation_deg, 1) +
      '°, a ' + num(s.induction_factor, 3) + ', T ' + num(s.period_s, 2) + ' s; ' + iterations +
      ' IPOPT iterations; IDAS verification: ' + verText + '.'}));
    renderLimits(section(root, 'Limits switched off and constraint activity', id + '-limits'), sol);
    if (!sol.nodes) {
      root.appendChild(el('p', {text: 'No grid in this solution.json (the solve failed before one).'}));
    } else {
      const view = renderScene(section(root, 'Orbit in 3-D', id + '-scene'), sol, index);
      renderSeries(section(root, 'Time series per kite', id + '-series'), sol, view);
    }
    renderConvergence(section(root, 'Solver convergence per homotopy stage', id + '-convergence'), sol);
    renderSettings(section(root, 'Settings', id + '-settings'), sol.settings);
  }

  function renderLimits(host, sol) {
    const warnings = sol.warnings;
    const env = sol.envelope;
    if (!Array.isArray(env)) {
      host.appendChild(el('p', {class: 'notice', text:
        'envelope not recorded: this solution.json has no "envelope" (written by newer awefarm ' +
        'solves); the limits below are those of the problem, drawn in the time series.'}));
    }
    if (Array.isArray(warnings) && warnings.length) {
      const box = el('div', {class: 'warnings'});
      box.appendChild(el('b', {text: warnings.length + ' limit(s) switched off and exceeded:'}));
      const ul = el('ul');
      for (const w of warnings) ul.appendChild(el('li', {text: w.message}));
      box.appendChild(ul);
      host.appendChild(box);
    } else if (Array.isArray(warnings)) {
      host.appendChild(el('p', {class: 'ok', text: 'No warnings: no limit is exceeded.'}));
    }
    if (Array.isArray(env) && env.length) {
      const off = env.filter((e) => !e.imposed && (e.lower !== null || e.upper !== null));
      if (off.length) {
        const box = el('div', {class: 'off'});
        box.appendChild(el('b', {text: 'Limits off in this run:'}));
        const ul = el('ul');
        for (const e of off)
          ul.appendChild(el('li', {html: esc(e.label || e.quantity) + ' limits off' +
            (e.where ? ' (' + esc(e.where) + ')' : '') + ': reaches ' + num(e.min, 3) + ' … ' +
            num(e.max, 3) + ' ' + esc(e.unit || '') + '; ' + esc(e.limit_source || 'limit') + ' ' +
            (e.lower !== null ? num(e.lower, 3) : '') + (e.upper !== null ? ' … ' + num(e.upper, 3) : '') +
            ' ' + esc(e.unit || '') + (e.exceeded ? ' <b class="bad">exceeded</b>' : ' (within)')}));
        box.appendChild(ul);
        host.appendChild(box);
      }
      const rows = env.map((e) => ({cls: e.exceeded ? 'exceeded' : (e.imposed ? '' : 'notimposed'), cells: [
        esc(e.label || e.quantity), esc(e.where || ''), esc(e.unit || ''), num(e.min, 3), num(e.max, 3),
        e.lower === null ? '–' : num(e.lower, 3), e.upper === null ? '–' : num(e.upper, 3),
        esc(e.limit_source || ''), e.imposed ? 'yes' : '<b>no</b>',
        e.imposed ? '<span class="bar" style="width:' + Math.round(100 * (e.active_share || 0)) +
                    'px"></span> ' + num(100 * (e.active_share || 0), 1) + ' %' : '–',
        e.exceeded ? '<b class="bad">yes</b>' : 'no']}));
      host.appendChild(table(['quantity', 'where', 'unit', 'min', 'max', 'lower', 'upper', 'source',
                              'imposed', 'active (share of cycle)', 'exceeded'], rows, 'envelope'));
    }
  }

  // ---- 3-D scene ----
  function renderScene(host, sol, index) {
    const controls = el('div', {class: 'controls'});
    const play = el('button', {type: 'button', class: 'play', text: '▶ play'});
    const slider = el('input', {type: 'range', min: '0', max: String(sol.time.length - 1), value: '0',
                                step: '1', class: 'time-slider', 'aria-label': 'time'});
    const label = el('span', {class: 'time-label'});
    const zoom = el('button', {type: 'button', text: 'whole tether'});
    controls.append(play, slider, label, zoom);
    host.appendChild(controls);
    host.appendChild(el('p', {class: 'caption', text:
      'Each kite in its own colour; reel-out solid, reel-in dashed; tethers (grey) and kites ' +
      '(markers) at the slider\'s time; the flight cylinder (translucent) with its constraint ' +
      'ellipse (dotted) at the orbit; ground station (black square); wind along +x (arrow). ' +
      'Drag to rotate, scroll to zoom, hover for time and values.'}));
    const div = plotDiv(host, 'scene', 620);
    const time = sol.time, phase = sol.phase, nodes = sol.nodes;
    const byLabel = Object.fromEntries(nodes.map((n) => [n.label, n]));
    const panel = (q) => (sol.panels || []).find((p) => p.quantity === q);
    const airspeed = panel('airspeed'), tension = panel('tether_force');
    const traces = [];
    for (const n of nodes) {
      const colour = n.kite ? kiteColour(sol, n.label) : '#777';
      const va = airspeed && airspeed.traces.find((t) => t.node === n.label);
      const vt = tension && tension.traces.find((t) => t.node === n.label);
      const custom = time.map((t, j) => [t, va ? va.y[j] : null, vt ? vt.y[j] : null]);
      for (const ph of [0, 1]) {
        const pick = (arr) => arr.map((v, j) => (phase[j] === ph || (j > 0 && phase[j - 1] === ph)) ? v : null);
        if (!n.kite && ph === 1) continue;
        traces.push({type: 'scatter3d', mode: 'lines',
          name: (n.kite ? 'kite ' + n.label : 'node ' + n.label) + (n.kite ? (ph === 0 ? ' reel-out' : ' reel-in') : ''),
          legendgroup: n.label,
          x: n.kite ? pick(n.q[0]) : n.q[0], y: n.kite ? pick(n.q[1]) : n.q[1],
          z: n.kite ? pick(n.q[2]) : n.q[2], customdata: custom,
          line: {color: colour, width: n.kite ? 5 : 2, dash: ph === 0 ? 'solid' : 'dash'},
          meta: {role: n.kite ? 'path' : 'node-path', node: n.label, phase: ph},
          hovertemplate: (n.kite ? 'kite ' : 'node ') + n.label + '<br>t = %{customdata[0]:.3f} s' +
            '<br>x = %{x:.1f} m, y = %{y:.1f} m, z = %{z:.1f} m' +
            (va ? '<br>airspeed %{customdata[1]:.1f} m/s' : '') +
            (vt ? '<br>tension %{customdata[2]:.2f} kN' : '') + '<extra></extra>'});
      }
    }
    // Extents (for the cylinder and the arrow): the nodes' positions and the ground station.
    let lo = [0, 0, 0], hi = [0, 0, 0];
    for (const n of nodes) for (let i = 0; i < 3; ++i) for (const v of n.q[i]) if (v !== null) {
      lo[i] = Math.min(lo[i], v); hi[i] = Math.max(hi[i], v);
    }
    const cyl = sol.cylinder;
    if (cyl && cyl.surface) {
      traces.push({type: 'surface', x: cyl.surface.x, y: cyl.surface.y, z: cyl.surface.z,
                   opacity: 0.12, showscale: false, colorscale: [[0, '#6a8caf'], [1, '#6a8caf']],
                   hoverinfo: 'skip', name: 'flight cylinder R = ' + num(cyl.radius, 1) + ' m',
                   showlegend: true, meta: {role: 'cylinder'}});
      traces.push({type: 'scatter3d', mode: 'lines', x: cyl.ellipse.x, y: cyl.ellipse.y,
                   z: cyl.ellipse.z, line: {color: '#355', width: 3, dash: 'dot'},
                   hoverinfo: 'skip', meta: {role: 'ellipse'},
                   name: 'constraint ellipse (θe = ' + num(cyl.elevation_deg, 1) + '°)'});
    }
    traces.push({type: 'scatter3d', mode: 'markers', x: [0], y: [0], z: [0], name: 'ground station',
                 marker: {symbol: 'square', size: 6, color: 'black'}, meta: {role: 'ground'},
                 hovertemplate: 'ground station<extra></extra>'});
    const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1);
    const wl = 0.18 * span, wz = 0.1 * span + Math.max(lo[2], 0);
    traces.push({type: 'scatter3d', mode: 'lines', x: [-wl, 0], y: [0, 0], z: [wz, wz],
                 line: {color: '#2a7', width: 6}, name: 'wind (+x)' +
                 (sol.wind && sol.wind.u_ref ? ', u_ref = ' + sol.wind.u_ref + ' m/s' : ''),
                 hoverinfo: 'name', meta: {role: 'wind'}});
    traces.push({type: 'cone', x: [0], y: [0], z: [wz], u: [wl * 0.3], v: [0], w: [0],
                 sizemode: 'absolute', sizeref: wl * 0.3, anchor: 'tail', showscale: false,
                 colorscale: [[0, '#2a7'], [1, '#2a7']], hoverinfo: 'skip', showlegend: false,
                 meta: {role: 'wind-head'}});
    const tetherIndex = traces.length;
    traces.push({type: 'scatter3d', mode: 'lines', x: [], y: [], z: [], name: 'tethers',
                 line: {color: '#555', width: 4}, hoverinfo: 'skip', meta: {role: 'tethers'}});
    const kiteIndex = traces.length;
    const kites = nodes.filter((n) => n.kite);
    traces.push({type: 'scatter3d', mode: 'markers', x: [], y: [], z: [], name: 'kites',
                 marker: {size: 6, color: kites.map((n) => kiteColour(sol, n.label))},
                 hoverinfo: 'skip', meta: {role: 'kites'}, showlegend: false});
    // Two views: the orbit (axes fitted to the kites' paths, padded) and the whole system
    // (ground station to the kites); equal scales on all axes in both.
    const box = (list) => {
      const l = [Infinity, Infinity, Infinity], h = [-Infinity, -Infinity, -Infinity];
      for (const q of list) for (let i = 0; i < 3; ++i) for (const v of q[i]) if (v !== null) {
        l[i] = Math.min(l[i], v); h[i] = Math.max(h[i], v);
      }
      const half = 0.5 * 1.15 * Math.max(h[0] - l[0], h[1] - l[1], h[2] - l[2], 1);
      const c = [0, 1, 2].map((i) => 0.5 * (l[i] + h[i]));
      const ranges = c.map((v, i) => [v - Math.max(half, 0.6 * (h[i] - l[i])),
                                      v + Math.max(half, 0.6 * (h[i] - l[i]))]);
      const w = ranges.map((r) => r[1] - r[0]), m = Math.max(...w);
      return {ranges: ranges, ratio: {x: w[0] / m, y: w[1] / m, z: w[2] / m}};
    };
    // The orbit's box holds the whole flight cylinder (its end rings): cut by the box, the tube
    // would look like tilted sheets.
    const rings = cyl && cyl.surface ? [[cyl.surface.x.flat(), cyl.surface.y.flat(),
                                         cyl.surface.z.flat()]] : [];
    const orbitBox = box(kites.map((n) => n.q).concat(rings));
    const wholeBox = box(nodes.map((n) => n.q).concat([[[0], [0], [0]]]));
    const sceneFor = (b) => ({'scene.xaxis.range': b.ranges[0], 'scene.yaxis.range': b.ranges[1],
                              'scene.zaxis.range': b.ranges[2], 'scene.aspectratio': b.ratio});
    const camera = {eye: {x: -1.5, y: -1.3, z: 0.7}, center: {x: 0, y: 0, z: 0}};
    const layout = baseLayout({margin: {l: 0, r: 0, t: 60, b: 0}, uirevision: 'keep',
      scene: {aspectmode: 'manual', aspectratio: orbitBox.ratio, camera: camera,
              xaxis: {title: {text: 'x [m] (downwind)'}, range: orbitBox.ranges[0]},
              yaxis: {title: {text: 'y [m]'}, range: orbitBox.ranges[1]},
              zaxis: {title: {text: 'z [m] (up)'}, range: orbitBox.ranges[2]}},
      legend: {orientation: 'h', x: 0, y: 1, yanchor: 'bottom', bgcolor: 'rgba(255,255,255,0.7)'}});
    const ready = newPlot(div, traces, layout, CONFIG);
    let whole = false;
    zoom.addEventListener('click', () => {
      whole = !whole;
      zoom.textContent = whole ? 'orbit' : 'whole tether';
      Plotly.relayout(div, sceneFor(whole ? wholeBox : orbitBox));
    });
    const view = {index: 0, sol: sol, div: div, slider: slider, listeners: [],
                  tetherIndex: tetherIndex, kiteIndex: kiteIndex};
    view.setIndex = (j) => {
      j = Math.max(0, Math.min(time.length - 1, j | 0));
      view.index = j;
      slider.value = String(j);
      label.textContent = 't = ' + time[j].toFixed(3) + ' s of ' + sol.period.toFixed(3) + ' s (' +
                          (phase[j] === 0 ? 'reel-out' : 'reel-in') + ')';
      const tx = [], ty = [], tz = [];
      for (const n of nodes) {
        const p = n.parent === 'ground' ? [0, 0, 0] : [0, 1, 2].map((i) => byLabel[n.parent].q[i][j]);
        tx.push(p[0], n.q[0][j], null); ty.push(p[1], n.q[1][j], null); tz.push(p[2], n.q[2][j], null);
      }
      const done = [Plotly.restyle(div, {x: [tx], y: [ty], z: [tz]}, [tetherIndex]),
        Plotly.restyle(div, {x: [kites.map((n) => n.q[0][j])], y: [kites.map((n) => n.q[1][j])],
                             z: [kites.map((n) => n.q[2][j])]}, [kiteIndex])];
      for (const f of view.listeners) done.push(f(time[j]));
      view.pending = Promise.all(done);
      return view.pending;
    };
    slider.addEventListener('input', () => view.setIndex(Number(slider.value)));
    // Play: one cycle in max(T, 4 s) of wall time, looping until stopped.
    let playing = null;
    play.addEventListener('click', () => {
      if (playing) { cancelAnimationFrame(playing); playing = null; play.textContent = '▶ play'; return; }
      play.textContent = '❚❚ pause';
      const T = sol.period, wall = Math.max(T, 4);
      const t0 = performance.now() - (time[view.index] / T) * wall * 1000;
      const step = (now) => {
        const t = (((now - t0) / 1000) % wall) / wall * T;
        let j = 0;
        while (j + 1 < time.length && time[j + 1] <= t) ++j;
        if (j !== view.index) view.setIndex(j);
        playing = requestAnimationFrame(step);
      };
      playing = requestAnimationFrame(step);
    });
    drawn.push(ready.then(() => view.setIndex(0)));
    views.push(view);
    return view;
  }

  // ---- time series: one figure per group, panels stacked on one time axis ----
  function renderSeries(host, sol, view) {
    host.appendChild(el('p', {class: 'caption', html:
      'Shaded: reel-out phase. Limits: solid red lines (imposed in this solve), dashed orange ' +
      '(not imposed: data of the aircraft or tether, for comparison); the band between two ' +
      'limits is the admissible region. The vertical line follows the 3-D slider.'}));
    const groups = [];
    for (const p of sol.panels || []) {
      let g = groups.find((x) => x.name === p.group);
      if (!g) { g = {name: p.group, panels: []}; groups.push(g); }
      g.panels.push(p);
    }
    const intervals = reelOutIntervals(sol.time, sol.phase);
    for (const g of groups) {
      host.appendChild(el('h4', {text: g.name}));
      const n = g.panels.length, rowH = 170, gap = 0.35 / Math.max(n, 1) * 0.25;
      const height = rowH * n + 70;
      const div = plotDiv(host, 'series', height);
      div.setAttribute('data-group', g.name);
      seriesPlots.push({label: sol.label, group: g.name, div: div});
      const traces = [], shapes = [], annotations = [];
      const layout = baseLayout({height: height, margin: {l: 80, r: 20, t: 60, b: 50},
                                 showlegend: true, hovermode: 'x unified'});
      const frac = 1 / n;
      g.panels.forEach((p, r) => {
        const ax = r === 0 ? '' : String(r + 1);
        const top = 1 - r * frac, bottom = 1 - (r + 1) * frac + 0.3 * frac;
        let dmin = Infinity, dmax = -Infinity;
        for (const t of p.traces) {
          for (const v of t.y) if (v !== null) { dmin = Math.min(dmin, v); dmax = Math.max(dmax, v); }
          const colour = t.node && sol.nodes.find((x) => x.label === t.node && x.kite)
            ? kiteColour(sol, t.node) : '#222';
          traces.push({type: 'scatter', mode: 'lines', x: sol.time, y: t.y, name: t.name,
                       legendgroup: t.name, showlegend: r === 0 || !traces.some((x) => x.name === t.name),
                       line: {color: colour, width: 1.8}, xaxis: 'x', yaxis: 'y' + ax,
                       meta: {role: 'series', quantity: p.quantity},
                       hovertemplate: esc(p.title) + ' %{y:.4g} ' + esc(p.unit) + '<extra>' + esc(t.name) + '</extra>'});
        }
        if (p.mean !== null && p.mean !== undefined) {
          shapes.push({type: 'line', xref: 'x', yref: 'y' + ax, x0: sol.time[0],
                       x1: sol.time[sol.time.length - 1], y0: p.mean, y1: p.mean,
                       line: {color: '#222', width: 1, dash: 'dot'}});
        }
        if (!isFinite(dmin)) { dmin = 0; dmax = 1; }
        let lo = dmin, hi = dmax;
        const spanD = Math.max(dmax - dmin, 1e-9 * Math.max(1, Math.abs(dmax)));
        const offScale = [];
        // The panel's limit, or each trace's own (tether segments: p.lower/p.upper null).
        const limits = [['lower', p.lower, p.imposed, ''], ['upper', p.upper, p.imposed, '']];
        const own = p.traces.filter((t) => t.imposed !== undefined);
        for (const t of own)
          limits.push(['lower', t.lower, t.imposed, t.name], ['upper', t.upper, t.imposed, t.name]);
        const drawn = new Set();
        for (const [which, v, imposed, who] of limits) {
          if (v === null || v === undefined) continue;
          const colour = imposed ? '#c00' : '#e08000', dash = imposed ? 'solid' : 'dash';
          if (v >= dmin - 1.5 * spanD && v <= dmax + 1.5 * spanD) {
            lo = Math.min(lo, v); hi = Math.max(hi, v);
            const key = v + ':' + imposed;
            if (drawn.has(key)) continue;
            drawn.add(key);
            shapes.push({type: 'line', xref: 'x', yref: 'y' + ax, x0: sol.time[0],
                         x1: sol.time[sol.time.length - 1], y0: v, y1: v,
                         line: {color: colour, width: 1.5, dash: dash}});
          } else {
            offScale.push((who ? who + ' ' : '') + which + ' ' + num(v, 3));
          }
        }
        if (p.lower !== null && p.upper !== null && p.lower !== undefined && p.upper !== undefined) {
          shapes.push({type: 'rect', xref: 'x', yref: 'y' + ax, x0: sol.time[0],
                       x1: sol.time[sol.time.length - 1], y0: Math.max(p.lower, lo - spanD),
                       y1: Math.min(p.upper, hi + spanD), fillcolor: 'rgba(0, 150, 0, 0.06)',
                       line: {width: 0}, layer: 'below'});
        }
        // A constant (the cycle's induction factor) gets a range of ±5 % of its value.
        const flat = hi - lo < 1e-6 * Math.max(1, Math.abs(hi));
        const pad = flat ? 0.05 * Math.max(Math.abs(hi), 1e-3) : 0.08 * (hi - lo);
        layout['yaxis' + ax] = {domain: [Math.max(0, bottom), top], range: [lo - pad, hi + pad],
                                title: {text: esc(p.unit), standoff: 4}, zeroline: false,
                                showline: true, linecolor: '#999', mirror: true, ticks: 'outside'};
        let note = '';
        const has = (v) => v !== null && v !== undefined;
        const range = (a, b) => has(a) && has(b) ? num(a, 3) + '…' + num(b, 3)
                                : has(a) ? '≥ ' + num(a, 3) : '≤ ' + num(b, 3);
        if (own.length) {
          // Segments with the same limit named together.
          const same = new Map();
          for (const t of own) {
            if ((t.lower === null || t.lower === undefined) && (t.upper === null || t.upper === undefined))
              continue;
            const key = range(t.lower, t.upper) + ' (' + (t.imposed ? 'imposed' : 'not imposed') +
                        (t.limit_source ? ', ' + t.limit_source : '') + ')';
            same.set(key, (same.get(key) || []).concat([t.node]));
          }
          note = ' — limits: ' + [...same].map(([k, nodes]) => 'segment ' + nodes.join(', ') +
                                                 ' ' + esc(k)).join('; ') +
            (offScale.length ? '; off scale: ' + esc(offScale.join(', ')) + ' ' + esc(p.unit) : '');
        }
        else if (p.lower !== null || p.upper !== null)
          note = ' — limit ' + (p.imposed ? 'imposed' : 'not imposed') +
                 (p.limit_source ? ' (' + esc(p.limit_source) + ')' : '') +
                 (offScale.length ? '; off scale: ' + offScale.join(', ') + ' ' + esc(p.unit) : '');
        annotations.push({xref: 'paper', yref: 'paper', x: 0, y: top, xanchor: 'left', yanchor: 'bottom',
                          text: '<b>' + esc(p.title) + '</b> [' + esc(p.unit) + ']' + note,
                          showarrow: false, font: {size: 12}});
      });
      for (const [a, b] of intervals)
        shapes.push({type: 'rect', xref: 'x', yref: 'paper', x0: a, x1: b, y0: 0, y1: 1,
                     fillcolor: REEL_OUT_FILL, line: {width: 0}, layer: 'below'});
      const cursor = shapes.length;
      shapes.push({type: 'line', xref: 'x', yref: 'paper', x0: 0, x1: 0, y0: 0, y1: 1,
                   line: {color: '#333', width: 1}});
      layout.xaxis = {anchor: 'y' + (n === 1 ? '' : String(n)), title: {text: 'time [s]'},
                      range: [sol.time[0], sol.time[sol.time.length - 1]], showline: true,
                      linecolor: '#999', ticks: 'outside'};
      layout.shapes = shapes;
      layout.annotations = annotations;
      // The legend at the top left of the figure (the mode bar is at the right), above the first
      // panel's title line (which can run across the whole width: the limits per segment).
      layout.legend = {orientation: 'h', yref: 'container', y: 1, yanchor: 'top', x: 0,
                       xanchor: 'left'};
      newPlot(div, traces, layout, CONFIG);
      if (view) view.listeners.push((t) => Plotly.relayout(div, {['shapes[' + cursor + '].x0']: t,
                                                                 ['shapes[' + cursor + '].x1']: t}));
    }
  }

  // ---- solver convergence ----
  function renderConvergence(host, sol) {
    const conv = sol.convergence;
    const stages = sol.stages || [];
    host.appendChild(table(['stage', 'IPOPT status', 'iterations', 'attempts', 'wall time [s]',
                            'objective', 'inf_pr', 'inf_du'],
      stages.map((st) => ({cls: st.succeeded ? '' : 'exceeded', cells: [esc(st.name), esc(st.ipopt_status),
        st.iterations, st.attempts || 1, num(st.wall_time_s, 2), sci(st.objective),
        sci(st.primal_infeasibility), sci(st.dual_infeasibility)]}))));
    if (!Array.isArray(conv) || !conv.length) {
      host.appendChild(el('p', {class: 'notice', text:
        'convergence not recorded: this solution.json has no per-iteration history ("convergence")'}));
      return;
    }
    const x = [], obj = [], pr = [], du = [], mu = [], text = [];
    const shapes = [], annotations = [];
    const total = conv.reduce((n, st) => n + st.iterations.length, 0);
    // Stage names horizontal above the panels, each on the lowest line where it does not run
    // into an earlier one (short stages' names would otherwise overprint each other).
    const perIteration = Math.max(host.clientWidth - 100, 300) / Math.max(total, 1);  // [px]
    const lineEnds = [];  // per line of labels: where its last label ends [iterations]
    let k = 0;
    conv.forEach((st, si) => {
      const start = k;
      for (const it of st.iterations) {
        x.push(k++); obj.push(it.objective); pr.push(it.inf_pr); du.push(it.inf_du); mu.push(it.mu);
        text.push(st.stage + ', iteration ' + it.iter + (it.restoration ? ' (restoration)' : ''));
      }
      x.push(null); obj.push(null); pr.push(null); du.push(null); mu.push(null); text.push('');
      shapes.push({type: 'line', xref: 'x', yref: 'paper', x0: start - 0.5, x1: start - 0.5, y0: 0, y1: 1,
                   line: {color: '#bbb', width: 1}});
      let line = lineEnds.findIndex((end) => end < start);
      if (line < 0) { line = lineEnds.length; lineEnds.push(0); }
      lineEnds[line] = start + (String(st.stage).length * 6 + 8) / perIteration;
      annotations.push({xref: 'x', yref: 'paper', x: start - 0.5, y: 1, xanchor: 'left', yanchor: 'bottom',
                        yshift: 14 * line, text: esc(st.stage), showarrow: false,
                        font: {size: 10, color: si % 2 ? '#555' : '#000'}});
    });
    // Every stage solves its own problem, so their objectives can differ by orders of magnitude
    // (a `slacks` stage's penalty on the dynamics slacks reaches 1e6 and more, where the power
    // density is of order 1-10): one linear axis over all of them would show the others as a flat
    // line. The axis covers the stages whose largest |objective| is within 1e3 of the median
    // stage's; the others run off it and are named above the panel (their values: the table and
    // the hover of the points in range).
    const magnitude = conv.map((st) => st.iterations.reduce(
      (m, it) => (Number.isFinite(it.objective) ? Math.max(m, Math.abs(it.objective)) : m), 0));
    const sorted = magnitude.slice().sort((a, b) => a - b);
    const median = sorted.length ? sorted[Math.floor((sorted.length - 1) / 2)] : 0;
    const offScale = conv.filter((st, i) => median > 0 && magnitude[i] > 1e3 * median);
    const objAxis = {domain: [0, 0.34], title: {text: 'objective'}};
    if (offScale.length) {
      let lo = Infinity, hi = -Infinity;
      conv.forEach((st) => {
        if (offScale.includes(st)) return;
        for (const it of st.iterations)
          if (Number.isFinite(it.objective)) { lo = Math.min(lo, it.objective); hi = Math.max(hi, it.objective); }
      });
      const pad = 0.05 * Math.max(hi - lo, 1e-9 * Math.max(1, Math.abs(hi)));
      objAxis.range = [lo - pad, hi + pad];
      objAxis.autorange = false;
      annotations.push({xref: 'paper', yref: 'paper', x: 0, y: 0.35, xanchor: 'left', yanchor: 'bottom',
        showarrow: false, font: {size: 11, color: '#a40'},
        text: 'off scale: ' + offScale.map((st) => esc(st.stage) + ' (objective up to ' +
          sci(magnitude[conv.indexOf(st)]) + ')').join(', ')});
    }
    const div = plotDiv(host, 'convergence', 560);
    convergencePlots.push({label: sol.label, div: div, offScale: offScale.map((st) => st.stage)});
    const traces = [
      {type: 'scatter', mode: 'lines', x: x, y: pr, name: 'primal infeasibility inf_pr', yaxis: 'y', text: text,
       hovertemplate: '%{text}<br>inf_pr %{y:.2e}<extra></extra>', line: {color: '#c00'}},
      {type: 'scatter', mode: 'lines', x: x, y: du, name: 'dual infeasibility inf_du', yaxis: 'y', text: text,
       hovertemplate: '%{text}<br>inf_du %{y:.2e}<extra></extra>', line: {color: '#06c'}},
      {type: 'scatter', mode: 'lines', x: x, y: mu, name: 'barrier μ', yaxis: 'y', text: text,
       hovertemplate: '%{text}<br>μ %{y:.2e}<extra></extra>', line: {color: '#888', dash: 'dot'}},
      {type: 'scatter', mode: 'lines', x: x, y: obj, name: 'objective', yaxis: 'y2', text: text,
       hovertemplate: '%{text}<br>objective %{y:.6g}<extra></extra>', line: {color: '#222'}}];
    newPlot(div, traces, baseLayout({
      margin: {l: 80, r: 20, t: 40 + 14 * lineEnds.length, b: 70}, shapes: shapes, annotations: annotations,
      xaxis: {title: {text: 'IPOPT iteration (stages in the order they ran)'}, anchor: 'y2'},
      yaxis: {type: 'log', domain: [0.42, 1], title: {text: 'infeasibility, μ'}, exponentformat: 'power'},
      yaxis2: objAxis,
      legend: {orientation: 'h', y: -0.22, x: 0}}), CONFIG);
  }

  function fmtValue(v) {
    if (v === null || v === undefined) return '–';
    if (typeof v === 'number') return String(Number(v.toPrecision(6)));
    if (typeof v === 'object') return esc(JSON.stringify(v));
    return esc(String(v));
  }
  function renderSettings(host, settings) {
    if (!settings || !settings.rows) return;
    const differ = settings.rows.filter((r) => r.differs).length;
    host.appendChild(el('p', {html: differ + ' of ' + settings.rows.length +
      ' settings differ from the ' + esc(settings.reference) + ' (highlighted).'}));
    const details = el('details', differ ? {} : {});
    details.appendChild(el('summary', {text: 'all settings'}));
    const rows = settings.rows.map((r) => ({cls: r.differs ? 'differs' : '', cells: [
      '<code>' + esc(r.key) + '</code>', fmtValue(r.value), fmtValue(r.reference)]}));
    const changed = rows.filter((r, i) => settings.rows[i].differs);
    if (changed.length) host.appendChild(table(['setting', 'value', 'reference'], changed, 'settings'));
    details.appendChild(table(['setting', 'value', 'reference'], rows, 'settings'));
    host.appendChild(details);
  }

  // ---- Table I with verdicts ----
  function renderTable(host, t) {
    const sec = section(host, 'Paper comparison: Table I with a verdict per number', 'table1', 'h2');
    sec.appendChild(el('p', {html: 'Ours against the paper\'s published value. A number is ' +
      '<span class="within">within</span> the tolerance docs/paper.md judges the table by (a within ' +
      '0.03, R, PD and P̄ within 10 %) or <span class="outside">outside</span>; the reason of each ' +
      'number outside it is measured in docs/paper.md, section “What the default reading leaves, and why” ' +
      '(the bullet named in the cell).'}));
    const rows = [];
    for (const r of t.rows) {
      const cells = [esc(r.case), esc(r.system || ''), r.succeeded ? 'converged' : '<b class="bad">' +
                     esc(r.failure || 'failed') + '</b>'];
      for (const v of r.verdicts || []) {
        if (v.ours === null || v.paper === null) { cells.push('–'); continue; }
        const d = v.relative ? (v.difference * 100).toFixed(0) + ' %' : (v.difference >= 0 ? '+' : '') +
                  v.difference.toFixed(3);
        cells.push('<span class="' + (v.within ? 'within' : 'outside') + '">' + num(v.ours, 3) +
                   ' <i>(' + num(v.paper, 3) + ')</i> ' + (v.relative && v.difference >= 0 ? '+' : '') + d +
                   ' ' + (v.within ? '✔' : '✘') + '</span>' +
                   (v.reason ? '<br><small>docs/paper.md: ' + esc(v.reason) + '</small>' : ''));
      }
      rows.push({cells: cells});
    }
    sec.appendChild(table(['case', 'system', 'status', 'a (paper)', 'R [m] (paper)',
                           'PD [MW/km²] (paper)', 'P̄ [kW] (paper)'], rows, 'verdicts'));
  }

  // ---- Pareto fronts ----
  function renderPareto(host, fronts, sols) {
    const sec = section(host, 'Pareto fronts (paper Fig. 4)', 'pareto', 'h2');
    const div = plotDiv(sec, 'pareto', 520);
    const traces = fronts.map((f, i) => ({type: 'scatter', mode: 'lines+markers', name: f.label,
      x: f.points.map((p) => p.power_per_wing_area_kW_per_m2),
      y: f.points.map((p) => p.power_density_MW_per_km2),
      customdata: f.points.map((p) => [p.radius_m, p.elevation_deg, p.induction_factor, p.average_power_kW, p.status]),
      marker: {color: KITE_COLOURS[i % KITE_COLOURS.length], size: 7},
      hovertemplate: f.label + '<br>R = %{customdata[0]:.2f} m, θe = %{customdata[1]:.1f}°' +
        '<br>a = %{customdata[2]:.3f}, P̄ = %{customdata[3]:.2f} kW<br>PD %{y:.3f} MW/km², ' +
        'P̄/S %{x:.3f} kW/m²<br>%{customdata[4]}<extra></extra>', meta: {role: 'front'}}));
    const annotations = [];
    fronts.forEach((f) => {
      const seed = f.points.find((p) => p.seed);
      if (seed) annotations.push({x: seed.power_per_wing_area_kW_per_m2, y: seed.power_density_MW_per_km2,
        text: 'PD optimum (' + esc(f.label) + ')', showarrow: true, arrowhead: 2, ax: 40, ay: -30});
    });
    const marked = sols.filter((s) => s.summary && s.summary.power_density_W_per_m2 !== null &&
                                      s.summary.power_per_wing_area_W_per_m2 !== undefined);
    if (marked.length)
      traces.push({type: 'scatter', mode: 'markers+text', name: 'solutions in this folder',
        x: marked.map((s) => s.summary.power_per_wing_area_W_per_m2 / 1e3),
        y: marked.map((s) => s.summary.power_density_W_per_m2), text: marked.map((s) => s.label),
        textposition: 'top center', marker: {symbol: 'star', size: 12, color: 'black'},
        meta: {role: 'cases'}});
    newPlot(div, traces, baseLayout({annotations: annotations,
      xaxis: {title: {text: 'power per wing area P̄/(|K| S) [kW/m²]'}},
      yaxis: {title: {text: 'power density PD [MW/km²]'}}}), CONFIG);
    sec.appendChild(el('p', {class: 'caption', text: 'Each sweep\'s points are listed under Tables.'}));
  }

  // ---- power curves ----
  function renderPowerCurves(host, curves) {
    const sec = section(host, 'Power curves and annual energy', 'powercurves', 'h2');
    curves.forEach((c, i) => {
      const s = section(sec, 'Power curve ' + (c.name || i + 1), 'powercurve' + (i + 1));
      const a = c.annual || {};
      s.appendChild(el('p', {html: 'Annual energy per unit <b>' + num(a.energy_per_unit_MWh, 1) +
        ' MWh/yr</b> (capacity factor ' + num(a.capacity_factor, 3) + '), ' +
        num(a.energy_per_km2_MWh, 0) + ' MWh/km²/yr.'}));
      const cov = c.coverage;
      if (cov) {
        s.appendChild(el('p', {class: cov.annual_energy_is_lower_bound ? 'notice' : 'ok', html:
          'Coverage: the curve spans ' + num(cov.u_min, 1) + '–' + num(cov.u_max, 1) + ' m/s, ' +
          num(100 * cov.share_hours_covered, 1) + ' % of the resource\'s hours (' +
          num(100 * cov.share_hours_below, 1) + ' % below, ' + num(100 * cov.share_hours_above, 1) +
          ' % above)' + (cov.annual_energy_is_lower_bound ? '; the annual energy is a <b>lower bound</b>.' : '.')}));
      } else {
        s.appendChild(el('p', {class: 'notice', text: 'coverage not recorded in this powercurve.json'}));
      }
      const pts = (c.points || []).filter((p) => typeof p.wind_speed_m_per_s === 'number');
      const div = plotDiv(s, 'powercurve', 460);
      const u = pts.map((p) => p.wind_speed_m_per_s);
      const traces = [
        {type: 'scatter', mode: 'lines+markers', x: u, y: pts.map((p) => p.average_power_kW), name: 'P̄ [kW]',
         customdata: pts.map((p) => [p.region, p.status, p.radius_m]), meta: {role: 'powercurve'},
         hovertemplate: 'u = %{x:.2f} m/s<br>P̄ = %{y:.2f} kW<br>%{customdata[0]}, R %{customdata[2]:.1f} m<br>%{customdata[1]}<extra></extra>'},
        {type: 'scatter', mode: 'lines+markers', x: u, y: pts.map((p) => p.power_density_MW_per_km2),
         name: 'PD [MW/km²]', yaxis: 'y2', line: {dash: 'dash'}}];
      const shapes = [];
      if (cov) {
        for (const [x0, x1] of [[0, cov.u_min], [cov.u_max, Math.max(cov.u_max + 5, 30)]])
          shapes.push({type: 'rect', xref: 'x', yref: 'paper', x0: x0, x1: x1, y0: 0, y1: 1,
                       fillcolor: 'rgba(150,150,150,0.12)', line: {width: 0}, layer: 'below'});
      }
      newPlot(div, traces, baseLayout({shapes: shapes,
        xaxis: {title: {text: 'wind speed at the reference height [m/s]'},
                range: [Math.min(...u, cov ? cov.u_min : Infinity) - 1, Math.max(...u, cov ? cov.u_max : -Infinity) + 1]},
        yaxis: {title: {text: 'P̄ [kW]'}},
        yaxis2: {title: {text: 'PD [MW/km²]'}, overlaying: 'y', side: 'right'},
        margin: {l: 70, r: 70, t: 40, b: 50}}), CONFIG);
    });
  }

  // ---- studies: main effects ----
  function renderStudies(host, studies) {
    const sec = section(host, 'Design studies', 'studies', 'h2');
    studies.forEach((st, i) => {
      const s = section(sec, 'Study ' + st.name, 'study' + (i + 1));
      s.appendChild(el('p', {text: st.design + ' design, ' + st.points.length + ' point(s).'}));
      for (const eff of st.main_effects || []) {
        const qs = eff.quantities, n = Math.max(qs.length, 1);
        const div = plotDiv(s, 'study', 330);
        const traces = [], layout = baseLayout({title: {text: 'main effect of ' + esc(eff.factor)},
                                                margin: {l: 60, r: 20, t: 60, b: 60}, showlegend: true});
        qs.forEach((q, k) => {
          const ax = k === 0 ? '' : String(k + 1);
          q.series.forEach((line, c) => traces.push({type: 'scatter', mode: 'lines+markers',
            x: eff.levels, y: line.means, name: line.name, legendgroup: line.name, showlegend: k === 0,
            xaxis: 'x' + ax, yaxis: 'y' + ax, marker: {color: KITE_COLOURS[c % KITE_COLOURS.length]},
            line: {color: KITE_COLOURS[c % KITE_COLOURS.length]}, meta: {role: 'main-effect'},
            hovertemplate: esc(eff.factor) + ' = %{x}<br>' + esc(q.label) + ' %{y:.4g}<extra>' +
                           esc(line.name) + '</extra>'}));
          const x0 = k / n + 0.02, x1 = (k + 1) / n - 0.03;
          layout['xaxis' + ax] = {domain: [x0, x1], type: 'category', anchor: 'y' + ax,
                                  title: {text: esc(eff.factor), font: {size: 11}}};
          layout['yaxis' + ax] = {anchor: 'x' + ax, title: {text: esc(q.label), standoff: 2}};
        });
        newPlot(div, traces, layout, CONFIG);
      }
    });
  }

  // ---- farms ----
  function renderFarms(host, farms) {
    const sec = section(host, 'Farms (paper Fig. 1)', 'farms', 'h2');
    farms.forEach((f, i) => {
      const s = section(sec, 'Farm ' + (f.label || i + 1), 'farm' + (i + 1));
      s.appendChild(el('p', {html: esc(f.summary || '')}));
      const div = plotDiv(s, 'farm-scene', 560);
      const traces = [];
      const cx = [], cy = [], cz = [];
      for (const u of f.units) {
        cx.push(u.ground[0], u.centre[0], null); cy.push(u.ground[1], u.centre[1], null);
        cz.push(0, u.centre[2], null);
      }
      traces.push({type: 'scatter3d', mode: 'lines', x: cx, y: cy, z: cz, name: 'tethers to the flight centres',
                   line: {color: '#777', width: 2}, meta: {role: 'farm-tethers'}});
      traces.push({type: 'scatter3d', mode: 'markers', x: f.units.map((u) => u.ground[0]),
                   y: f.units.map((u) => u.ground[1]), z: f.units.map(() => 0), name: 'ground stations',
                   marker: {symbol: 'square', size: 4, color: 'black'}, meta: {role: 'ground'}});
      // Each unit's flight ellipse and ground circle, the park's boundary.
      f.units.forEach((u, k) => {
        const c = KITE_COLOURS[k % KITE_COLOURS.length];
        traces.push({type: 'scatter3d', mode: 'lines', x: u.ellipse.x, y: u.ellipse.y, z: u.ellipse.z,
                     showlegend: k === 0, legendgroup: 'ellipse', line: {color: c, width: 3},
                     name: 'flight ellipses (d/2 = ' + num(f.unit_radius, 1) + ' m, θe = ' +
                           num(f.elevation_deg, 1) + '°)',
                     meta: {role: 'unit', unit: k}, hovertemplate: 'unit ' + (k + 1) + '<extra></extra>'});
        traces.push({type: 'scatter3d', mode: 'lines', x: u.circle.x, y: u.circle.y,
                     z: u.circle.x.map(() => 0), showlegend: k === 0, legendgroup: 'circle',
                     name: 'ground circles (d)', line: {color: c, width: 1.5}, hoverinfo: 'skip'});
      });
      traces.push({type: 'scatter3d', mode: 'lines', x: f.park.x, y: f.park.y, z: f.park.x.map(() => 0),
                   name: 'park boundary', line: {color: '#000', width: 2, dash: 'dash'}, hoverinfo: 'skip'});
      newPlot(div, traces, baseLayout({margin: {l: 0, r: 0, t: 10, b: 0},
        scene: {aspectmode: 'data', xaxis: {title: {text: 'x [m] (downwind)'}},
                yaxis: {title: {text: 'y [m]'}}, zaxis: {title: {text: 'z [m]'}}}}), CONFIG);
    });
  }

  // ---- table of contents ----
  function buildToc() {
    const toc = document.getElementById('toc');
    const ul = el('ul');
    for (const h of document.querySelectorAll('#report h2, #report h3')) {
      const s = h.closest('section') || h;
      if (!s.id) s.id = 'h' + Math.random().toString(36).slice(2, 8);
      const li = el('li', {class: h.tagName.toLowerCase()});
      li.appendChild(el('a', {href: '#' + s.id, text: h.textContent}));
      ul.appendChild(li);
    }
    toc.appendChild(ul);
  }

  // ---- self-test (#selftest): move the slider, record what is drawn ----
  async function selftest() {
    await Promise.all(drawn);
    const result = {errors: errors, solutions: [], plots: document.querySelectorAll('.js-plotly-plot').length};
    const tether = (v) => { const t = v.div.data[v.tetherIndex]; return JSON.stringify([t.x, t.y, t.z]); };
    for (const v of views) {
      const d = v.div.data;
      const kites = new Set(d.filter((t) => t.meta && t.meta.role === 'path').map((t) => t.meta.node));
      const before = tether(v);
      const target = Math.floor(v.sol.time.length / 3);
      v.slider.value = String(target);
      v.slider.dispatchEvent(new Event('input'));
      await v.pending;
      const after = tether(v);
      const t = v.div.data[v.tetherIndex];
      // Each segment is drawn as (parent, node, gap): the node's end at 3 k + 1.
      const expected = v.sol.nodes.map((n) => [n.q[0][target], n.q[1][target], n.q[2][target]]);
      const at = expected.every((q, k) => Math.abs(t.x[3 * k + 1] - q[0]) < 1e-9 &&
        Math.abs(t.y[3 * k + 1] - q[1]) < 1e-9 && Math.abs(t.z[3 * k + 1] - q[2]) < 1e-9);
      result.solutions.push({label: v.sol.label, kite_traces: kites.size,
        kites: v.sol.nodes.filter((n) => n.kite).length,
        traces3d: d.filter((x) => x.type === 'scatter3d').length,
        series: (v.sol.panels || []).map((p) => p.quantity),
        slider_index: v.index, tether_moved: before !== after, tether_at_slider: at,
        segments: v.sol.nodes.length,
        // The legend of each group of time series: the names shown (one per line drawn).
        legends: Object.fromEntries(seriesPlots.filter((p) => p.label === v.sol.label).map((p) =>
          [p.group, p.div.data.filter((t) => t.showlegend !== false && t.name).map((t) => t.name)])),
        convergence: convergencePlots.filter((p) => p.label === v.sol.label).map((p) => ({
          off_scale: p.offScale, objective_range: (p.div.layout.yaxis2 || {}).range || null,
          objective_min: Math.min(...p.div.data[3].y.filter((y) => y !== null)),
          objective_max: Math.max(...p.div.data[3].y.filter((y) => y !== null))}))});
    }
    document.body.appendChild(el('pre', {id: 'selftest', text: JSON.stringify(result)}));
  }

  // ---- the page ----
  function main() {
    const host = document.getElementById('interactive');
    if (!host) return;
    const sols = DATA.solutions || [];
    if (DATA.table) renderTable(host, DATA.table);
    sols.forEach((s, i) => renderSolution(host, s, i));
    if (DATA.farms && DATA.farms.length) renderFarms(host, DATA.farms);
    if (DATA.pareto && DATA.pareto.length) renderPareto(host, DATA.pareto, sols);
    if (DATA.powercurves && DATA.powercurves.length) renderPowerCurves(host, DATA.powercurves);
    if (DATA.studies && DATA.studies.length) renderStudies(host, DATA.studies);
    buildToc();
    // #only=ID shows that section alone (the screenshots of scripts/screenshots.sh).
    if (location.hash.startsWith('#only=')) {
      const target = document.getElementById(location.hash.slice(6));
      if (target) {
        document.body.classList.add('only');
        for (let n = target; n && n.id !== 'report'; n = n.parentElement)
          for (const sib of n.parentElement.children) if (sib !== n) sib.style.display = 'none';
        window.scrollTo(0, 0);
        for (const d of target.querySelectorAll('.js-plotly-plot')) Plotly.Plots.resize(d);
      }
    }
    if (location.hash === '#selftest')
      selftest().catch((e) => {
        errors.push(String(e && e.stack ? e.stack : e));
        document.body.appendChild(el('pre', {id: 'selftest', text: JSON.stringify({errors: errors})}));
      });
  }
  try {
    main();
  } catch (e) {
    errors.push(String(e && e.stack ? e.stack : e));
    console.error(e);
    if (location.hash === '#selftest')
      document.body.appendChild(el('pre', {id: 'selftest', text: JSON.stringify({errors: errors})}));
  }
})();
