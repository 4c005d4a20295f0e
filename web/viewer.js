// The viewer page: map list, the chosen map in 3-D, upload and localize a scan, the
// result (pose, quality, hypotheses) beside the view. State for tests and tools is kept
// in window.aditState; body[data-state] is loading | ready | localizing | done | error.
import { ApiError, decodeScan, getCloud, getJson, postForm, setToken } from './api.js';
import { distance } from './linalg.js';
import { MapScene, heightColor, hypothesisColors } from './scene.js';

const $ = (id) => document.getElementById(id);
const state = (window.aditState = { maps: [], map: null, mapPoints: 0, result: null, error: null,
                                    runs: 0 });
const SCAN_POINTS = 150000;

const scene = new MapScene($('view'), $('labels'));
window.aditScene = scene;

function setState(s) {
  document.body.dataset.state = s;
}

function status(text, isError = false) {
  $('status').textContent = text;
  $('status').classList.toggle('error', isError);
}

function fail(e) {
  state.error = String(e.message || e);
  if (e instanceof ApiError && e.status === 401) $('token-box').hidden = false;
  status(state.error, true);
  setState('error');
}

function kv(dl, pairs) {
  dl.textContent = '';
  for (const [k, v] of pairs) {
    const dt = document.createElement('dt'), dd = document.createElement('dd');
    dt.textContent = k;
    dd.textContent = v;
    dl.append(dt, dd);
  }
}

function fixed(x, digits) {
  return x === null || x === undefined || !isFinite(x) ? '–' : Number(x).toFixed(digits);
}

function crsName(info) {
  const c = info && info.crs;
  if (!c) return 'map frame';
  if (typeof c === 'string') return c;
  return [c.code, c.name].filter(Boolean).join(' ');
}

function drawLegend(zmin, zmax, origin) {
  const bar = $('legend-bar'), ctx = bar.getContext('2d'), c = [0, 0, 0];
  for (let x = 0; x < bar.width; ++x) {
    heightColor(x / (bar.width - 1), c);
    ctx.fillStyle = `rgb(${c.map((v) => Math.round(v * 255)).join(',')})`;
    ctx.fillRect(x, 0, 1, bar.height);
  }
  $('legend-min').textContent = fixed(zmin + origin[2], 1) + ' m';
  $('legend-max').textContent = fixed(zmax + origin[2], 1) + ' m';
}

async function loadMaps() {
  const { maps } = await getJson('/v1/maps');
  state.maps = maps;
  const select = $('map-select');
  select.textContent = '';
  for (const m of maps) {
    const o = document.createElement('option');
    o.value = m.name;
    o.textContent = `${m.name} (${m.version})`;
    select.append(o);
  }
  if (!maps.length) throw new Error('this server has no map loaded');
  const wanted = new URLSearchParams(location.search).get('map');
  select.value = maps.some((m) => m.name === wanted) ? wanted : maps[0].name;
  await selectMap(select.value);
}

async function selectMap(name) {
  setState('loading');
  status(`Loading map ${name}…`);
  $('result').hidden = true;
  state.result = null;
  const info = state.maps.find((m) => m.name === name);
  state.map = info;
  $('provenance-link').href = '/ui/provenance.html?map=' + encodeURIComponent(name);
  const cloud = await getCloud('/v1/maps/' + encodeURIComponent(name) + '/cloud');
  state.origin = cloud.origin;
  state.mapPoints = cloud.count;
  const { zmin, zmax } = scene.setMap(cloud);
  drawLegend(zmin, zmax, cloud.origin);
  const counts = info.counts || {};
  kv($('map-info'), [
    ['CRS', crsName(info)],
    ['Origin', cloud.origin.map((v) => v.toFixed(1)).join(', ')],
    ['Points', `${cloud.count.toLocaleString()} shown of ${cloud.total.toLocaleString()}`],
    ['Heights', `${fixed(zmin + cloud.origin[2], 1)} to ${fixed(zmax + cloud.origin[2], 1)} m`],
    ['Zones', String((info.zones || []).length)],
    ['Package', info.file_size ? `${(info.file_size / 1048576).toFixed(1)} MiB, ${counts.viewpoints ?? 0} viewpoints` : '–'],
  ]);
  status(`Map ${name} ready: drop a scan to localize it.`);
  setState('ready');
}

function splitFiles(files) {
  let scan = null, trajectory = null;
  for (const f of files) {
    if (/\.(tum|traj)$/i.test(f.name) || /trajectory.*\.txt$/i.test(f.name)) trajectory = f;
    else if (!scan) scan = f;
  }
  return { scan, trajectory };
}

async function localize(files) {
  const { scan, trajectory } = splitFiles(files);
  if (!scan) return fail(new Error('no scan file among the files given'));
  if (!state.map) return fail(new Error('no map is loaded'));
  setState('localizing');
  $('result').hidden = true;
  status(`Localizing ${scan.name}${trajectory ? ' with ' + trajectory.name : ''} against ${state.map.name}…`);
  const form = new FormData();
  form.append('scan', scan, scan.name);
  if (trajectory) form.append('trajectory', trajectory, trajectory.name);
  const options = {};
  if ($('opt-gravity').checked) options.gravity_aligned = true;
  form.append('options', new Blob([JSON.stringify(options)], { type: 'application/json' }));
  const t0 = performance.now();
  try {
    const [result, cloud] = await Promise.all([
      postForm('/v1/maps/' + encodeURIComponent(state.map.name) + '/localize', form),
      decodeScan(scan, SCAN_POINTS).catch(() => null),
    ]);
    state.result = result;
    state.runs += 1;
    state.scanPoints = cloud ? cloud.count : 0;
    state.scanCloud = cloud;
    scene.showResult(result, cloud, $('opt-alternatives').checked);
    showResult(result, scan.name, performance.now() - t0);
    $('view-scan').disabled = false;
    status(result.localized ? `Localized ${scan.name}.` : `${scan.name}: not localized (${result.reason}).`);
    setState('done');
  } catch (e) {
    fail(e);
  }
}

function showResult(r, name, ms) {
  const box = $('result');
  box.hidden = false;
  box.dataset.state = r.localized ? 'localized' : r.reason || 'not_localized';
  const verdict = $('verdict');
  verdict.textContent = r.localized ? 'localized' : r.reason || 'not localized';
  verdict.className = 'badge ' + (r.localized ? 'ok' : r.reason === 'ambiguous' ? 'amb' : 'no');
  $('result-detail').textContent = `${name} against ${r.map} (${r.map_version})` + (r.detail ? ` — ${r.detail}` : '');
  const p = r.pose_crs;
  $('pose-title').textContent = r.localized ? 'Pose (grid)' : 'Best candidate (grid), not accepted';
  const set = (id, text, value) => {
    $(id).textContent = text;
    if (value !== undefined) $(id).dataset.value = String(value);
    else delete $(id).dataset.value;
  };
  set('pose-crs', p ? p.crs : '–');
  set('pose-e', p ? fixed(p.easting, 3) + ' m' : '–', p ? p.easting : undefined);
  set('pose-n', p ? fixed(p.northing, 3) + ' m' : '–', p ? p.northing : undefined);
  set('pose-h', p ? fixed(p.height, 3) + ' m' + (p.height_datum ? ` (${p.height_datum})` : '') : '–',
      p ? p.height : undefined);
  set('pose-heading', p ? `${fixed(p.heading_grid_deg, 2)}° grid, ${fixed(p.heading_true_deg, 2)}° true` : '–');
  set('pose-geo', p ? `${fixed(p.latitude, 7)}, ${fixed(p.longitude, 7)}` : '–');
  const q = r.quality || {};
  const cov = q.covariance || [];
  const sd = (i, f) => (cov[i] && cov[i][i] !== null && isFinite(cov[i][i]) ? fixed(Math.sqrt(cov[i][i]) * f, 3) : '∞');
  set('q-rmse', fixed(q.inlier_rmse_m, 4) + ' m', q.inlier_rmse_m);
  set('q-fitness', fixed(q.fitness, 3));
  set('q-inliers', q.inliers !== undefined ? String(q.inliers) : '–');
  set('q-sigma-pos', cov.length ? `x ${sd(0, 1)}, y ${sd(1, 1)}, z ${sd(2, 1)} m` : '–');
  const deg = 180 / Math.PI;
  set('q-sigma-rot', cov.length ? `r ${sd(3, deg)}, p ${sd(4, deg)}, y ${sd(5, deg)} °` : '–');
  const degenerate = q.degenerate_directions || [];
  set('q-degenerate', degenerate.length ? degenerate.join(', ') : 'none');
  const e = scene.ellipsoid && r.localized ? scene.ellipsoid : null;
  set('q-ellipsoid', e ? `1σ axes ${e.sigma.map((s) => fixed(s, 3)).join(' / ')} m, drawn ×${e.magnify}` : '–');
  set('q-ambiguity', r.ambiguity_ratio !== undefined ? `ratio ${fixed(r.ambiguity_ratio, 3)} (2nd / 1st score)` : '–');
  set('q-time', fixed((r.timing_ms || {}).total, 0) + ` ms server, ${fixed(ms, 0)} ms in all`);
  const tbody = $('hypotheses').querySelector('tbody');
  tbody.textContent = '';
  const colors = hypothesisColors(r);
  const best = (r.hypotheses || [])[0];
  (r.hypotheses || []).forEach((h, i) => {
    const tr = document.createElement('tr');
    const sw = `<span class="swatch" style="background:#${colors[i].toString(16).padStart(6, '0')}"></span>`;
    const dist = best ? distance(h.pose_map.position, best.pose_map.position) : 0;
    tr.innerHTML = `<td>${sw}</td><td>${h.rank}</td><td>${fixed(h.score, 3)}</td><td>${fixed(h.fitness, 3)}</td>` +
                   `<td>${fixed(h.inlier_rmse_m, 3)}</td><td>${fixed(dist, 1)}</td>`;
    tbody.append(tr);
  });
  const traj = r.trajectory_crs || [];
  $('trajectory-info').textContent = traj.length
    ? `Trajectory: ${traj.length} poses drawn (white); latest at E ${fixed(r.pose_latest_crs.pose_crs.easting, 2)}, N ${fixed(r.pose_latest_crs.pose_crs.northing, 2)}.`
    : 'No trajectory sent: drop a .tum file with the scan to see it.';
}

function readout(ev) {
  if (!state.origin) return;
  const p = scene.pick(ev.clientX, ev.clientY);
  if (!p) {
    $('readout').textContent = '\u00a0';
    return;
  }
  const g = p.map((v, i) => v + state.origin[i]);
  $('readout').textContent = `E ${g[0].toFixed(2)}  N ${g[1].toFixed(2)}  H ${g[2].toFixed(2)}  (${crsName(state.map)})`;
}

function wire() {
  const drop = $('drop-zone');
  for (const target of [drop, $('view')]) {
    target.addEventListener('dragover', (e) => {
      e.preventDefault();
      drop.classList.add('over');
    });
    target.addEventListener('dragleave', () => drop.classList.remove('over'));
    target.addEventListener('drop', (e) => {
      e.preventDefault();
      drop.classList.remove('over');
      if (e.dataTransfer.files.length) localize([...e.dataTransfer.files]);
    });
  }
  $('scan-input').addEventListener('change', (e) => {
    if (e.target.files.length) localize([...e.target.files]);
    e.target.value = '';
  });
  $('map-select').addEventListener('change', (e) => selectMap(e.target.value).catch(fail));
  $('mode-orbit').addEventListener('click', () => {
    scene.useOrbit();
    $('mode-orbit').classList.add('on');
    $('mode-fly').classList.remove('on');
    $('controls-help').textContent = 'Orbit: drag to rotate, right-drag to pan, wheel to zoom.';
  });
  $('mode-fly').addEventListener('click', () => {
    scene.useFly();
    $('mode-fly').classList.add('on');
    $('mode-orbit').classList.remove('on');
    $('controls-help').textContent = 'Fly: W/S forward/back, A/D left/right, R/F up/down, Q/E roll, drag to look; shift slows.';
  });
  $('view-map').addEventListener('click', () => scene.viewWholeMap());
  $('view-scan').addEventListener('click', () => {
    const r = state.result;
    const p = r && (r.pose_map || (r.hypotheses[0] || {}).pose_map);
    if (p) scene.lookAt(p.position, 80);
  });
  $('opt-alternatives').addEventListener('change', (e) => {
    if (state.result) scene.showResult(state.result, state.scanCloud, e.target.checked, false);
  });
  $('point-size').addEventListener('input', (e) => scene.setPointSize(Number(e.target.value)));
  let pending = null;
  $('view').addEventListener('mousemove', (ev) => {
    if (pending) return;
    pending = requestAnimationFrame(() => {
      pending = null;
      readout(ev);
    });
  });
  $('token-save').addEventListener('click', () => {
    setToken($('token-input').value.trim());
    $('token-box').hidden = true;
    state.error = null;
    setState('loading');
    status('Loading…');
    loadMaps().catch(fail);
  });
}

wire();
loadMaps().catch(fail);
