#!/usr/bin/python3
"""Real localization queries with an independent ground truth: pieces of the Jinchuan mine
recording, each with its own locally refined pose in the Jinchuan map.

Why: the simulated benchmark cannot show how Adit does on a real SLAM cloud against a real
map. The shared data (../shared/data/real/jinchuan_mine, see its README) holds one handheld
recording, the map it belongs to and one global recording -> map transform. That transform
is good globally but a SLAM cloud bends, so every piece gets its own truth here, from
Open3D (none of Adit's code is used):

1. centres: a seeded shuffle of the 2 m voxel centroids (voxels of >= 20 points, so stray
   points make none) of the recording in the map frame (reference transform), none
   horizontally closer than --spacing (4 m) to an earlier candidate;
2. crop: the recording's points within horizontal distance L/2 of the centre (map frame,
   z up, after the reference transform; no limit in z), L drawn per piece from --lengths;
   dropped when it has fewer than --min-points points, or when it reaches into a region of
   the other split (so no recording point is in a calibration and a held-out piece);
3. truth: point-to-plane ICP of the piece against the map (map normals: hybrid search
   1.0 m / 30 neighbours, exact KD tree) from the reference transform, max correspondence
   1.0, 0.5, 0.25 m; again from 4 seeded perturbed starts (0.5 m, 2 deg about the piece
   centroid); kept only if all 5 answers agree pairwise within 5 cm (at the piece centroid)
   and 0.5 deg. Generalized ICP from the reference is run as a second method and its gap
   recorded (not a filter);
4. frame: T_piece_recording = a random yaw (uniform 0-360 deg) about the recording's z,
   around the crop centre, which becomes the piece's origin (plus an optional random
   horizontal --shift-m); the recording's ~8.5 deg tilt to the map stays, so the queries
   are 6-DoF. Truth T_map_piece = T_map_recording_refined * inverse(T_piece_recording);
5. regions: quartiles r0..r3 of the voxel centroids along the recording's longer horizontal
   axis (x) in the map frame; the recording covers only the map's west end, so a grid over
   the whole map would leave regions empty. --held-out (default r2,r3, the east half) names
   the regions kept out of calibration; a piece's region is its centre's.

Writes --out/pieces/<id>.pcd (binary x y z float32, piece frame) and --out/manifest.json
(what adit-bench-localize reads: map_origin, sensors, sections[id, cloud, trajectory,
in_map, T_map_scan, ...], plus per piece its fit, region and split, and the dropped
candidates). --cut-spec writes every piece's crop without point data, so that a test can
re-cut it from the recording; --test-spec writes --test-count calibration pieces of
--test-lengths drawn apart (own random stream) in the same format. Deterministic for a given
seed: Open3D runs on one thread (OMP_NUM_THREADS=1 unless set), voxels are computed in numpy
and every random draw comes from seeded numpy generators.
"""
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import pathlib  # noqa: E402
import shlex  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import open3d as o3d  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
DATA_DIR = HERE.parents[2] / "shared/data/real"
MAP = "jinchuan_mine/21_all_25_all.pcd"
RECORDING = "jinchuan_mine/2025-04-21-11-04-46.pcd"
REFERENCE = "jinchuan_mine/T_map_recording_2025-04-21.txt"
SCHEDULE_M = (1.0, 0.5, 0.25)
CROP_RULE = ("q = T_map_recording_crop * p for every recording point p (float32 file values "
             "widened to float64), c = centre_map; keep p if (q_x - c_x)^2 + (q_y - c_y)^2 "
             "<= radius_m^2 (no limit in z); keep the recording's point order; piece point = "
             "T_piece_recording * p, stored as float32")


def parse_args(argv):
    p = argparse.ArgumentParser(
        description="Cut seeded query pieces from the Jinchuan recording, refine a per-piece "
        "ground truth in the Jinchuan map with Open3D ICP and write them as a manifest that "
        "adit-bench-localize reads (map frame = the map PCD's own coordinates, map_origin 0).",
        epilog="Example: /usr/bin/python3 bench/real/jinchuan_pieces.py --out bench/work/jinchuan "
        "--cut-spec bench/work/jinchuan/cut_spec.json --test-spec tests/data/jinchuan_pieces.json")
    p.add_argument("--data", type=pathlib.Path, default=DATA_DIR,
                   help="the shared real-data folder holding jinchuan_mine/ (default %(default)s)")
    p.add_argument("--out", type=pathlib.Path, default=pathlib.Path("bench/work/jinchuan"),
                   help="output folder: manifest.json and pieces/*.pcd (default %(default)s)")
    p.add_argument("--cut-spec", type=pathlib.Path,
                   help="also write the crop spec of every kept piece (JSON, no point data)")
    p.add_argument("--test-spec", type=pathlib.Path,
                   help="also write a crop spec of --test-count calibration pieces whose length "
                   "is within --test-lengths (for a test that re-cuts them)")
    p.add_argument("--test-count", type=int, default=4, help="pieces in --test-spec (default 4)")
    p.add_argument("--test-lengths", default="16..24",
                   help="length range of --test-spec pieces, m (default %(default)s)")
    p.add_argument("--count", type=int, default=24, help="pieces to keep (default 24)")
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument("--lengths", default="10..30",
                   help="piece length range MIN..MAX, m, drawn uniformly per piece; the crop "
                   "radius is half of it (default %(default)s)")
    p.add_argument("--spacing", type=float, default=4.0,
                   help="least horizontal distance between candidate centres, m (default 4: "
                   "the recording holds only ~200-250 m of drift; 8 m leaves ~19 candidates, "
                   "fewer once pieces that straddle the two splits are dropped)")
    p.add_argument("--voxel-min-points", type=int, default=20,
                   help="a 2 m voxel makes a candidate centre only with this many recording "
                   "points (default 20)")
    p.add_argument("--min-points", type=int, default=2000,
                   help="drop pieces with fewer points (default 2000)")
    p.add_argument("--normal-radius", type=float, default=1.0,
                   help="map normal search radius, m (default 1.0)")
    p.add_argument("--perturb-m", type=float, default=0.5,
                   help="translation of each perturbed ICP start, m (default 0.5)")
    p.add_argument("--perturb-deg", type=float, default=2.0,
                   help="rotation of each perturbed ICP start, deg (default 2)")
    p.add_argument("--starts", type=int, default=4, help="perturbed ICP starts (default 4)")
    p.add_argument("--agree-m", type=float, default=0.05,
                   help="largest pairwise disagreement of the ICP answers at the piece centroid, "
                   "m (default 0.05)")
    p.add_argument("--agree-deg", type=float, default=0.5,
                   help="largest pairwise rotation disagreement, deg (default 0.5)")
    p.add_argument("--shift-m", type=float, default=0.0,
                   help="random horizontal offset of the piece origin from the crop centre, m "
                   "(default 0: the origin sits in the piece, as a sensor in its scan; the bench "
                   "measures translation errors and centres its prior at the origin)")
    p.add_argument("--held-out", default="r2,r3",
                   help="regions kept out of calibration, of r0..r3 (default %(default)s: the "
                   "east half; pieces are up to 30 m long and a region only ~15-25 m wide, so "
                   "alternate regions would leave no piece inside one split)")
    p.add_argument("--shared-splits", action="store_true",
                   help="keep pieces that reach into a region of the other split (by default "
                   "they are dropped, so no recording point is in both a calibration and a "
                   "held-out piece)")
    p.add_argument("--range-sigma", type=float, default=0.03,
                   help="range_sigma_m of the handheld sensor in the manifest (default 0.03)")
    return p.parse_args(argv)


def parse_range(text):
    lo, hi = (float(v) for v in text.split(".."))
    if not 0 < lo <= hi:
        raise SystemExit(f"bad range '{text}' (want MIN..MAX, 0 < MIN <= MAX)")
    return lo, hi


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def read_points(path):
    cloud = o3d.io.read_point_cloud(str(path))
    pts = np.asarray(cloud.points, dtype=np.float64)
    if len(pts) == 0:
        raise SystemExit(f"{path}: no points read")
    return pts


def apply(T, pts):
    return pts @ T[:3, :3].T + T[:3, 3]


def to_cloud(pts):
    return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))


def rotation(axis, angle_rad):
    axis = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle_rad) * K + (1 - math.cos(angle_rad)) * K @ K


def rigid(R=np.eye(3), t=np.zeros(3)):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def angle_deg(R):
    return math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2))))


def pose_gap(Ta, Tb, at):
    """Displacement (m) at point `at` and rotation angle (deg) between two poses."""
    return (float(np.linalg.norm(apply(Ta, at[None])[0] - apply(Tb, at[None])[0])),
            angle_deg(Ta[:3, :3].T @ Tb[:3, :3]))


def voxel_centroids(pts, size, min_points):
    """Centroids of the voxels holding at least min_points points (stray points make no
    centres), sorted by voxel key (deterministic)."""
    keys = np.floor(pts / size).astype(np.int64)
    _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    sums = np.zeros((len(counts), 3))
    np.add.at(sums, inverse, pts)
    return (sums / counts[:, None])[counts >= min_points]


def map_with_normals(map_pts, radius):
    cloud = to_cloud(map_pts)
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=radius, max_nn=30))
    return cloud


def map_patch(map_cloud, map_pts, centre, radius):
    """The map's points (with their normals) within horizontal distance `radius`."""
    idx = np.flatnonzero(np.sum((map_pts[:, :2] - centre[:2]) ** 2, axis=1) <= radius ** 2)
    return map_cloud.select_by_index(idx.tolist())


def crop_mask(rec_crop, centre_map, radius):
    return np.sum((rec_crop[:, :2] - centre_map[:2]) ** 2, axis=1) <= radius ** 2


def refine(source, target, init, generalized=False):
    """Point-to-plane (or generalized) ICP with a shrinking max-correspondence schedule."""
    reg = o3d.pipelines.registration
    T = init
    crit = reg.ICPConvergenceCriteria(relative_fitness=1e-7, relative_rmse=1e-7,
                                      max_iteration=60)
    for d in SCHEDULE_M:
        if generalized:
            T = reg.registration_generalized_icp(
                source, target, d, T, reg.TransformationEstimationForGeneralizedICP(),
                crit).transformation
        else:
            T = reg.registration_icp(source, target, d, T,
                                     reg.TransformationEstimationPointToPlane(),
                                     crit).transformation
    return np.array(T)


def perturbed_start(rng, T_ref, pivot_map, dt_m, dr_deg):
    """T_ref moved by dt_m in a random direction and turned dr_deg about a random axis
    through `pivot_map` (map frame)."""
    R = rotation(rng.normal(size=3), math.radians(dr_deg))
    d = rng.normal(size=3)
    t = pivot_map - R @ pivot_map + dt_m * d / np.linalg.norm(d)
    return rigid(R, t) @ T_ref


def largest_disagreement(poses, at, tol_m, tol_deg):
    """(m, deg, i, j) of the pair of poses farthest apart relative to the tolerances."""
    worst, score = (0.0, 0.0, 0, 0), -1.0
    for i in range(len(poses)):
        for j in range(i + 1, len(poses)):
            dt, dr = pose_gap(poses[i], poses[j], at)
            if max(dt / tol_m, dr / tol_deg) > score:
                worst, score = (dt, dr, i, j), max(dt / tol_m, dr / tol_deg)
    return worst


def plane_fit(piece_map, map_pts, normals, nns, max_d):
    """Median point-to-plane residual (m) of the points whose nearest map point (exact
    nearest neighbour) lies within max_d (ICP's inliers at max_d), and the smallest
    eigenvalue of those map normals' mean n n^T: near 0 when one translation is barely
    constrained (a straight, smooth drift), 1/3 when every direction is."""
    idx, d2 = nns.knn_search(o3d.core.Tensor(piece_map), 1)
    idx, d2 = idx.numpy().ravel(), d2.numpy().ravel()
    inl = d2 <= max_d ** 2
    if not inl.any():
        return float("nan"), 0.0
    n = normals[idx[inl]]
    p2p = np.abs(np.sum(n * (piece_map[inl] - map_pts[idx[inl]]), axis=1))
    return float(np.median(p2p)), float(np.linalg.eigvalsh(n.T @ n / len(n))[0])


def piece_frame(rng, centre_rec, shift_m):
    """T_piece_recording: random yaw about the recording's z around the crop centre, which
    becomes the origin (plus a random horizontal shift up to shift_m)."""
    yaw = rng.uniform(0.0, 2 * math.pi)
    a, r = rng.uniform(0.0, 2 * math.pi), shift_m * math.sqrt(rng.uniform())
    R = rotation([0, 0, 1], yaw)
    return rigid(R, -R @ centre_rec + np.array([r * math.cos(a), r * math.sin(a), 0.0])), yaw


def region_bounds(centres_map):
    """Quartiles along the longer horizontal axis (by 5-95% spread) of the voxel centroids."""
    spread = np.percentile(centres_map[:, :2], 95, axis=0) - np.percentile(
        centres_map[:, :2], 5, axis=0)
    axis = int(np.argmax(spread))
    return axis, [float(v) for v in np.percentile(centres_map[:, axis], [25, 50, 75])]


def region_of(centre_map, axis, bounds):
    return "r" + str(int(np.searchsorted(bounds, centre_map[axis], side="right")))


def extent_along_drift(piece_map):
    """Length (m) of the piece along its main horizontal direction, 1st-99th percentile."""
    xy = piece_map[:, :2] - piece_map[:, :2].mean(axis=0)
    _, vecs = np.linalg.eigh(xy.T @ xy)
    s = xy @ vecs[:, -1]
    return float(np.percentile(s, 99) - np.percentile(s, 1))


def write_pcd(path, pts):
    n = len(pts)
    header = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\n"
              "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %d\nHEIGHT 1\n"
              "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA binary\n" % (n, n))
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(np.ascontiguousarray(pts, dtype="<f4").tobytes())


def flat(T):
    return [float(v) for v in np.asarray(T).reshape(-1)]


def vec(v, nd=6):
    return [round(float(x), nd) for x in v]


class Context:
    """Inputs shared by every piece."""

    def split_of(self, region):
        return "held_out" if region in self.held else "calibration"

    def __init__(self, args):
        t0 = time.monotonic()
        self.args = args
        self.map_pts = read_points(args.data / MAP)
        self.rec = read_points(args.data / RECORDING)
        self.T_ref = np.loadtxt(args.data / REFERENCE)
        self.rec_map = apply(self.T_ref, self.rec)
        self.map_cloud = map_with_normals(self.map_pts, args.normal_radius)
        self.normals = np.asarray(self.map_cloud.normals)
        self.nns = o3d.core.nns.NearestNeighborSearch(o3d.core.Tensor(self.map_pts))
        self.nns.knn_index()
        self.centres = voxel_centroids(self.rec_map, 2.0, args.voxel_min_points)
        self.axis, self.bounds = region_bounds(self.centres)
        self.point_region = np.searchsorted(self.bounds, self.rec_map[:, self.axis],
                                            side="right")
        self.held = set(args.held_out.split(",")) - {""}
        self.load_s = time.monotonic() - t0


def truth(ctx, rng, piece_rec, centre_map, radius):
    """Refined T_map_recording for one piece, the largest disagreement of the perturbed
    starts, and the gap (m, deg) to generalized ICP from the reference (a second method)."""
    a = ctx.args
    source = to_cloud(piece_rec)
    target = map_patch(ctx.map_cloud, ctx.map_pts, centre_map, radius + 3.0)
    pivot = apply(ctx.T_ref, piece_rec.mean(axis=0)[None])[0]
    starts = [ctx.T_ref] + [perturbed_start(rng, ctx.T_ref, pivot, a.perturb_m, a.perturb_deg)
                            for _ in range(a.starts)]
    poses = [refine(source, target, T0) for T0 in starts]
    centroid_rec = piece_rec.mean(axis=0)
    gicp = refine(source, target, ctx.T_ref, generalized=True)
    return (poses[0], largest_disagreement(poses, centroid_rec, a.agree_m, a.agree_deg),
            pose_gap(gicp, poses[0], centroid_rec))


def other_split_points(ctx, mask, split):
    """Regions of the other split that the crop reaches, and how many points lie there."""
    regions = ctx.point_region[mask]
    other = np.array([ctx.split_of(f"r{r}") != split for r in range(4)])[regions]
    return sorted({f"r{r}" for r in regions[other]}), int(other.sum())


def make_piece(ctx, rng, centre_map, length, split):
    """One candidate: crop, split purity, truth, agreement; returns (piece dict, points) or
    (None, reason)."""
    a = ctx.args
    mask = crop_mask(ctx.rec_map, centre_map, length / 2)
    n = int(mask.sum())
    if n < a.min_points:
        return None, f"too few points: {n} < {a.min_points}"
    names, k = other_split_points(ctx, mask, split)
    if k and not a.shared_splits:
        return None, f"crosses into region {','.join(names)} of the other split: {k} points"
    piece_rec = ctx.rec[mask]
    T, (dt, dr, i, j), gicp = truth(ctx, rng, piece_rec, centre_map, length / 2)
    if dt > a.agree_m or dr > a.agree_deg:
        return None, (f"ICP starts disagree: starts {i} and {j} differ by {dt:.3f} m / "
                      f"{dr:.2f} deg (limit {a.agree_m} m / {a.agree_deg} deg)")
    info = describe(ctx, piece_rec, T, centre_map, length / 2)
    info.update(agreement_m=round(dt, 4), agreement_deg=round(dr, 3),
                gicp_gap_m=round(gicp[0], 4), gicp_gap_deg=round(gicp[1], 3))
    T_piece_rec, yaw = piece_frame(rng, info["centre_recording"], a.shift_m)
    info.update(yaw_deg=round(math.degrees(yaw), 3), T_piece_recording=T_piece_rec,
                T_map_piece=T @ np.linalg.inv(T_piece_rec))
    return info, apply(T_piece_rec, piece_rec)


def describe(ctx, piece_rec, T, centre_map, radius):
    """Crop, size and fit of a piece whose refined T_map_recording is T."""
    piece_map = apply(T, piece_rec)
    median, weakest = plane_fit(piece_map, ctx.map_pts, ctx.normals, ctx.nns, 0.25)
    ev = o3d.pipelines.registration.evaluate_registration(
        to_cloud(piece_rec), ctx.map_cloud, 0.25, T)
    vs_dt, vs_dr = pose_gap(T, ctx.T_ref, piece_rec.mean(axis=0))
    return {
        "radius_m": radius, "length_m": round(2 * radius, 3), "points": len(piece_rec),
        "centre_recording": apply(np.linalg.inv(ctx.T_ref), centre_map[None])[0],
        "centre_map": centre_map, "extent_m": round(extent_along_drift(piece_map), 2),
        "z_span_m": round(float(np.ptp(piece_map[:, 2])), 2),
        "icp_fitness": round(ev.fitness, 4), "icp_rmse_m": round(ev.inlier_rmse, 4),
        "median_p2p_m": round(median, 4), "normal_eig_min": round(weakest, 3),
        "vs_reference_m": round(vs_dt, 4), "vs_reference_deg": round(vs_dr, 3),
        "T_map_recording_refined": T}


def cut_pieces(ctx, rng, count, lengths, prefix, regions=None):
    """Seeded candidates until `count` pieces are kept, centres only in `regions` (all when
    None); returns (kept [(info, points)], dropped, candidates tried)."""
    lo, hi = parse_range(lengths)
    tried, kept, dropped = [], [], []
    for k in rng.permutation(len(ctx.centres)):
        if len(kept) >= count:
            break
        c = ctx.centres[k]
        region = region_of(c, ctx.axis, ctx.bounds)
        if regions is not None and region not in regions:
            continue
        if any(np.hypot(*(c[:2] - t[:2])) < ctx.args.spacing for t in tried):
            continue
        tried.append(c)
        length = float(rng.uniform(lo, hi))
        t0 = time.monotonic()
        info, pts = make_piece(ctx, rng, c, length, ctx.split_of(region))
        ms = 1000 * (time.monotonic() - t0)
        head = f"{prefix} candidate {len(tried):2d} {region} L={length:4.1f} m:"
        if info is None:
            dropped.append({"centre_map": vec(c, 3), "length_m": round(length, 3),
                            "region": region, "reason": pts})
            log(f"{head} dropped, {pts} ({ms:.0f} ms)")
            continue
        info.update(id=f"{prefix}{len(kept):02d}", region=region, split=ctx.split_of(region))
        kept.append((info, pts))
        log(f"{head} {piece_line(info)} ({ms:.0f} ms)")
    if len(kept) < count:
        log(f"warning: only {len(kept)} of {count} {prefix} pieces (candidates exhausted)")
    return kept, dropped, len(tried)


def piece_line(i):
    return (f"{i['id']} {i['points']} pts, extent {i['extent_m']} m, fitness "
            f"{i['icp_fitness']}, p2p {1000 * i['median_p2p_m']:.0f} mm, weakest "
            f"{i['normal_eig_min']}, vs ref {i['vs_reference_m']:.3f} m "
            f"{i['vs_reference_deg']:.2f} deg, spread {1000 * i['agreement_m']:.1f} mm "
            f"{i['agreement_deg']:.3f} deg, GICP gap {1000 * i['gicp_gap_m']:.0f} mm "
            f"{i['gicp_gap_deg']:.2f} deg")


def section(info):
    keys = ("region", "split", "icp_fitness", "icp_rmse_m", "median_p2p_m", "normal_eig_min",
            "points",
            "extent_m", "z_span_m", "agreement_m", "agreement_deg", "gicp_gap_m",
            "gicp_gap_deg", "vs_reference_m", "vs_reference_deg")
    s = {"id": info["id"], "cloud": f"pieces/{info['id']}.pcd", "trajectory": None,
         "in_map": True, "T_map_scan": flat(info["T_map_piece"]), "sensor": "handheld_jinchuan",
         "type": "real_piece", "length_m": info["length_m"]}
    s.update({k: info[k] for k in keys})
    return s


def spec_piece(info):
    out = {k: info[k] for k in ("id", "region", "split", "length_m", "radius_m", "points")}
    out["centre_recording"] = [float(v) for v in info["centre_recording"]]
    out["centre_map"] = [float(v) for v in info["centre_map"]]
    for k in ("T_map_recording_refined", "T_piece_recording", "T_map_piece"):
        out[k] = flat(info[k])
    return out


def write_spec(path, ctx, infos, note):
    spec = {
        "format": "adit-jinchuan-cut-spec", "version": 1, "note": note,
        "data_dir": "../shared/data/real (beside the repository)",
        "recording": RECORDING, "recording_points": int(len(ctx.rec)), "map": MAP,
        "reference": REFERENCE, "crop": CROP_RULE,
        "T_map_recording_crop": flat(ctx.T_ref),
        "truth": "T_map_piece = T_map_recording_refined * inverse(T_piece_recording); "
                 "T_map_recording_refined: Open3D point-to-plane ICP of the cropped recording "
                 "points against the map from T_map_recording_crop",
        "pieces": [spec_piece(i) for i in infos]}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(spec, indent=1) + "\n")


def test_pieces(ctx, args):
    """--test-count pieces of --test-lengths centred in calibration regions, cut by their own
    seeded draw (stream [seed, 1]): the main set rarely holds enough of 16-24 m."""
    calibration = {f"r{i}" for i in range(4)} - ctx.held
    kept, _, _ = cut_pieces(ctx, np.random.default_rng([args.seed, 1]), args.test_count,
                            args.test_lengths, "jinchuan_t", calibration)
    return [i for i, _ in kept]


def counts(kept, dropped, tried):
    c = {"candidates_tried": tried, "kept": len(kept), "dropped": len(dropped),
         "dropped_too_few_points": sum(d["reason"].startswith("too few") for d in dropped),
         "dropped_disagreement": sum(d["reason"].startswith("ICP starts") for d in dropped),
         "dropped_crossing_split": sum(d["reason"].startswith("crosses") for d in dropped),
         "per_region": {}, "per_split": {}}
    for i, _ in kept:
        c["per_region"][i["region"]] = c["per_region"].get(i["region"], 0) + 1
        c["per_split"][i["split"]] = c["per_split"].get(i["split"], 0) + 1
    c["per_region"] = dict(sorted(c["per_region"].items()))
    return c


def manifest(ctx, kept, dropped, tried, seconds):
    a = ctx.args
    return {
        "format": "adit-real-pieces-manifest", "version": 1,
        "generator": {"command": shlex.join([sys.argv[0]] + sys.argv[1:]), "seed": a.seed,
                      "map": MAP, "recording": RECORDING, "reference": REFERENCE,
                      "data_dir": str(a.data.resolve()), "open3d": o3d.__version__,
                      "options": {k: (str(v) if isinstance(v, pathlib.Path) else v)
                                  for k, v in vars(a).items()},
                      "seconds": round(seconds, 1)},
        "frames": {
            "map": "the map PCD's own coordinates (map_origin 0): T_map_scan targets this frame",
            "recording": "the recording PCD's own coordinates",
            "piece": "a piece's own frame: T_piece_recording = yaw about the recording's z "
                     "around the crop centre (the origin); the recording's ~8.5 deg tilt to "
                     "the map stays"},
        "truth": "T_map_scan = T_map_recording_refined * inverse(T_piece_recording); refined by "
                 "Open3D point-to-plane ICP (1.0, 0.5, 0.25 m) of the piece against the map "
                 "from the reference, kept only if 4 perturbed starts agree",
        "regions": {"axis": "xy"[ctx.axis], "bounds": ctx.bounds,
                    "rule": "quartiles of the recording's 2 m voxel centroids along the map "
                            "frame's " + "xy"[ctx.axis] + " axis: r0 < b0 <= r1 < b1 <= r2 < "
                            "b2 <= r3, by the piece centre",
                    "held_out": sorted(ctx.held),
                    "shared_points_between_splits": bool(a.shared_splits)},
        "map_origin": [0.0, 0.0, 0.0],
        "sensors": {"handheld_jinchuan": {
            "description": "handheld LiDAR SLAM recording, Jinchuan mine, 2025-04-21 "
                           "(~0.08 m point spacing)",
            "range_sigma_m": a.range_sigma}},
        "sections": [section(i) for i, _ in kept],
        "dropped": dropped,
        "counts": counts(kept, dropped, tried),
    }


def summary(kept):
    if not kept:
        return
    for key, unit in (("vs_reference_m", "m"), ("vs_reference_deg", "deg"),
                      ("agreement_m", "m"), ("agreement_deg", "deg"), ("gicp_gap_m", "m"),
                      ("gicp_gap_deg", "deg"), ("icp_fitness", ""),
                      ("median_p2p_m", "m"), ("points", ""), ("extent_m", "m")):
        v = np.array([i[key] for i, _ in kept], dtype=float)
        log(f"  {key:17s} min {v.min():.4g}  median {np.median(v):.4g}  max {v.max():.4g} {unit}")


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    bad = set(args.held_out.split(",")) - {"r0", "r1", "r2", "r3", ""}
    if bad:
        raise SystemExit(f"--held-out: unknown regions {sorted(bad)} (want r0..r3)")
    t0 = time.monotonic()
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    ctx = Context(args)
    log(f"map {len(ctx.map_pts)} pts, recording {len(ctx.rec)} pts, {len(ctx.centres)} "
        f"candidate centres; regions along {'xy'[ctx.axis]} at "
        f"{', '.join(f'{b:.1f}' for b in ctx.bounds)} m ({ctx.load_s:.1f} s)")
    rng = np.random.default_rng(args.seed)
    kept, dropped, tried = cut_pieces(ctx, rng, args.count, args.lengths, "jinchuan_p")
    (args.out / "pieces").mkdir(parents=True, exist_ok=True)
    for info, pts in kept:
        write_pcd(args.out / "pieces" / f"{info['id']}.pcd", pts)
    seconds = time.monotonic() - t0
    (args.out / "manifest.json").write_text(
        json.dumps(manifest(ctx, kept, dropped, tried, seconds), indent=1) + "\n")
    log(f"kept {len(kept)} of {tried} candidates ({len(dropped)} dropped) in {seconds:.1f} s")
    summary(kept)
    if args.cut_spec:
        write_spec(args.cut_spec, ctx, [i for i, _ in kept],
                   f"every piece of {args.out / 'manifest.json'}")
    if args.test_spec:
        write_spec(args.test_spec, ctx, test_pieces(ctx, args),
                   f"{args.test_count} calibration pieces of {args.test_lengths} m, drawn apart "
                   "from the manifest's (own random stream) by "
                   + shlex.join(["bench/real/jinchuan_pieces.py"] + sys.argv[1:]))

if __name__ == "__main__":
    main()
