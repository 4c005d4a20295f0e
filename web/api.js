// The server's API as the page uses it: same origin only, bearer token from this tab's
// session storage when the server asks for one, and the binary cloud format of
// GET /v1/maps/{map}/cloud and POST /v1/decode (server/map_cloud.hpp).

const TOKEN_KEY = 'adit-token';

export class ApiError extends Error {
  constructor(status, detail) {
    super(detail);
    this.status = status;
  }
}

export function setToken(token) {
  if (token) sessionStorage.setItem(TOKEN_KEY, token);
  else sessionStorage.removeItem(TOKEN_KEY);
}

async function request(path, init = {}) {
  const headers = new Headers(init.headers || {});
  const token = sessionStorage.getItem(TOKEN_KEY);
  if (token) headers.set('Authorization', 'Bearer ' + token);
  const res = await fetch(path, { ...init, headers, credentials: 'omit', cache: 'no-store' });
  if (!res.ok) {
    let detail = res.status + ' ' + res.statusText;
    try {
      const problem = await res.json();
      if (problem.detail) detail = problem.detail;
    } catch (e) { /* not problem+json */ }
    throw new ApiError(res.status, detail);
  }
  return res;
}

export async function getJson(path) {
  return (await request(path)).json();
}

export async function postForm(path, form) {
  return (await request(path, { method: 'POST', body: form })).json();
}

/** Parses application/x-adit-cloud: {origin: [E, N, H] (double), total, positions}. */
export function parseCloud(buffer) {
  if (buffer.byteLength < 40) throw new Error('cloud: shorter than its 40-byte header');
  const magic = new TextDecoder().decode(new Uint8Array(buffer, 0, 8));
  if (magic !== 'ADITPTS1') throw new Error('cloud: bad magic ' + JSON.stringify(magic));
  const view = new DataView(buffer);
  const count = view.getUint32(8, true);
  const total = view.getUint32(12, true);
  const origin = [view.getFloat64(16, true), view.getFloat64(24, true), view.getFloat64(32, true)];
  if (buffer.byteLength !== 40 + 12 * count) throw new Error('cloud: size disagrees with count');
  return { origin, total, count, positions: new Float32Array(buffer, 40, 3 * count) };
}

export async function getCloud(path) {
  return parseCloud(await (await request(path)).arrayBuffer());
}

export async function decodeScan(file, maxPoints) {
  const res = await request('/v1/decode?max_points=' + maxPoints, {
    method: 'POST',
    headers: { 'Content-Type': 'application/octet-stream' },
    body: file,
  });
  return parseCloud(await res.arrayBuffer());
}
