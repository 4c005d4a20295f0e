// Small linear algebra for the quality block: a 3x3 symmetric eigen-decomposition
// (Jacobi rotations) and helpers over row-major 4x4 matrices as the server sends them.

/** Eigenvalues (descending) and unit eigenvectors (columns) of a symmetric 3x3 matrix. */
export function symmetricEigen3(m) {
  const a = m.map((r) => r.slice());
  const v = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  for (let sweep = 0; sweep < 50; ++sweep) {
    const off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2;
    if (off < 1e-30) break;
    for (let p = 0; p < 2; ++p) {
      for (let q = p + 1; q < 3; ++q) {
        if (Math.abs(a[p][q]) < 1e-300) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1), s = t * c;
        for (let k = 0; k < 3; ++k) {  // A <- A J
          const akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < 3; ++k) {  // A <- J^T A
          const apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (let k = 0; k < 3; ++k) {
          const vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  const order = [0, 1, 2].sort((i, j) => a[j][j] - a[i][i]);
  return {
    values: order.map((i) => a[i][i]),
    vectors: order.map((i) => [v[0][i], v[1][i], v[2][i]]),
  };
}

/** The 3x3 position block of a 6x6 covariance; null (unbounded) entries become `big`. */
export function positionBlock(cov, big) {
  const out = [];
  for (let i = 0; i < 3; ++i) {
    out.push([]);
    for (let j = 0; j < 3; ++j) {
      const x = cov && cov[i] ? cov[i][j] : null;
      out[i].push(x === null || x === undefined || !isFinite(x) ? (i === j ? big : 0) : x);
    }
  }
  return out;
}

/** Row-major 4x4 times a point. */
export function transformPoint(m, p) {
  return [0, 1, 2].map((r) => m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3]);
}

export function distance(a, b) {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}
