#!/usr/bin/python3
"""The Open3D peer: FPFH + RANSAC + ICP on exactly the inputs Adit gets (Debian python3-open3d).

  open3d_pipeline.py --jobs JOBS.json --row paper|tuned --out RESULT.json

JOBS.json: [{scenario, id, scenario_dir, manifest}], as bench/run writes it. For each
scenario the map (map/map_grid.las minus the manifest's map_origin, in double) is
prepared once (downsample, normals, FPFH: not timed per query); each section's local
cloud is then registered to it and the answer compared with the manifest's T_map_scan.

Rows:
  paper  the seed paper's parameters (Baek et al. 2022, Open3D <= 0.11): 0.5 m voxels,
         normals r 1 m, FPFH KDTreeSearchParamHybrid(2.5 m, max_nn 1000), mutual filter off,
         edge-length checker 0.9, distance checker 2.5 m, ransac_n 4,
         RANSACConvergenceCriteria(4 000 000, 0.999) (the >= 0.12 confidence form of
         "max validations 500"), ICP point-to-plane 0.5 m / 30 iterations / relative RMSE
         1e-6. Normals unoriented (Open3D's default).
  tuned  the same, tuned fairly: FPFH by radius search (KDTreeSearchParamRadius 2.5 m, no
         truncation at 1000 neighbours), normals oriented toward the nearest trajectory pose
         (the mapping run's for the map, the section's own for the scan).
"""
import argparse
import json
import os
import struct
import sys
import time

import numpy as np
import open3d as o3d

VOXEL = 0.5
NORMAL_R = 1.0
FPFH_R = 2.5


def read_las_xyz(path):
    """X, Y, Z of a LAS 1.0-1.4 file (any point format), as absolute float64."""
    with open(path, "rb") as f:
        h = f.read(375)
        if h[:4] != b"LASF":
            raise ValueError(f"{path}: not a LAS file")
        minor = h[25]
        offset = struct.unpack_from("<I", h, 96)[0]
        rec_len = struct.unpack_from("<H", h, 105)[0]
        n = struct.unpack_from("<I", h, 107)[0]
        if minor >= 4 and len(h) >= 255:
            n64 = struct.unpack_from("<Q", h, 247)[0]
            n = n64 or n
        scale = np.array(struct.unpack_from("<3d", h, 131))
        off = np.array(struct.unpack_from("<3d", h, 155))
        f.seek(offset)
        raw = np.frombuffer(f.read(n * rec_len), dtype=np.uint8)
    if raw.size != n * rec_len:
        raise ValueError(f"{path}: truncated")
    xyz = raw.reshape(n, rec_len)[:, :12].copy().view("<i4").reshape(n, 3).astype(np.float64)
    return xyz * scale + off


def read_cloud(path):
    if path.lower().endswith(".las"):
        return read_las_xyz(path)
    pc = o3d.io.read_point_cloud(path)
    if len(pc.points) == 0:
        raise ValueError(f"{path}: Open3D read no points")
    return np.asarray(pc.points, dtype=np.float64)


def read_tum_positions(path):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    return np.array([[float(r[1]), float(r[2]), float(r[3])] for r in rows])


def to_pcd(xyz):
    pc = o3d.geometry.PointCloud()
    pc.points = o3d.utility.Vector3dVector(xyz)
    return pc


def orient_toward(pc, viewpoints):
    """Flip each normal toward its nearest viewpoint (the trajectory's poses)."""
    tree = o3d.geometry.KDTreeFlann(to_pcd(viewpoints))
    pts = np.asarray(pc.points)
    nrm = np.asarray(pc.normals)
    near = np.empty((len(pts), 3))
    for i, p in enumerate(pts):
        _, idx, _ = tree.search_knn_vector_3d(p, 1)
        near[i] = viewpoints[idx[0]]
    flip = np.einsum("ij,ij->i", near - pts, nrm) < 0
    nrm[flip] *= -1
    pc.normals = o3d.utility.Vector3dVector(nrm)


def features(xyz, row, viewpoints):
    """Downsample, normals, FPFH. Returns (cloud, fpfh, seconds per stage)."""
    t = {}
    t0 = time.perf_counter()
    pc = to_pcd(xyz).voxel_down_sample(VOXEL)
    t["downsample"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    pc.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=NORMAL_R, max_nn=30))
    if row == "tuned" and viewpoints is not None and len(viewpoints):
        orient_toward(pc, viewpoints)
    t["normals"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    if row == "paper":
        param = o3d.geometry.KDTreeSearchParamHybrid(radius=FPFH_R, max_nn=1000)
    else:
        param = o3d.geometry.KDTreeSearchParamRadius(radius=FPFH_R)
    f = o3d.pipelines.registration.compute_fpfh_feature(pc, param)
    t["fpfh"] = time.perf_counter() - t0
    return pc, f, t


def matrix(m):
    return np.array(m, dtype=np.float64).reshape(4, 4)


def errors(T_truth, T_est):
    dt = float(np.linalg.norm(T_est[:3, 3] - T_truth[:3, 3]))
    dR = T_truth[:3, :3].T @ T_est[:3, :3]
    c = max(-1.0, min(1.0, (np.trace(dR) - 1) / 2))
    return dt, float(np.degrees(np.arccos(c)))


class Map:
    def __init__(self, scenario_dir, manifest, row):
        t0 = time.perf_counter()
        origin = np.array(manifest["map_origin"], dtype=np.float64)
        g = manifest["map"]["grid"]
        xyz = read_las_xyz(os.path.join(scenario_dir, g["cloud"])) - origin
        traj = read_tum_positions(os.path.join(scenario_dir, g["trajectory"])) - origin
        self.read_s = time.perf_counter() - t0
        self.coarse, self.fpfh, self.times = features(xyz, row, traj)
        t0 = time.perf_counter()
        self.fine = to_pcd(xyz)
        self.fine.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=NORMAL_R, max_nn=30))
        if row == "tuned":
            orient_toward(self.fine, traj)
        self.times["fine_normals"] = time.perf_counter() - t0
        self.points = len(xyz)
        self.coarse_points = len(self.coarse.points)


def query(m, scenario_dir, sec, row):
    reg = o3d.pipelines.registration
    t_all = time.perf_counter()
    xyz = read_cloud(os.path.join(scenario_dir, sec["cloud"]))
    views = None  # clouds and trajectories are in the section's own frame (T_map_scan's scan)
    if sec.get("trajectory"):
        views = read_tum_positions(os.path.join(scenario_dir, sec["trajectory"]))
    read_s = time.perf_counter() - t_all
    t0 = time.perf_counter()
    src, f_src, t = features(xyz, row, views)
    prep_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    ransac = reg.registration_ransac_based_on_feature_matching(
        src, m.coarse, f_src, m.fpfh, False, 2.5,
        reg.TransformationEstimationPointToPoint(False), 4,
        [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9),
         reg.CorrespondenceCheckerBasedOnDistance(2.5)],
        reg.RANSACConvergenceCriteria(4000000, 0.999))
    t["ransac"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    fine_src = to_pcd(xyz).voxel_down_sample(0.1)
    icp = reg.registration_icp(fine_src, m.fine, 0.5, ransac.transformation,
                               reg.TransformationEstimationPointToPlane(),
                               reg.ICPConvergenceCriteria(relative_fitness=1e-6,
                                                          relative_rmse=1e-6, max_iteration=30))
    t["icp"] = time.perf_counter() - t0
    total = time.perf_counter() - t_all - read_s
    T_est = np.array(icp.transformation)
    T_truth = matrix(sec["T_map_scan"])
    dt, dr = errors(T_truth, T_est)
    return dict(id=sec["id"], sensor=sec.get("sensor"), length_m=sec.get("length_m"),
                in_map=sec.get("in_map", True), t_err_m=dt, r_err_deg=dr,
                fitness=float(icp.fitness), inlier_rmse_m=float(icp.inlier_rmse),
                ransac_fitness=float(ransac.fitness), scan_points=len(xyz),
                coarse_points=len(src.points), stages_s=t, prep_s=prep_s, total_s=total,
                read_s=read_s)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jobs", required=True)
    ap.add_argument("--row", choices=["paper", "tuned"], required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--deadline", type=float, help="epoch seconds: start no query after it")
    a = ap.parse_args()
    o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    with open(a.jobs) as f:
        jobs = json.load(f)
    maps, queries, map_info, skipped = {}, [], {}, []
    for j in jobs:
        if a.deadline is not None and time.time() > a.deadline:
            skipped.append(f"{j['scenario']}/{j['id']}")
            continue
        with open(j["manifest"]) as f:
            manifest = json.load(f)
        if j["scenario"] not in maps:
            print(f"[open3d {a.row}] preparing map {j['scenario']}", file=sys.stderr, flush=True)
            maps[j["scenario"]] = Map(j["scenario_dir"], manifest, a.row)
            m = maps[j["scenario"]]
            map_info[j["scenario"]] = dict(points=m.points, coarse_points=m.coarse_points,
                                          read_s=m.read_s, prep_s=m.times)
        sec = next(s for s in manifest["sections"] if s["id"] == j["id"])
        q = query(maps[j["scenario"]], j["scenario_dir"], sec, a.row)
        q["scenario"] = j["scenario"]
        print(f"[open3d {a.row}] {j['scenario']}/{j['id']}: {q['t_err_m']:.2f} m "
              f"{q['r_err_deg']:.1f} deg, {q['total_s']:.1f} s", file=sys.stderr, flush=True)
        queries.append(q)
    out = dict(peer="open3d", row=a.row, open3d_version=o3d.__version__,
               params=dict(voxel=VOXEL, normal_radius=NORMAL_R, normal_max_nn=30, fpfh_radius=FPFH_R,
                           fpfh_search="hybrid max_nn 1000" if a.row == "paper" else "radius",
                           normals_oriented=a.row == "tuned", mutual_filter=False,
                           edge_length=0.9, distance=2.5, ransac_n=4,
                           criteria=[4000000, 0.999], icp=[0.5, 30, 1e-6]),
               maps=map_info, queries=queries, skipped=skipped)
    with open(a.out + ".part", "w") as f:
        json.dump(out, f, indent=1)
    os.replace(a.out + ".part", a.out)


if __name__ == "__main__":
    main()
