// The provenance page of a map package: what it was built from and, when the package
// records its georeferencing, the ground control residuals as a table and two plots
// (3-D residual and leave-one-out per point; horizontal residual vectors).
import { getJson } from './api.js';

const $ = (id) => document.getElementById(id);
const SVG = 'http://www.w3.org/2000/svg';

function fixed(x, digits) {
  return x === null || x === undefined || !isFinite(x) ? '–' : Number(x).toFixed(digits);
}

function kv(dl, pairs) {
  for (const [k, v] of pairs) {
    const dt = document.createElement('dt'), dd = document.createElement('dd');
    dt.textContent = k;
    dd.textContent = v;
    dl.append(dt, dd);
  }
}

function el(name, attrs, text) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function cell(tr, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  tr.append(td);
}

function barPlot(svg, points) {
  const W = +svg.getAttribute('width'), H = +svg.getAttribute('height');
  const m = { l: 48, r: 10, t: 20, b: 40 };
  const max = Math.max(1e-3, ...points.map((p) => Math.max(p.d3d || 0, p.loo_d3d || 0))) * 1.1;
  const y = (v) => H - m.b - ((H - m.t - m.b) * v) / max;
  const step = (W - m.l - m.r) / Math.max(1, points.length);
  svg.append(el('text', { x: m.l, y: 14, fill: '#9ab', 'font-size': 12 }, '3-D residual (bars) and leave-one-out (dots), m'));
  for (let k = 0; k <= 4; ++k) {
    const v = (max * k) / 4;
    svg.append(el('line', { x1: m.l, x2: W - m.r, y1: y(v), y2: y(v), stroke: '#333' }));
    svg.append(el('text', { x: m.l - 4, y: y(v) + 4, fill: '#889', 'font-size': 10, 'text-anchor': 'end' }, v.toFixed(3)));
  }
  points.forEach((p, i) => {
    const x = m.l + i * step;
    const color = p.role === 'control' ? '#4fc3f7' : '#ffb74d';
    svg.append(el('rect', { class: 'bar', x: x + step * 0.15, width: step * 0.7, y: y(p.d3d || 0),
                            height: Math.max(0, y(0) - y(p.d3d || 0)), fill: color }));
    if (p.loo_d3d !== null && p.loo_d3d !== undefined) {
      svg.append(el('circle', { cx: x + step / 2, cy: y(p.loo_d3d), r: 3, fill: '#fff' }));
    }
    svg.append(el('text', { x: x + step / 2, y: H - m.b + 14, fill: '#aab', 'font-size': 10,
                            'text-anchor': 'middle' }, p.id));
  });
}

function vectorPlot(svg, points) {
  const W = +svg.getAttribute('width'), H = +svg.getAttribute('height');
  const cx = W / 2, cy = H / 2 + 8, R = Math.min(W, H) / 2 - 24;
  const max = Math.max(1e-3, ...points.map((p) => Math.hypot(p.dE || 0, p.dN || 0))) * 1.1;
  svg.append(el('text', { x: 8, y: 14, fill: '#9ab', 'font-size': 12 }, `horizontal residuals (circle ${max.toFixed(3)} m)`));
  svg.append(el('circle', { cx, cy, r: R, fill: 'none', stroke: '#333' }));
  svg.append(el('line', { x1: cx - R, x2: cx + R, y1: cy, y2: cy, stroke: '#333' }));
  svg.append(el('line', { x1: cx, x2: cx, y1: cy - R, y2: cy + R, stroke: '#333' }));
  svg.append(el('text', { x: cx + 3, y: cy - R - 3, fill: '#889', 'font-size': 10 }, 'N'));
  svg.append(el('text', { x: cx + R + 3, y: cy + 4, fill: '#889', 'font-size': 10 }, 'E'));
  for (const p of points) {
    const x = cx + (R * (p.dE || 0)) / max, yv = cy - (R * (p.dN || 0)) / max;
    svg.append(el('line', { x1: cx, y1: cy, x2: x, y2: yv, stroke: p.role === 'control' ? '#4fc3f7' : '#ffb74d' }));
    svg.append(el('text', { x: x + 3, y: yv - 3, fill: '#aab', 'font-size': 9 }, p.id));
  }
}

async function main() {
  const name = new URLSearchParams(location.search).get('map');
  let map = name;
  if (!map) map = ((await getJson('/v1/maps')).maps[0] || {}).name;
  if (!map) throw new Error('this server has no map loaded');
  const d = await getJson('/v1/maps/' + encodeURIComponent(map) + '/provenance');
  $('title').textContent = `Map ${d.map}: provenance`;
  const prov = d.provenance || {};
  const crs = d.crs || {};
  kv($('package'), [
    ['Version', d.map_version],
    ['CRS', [crs.code, crs.name].filter(Boolean).join(' ') || '–'],
    ['Origin', (d.origin || []).map((v) => fixed(v, 3)).join(', ')],
    ['Built by', prov.tool || '–'],
    ['Created', prov.created_utc || '–'],
  ]);
  const tbody = $('inputs').querySelector('tbody');
  for (const i of prov.inputs || []) {
    const tr = document.createElement('tr');
    cell(tr, i.file || i.path || '–');
    cell(tr, i.format || '–');
    cell(tr, String(i.points ?? i.poses ?? '–'));
    cell(tr, String(i.size ?? i.bytes ?? '–'));
    tbody.append(tr);
  }
  const g = prov.georef;
  const rms = d.georef_rms || {};
  if (g) {
    const t = g.T_grid_map || {};
    kv($('georef'), [
      ['Model', g.model || '–'],
      ['Control file', g.gcps_file || '–'],
      ['Scale', t.scale !== undefined ? `${fixed(t.scale, 9)} (${fixed(t.scale_ppm, 1)} ppm)` : '–'],
      ['RMS 3-D', fixed(rms.fit_3d, 4) + ' m'],
      ['RMS horiz. / vert.', `${fixed(rms.fit_horizontal, 4)} / ${fixed(rms.fit_vertical, 4)} m`],
      ['Leave-one-out', fixed(rms.leave_one_out_3d, 4) + ' m'],
      ['Check points', rms.check_3d !== null && rms.check_3d !== undefined ? fixed(rms.check_3d, 4) + ' m' : 'none'],
    ]);
  } else {
    kv($('georef'), [['Georeferencing', 'not recorded in this package (pack with --georef-report)']]);
  }
  const rows = $('gcp-table').querySelector('tbody');
  for (const p of d.control_points) {
    const tr = document.createElement('tr');
    const cls = p.role === 'control' ? '' : p.role;
    cell(tr, p.id);
    cell(tr, p.role, cls);
    for (const k of ['dE', 'dN', 'dH', 'd3d', 'loo_d3d']) cell(tr, fixed(p[k], 4), cls);
    rows.append(tr);
  }
  if (d.control_points.length) {
    barPlot($('gcp-plot'), d.control_points);
    vectorPlot($('gcp-vectors'), d.control_points);
  }
  $('status').textContent = d.control_points.length
    ? `${d.control_points.length} control points.`
    : 'This package records no ground control residuals.';
  document.body.dataset.state = 'ready';
}

main().catch((e) => {
  $('status').textContent = String(e.message || e);
  $('status').classList.add('error');
  document.body.dataset.state = 'error';
});
