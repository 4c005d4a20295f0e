#!/usr/bin/python3
"""Simulated raw mapping frames -> `adit-map build` -> `adit-map georef` -> `adit-map pack`
-> adit-server -> `adit localize` of simulated sections, through the real binaries.

The simulator writes a mapping run's raw frames and IMU (--mapping-raw), control points
and sections with ground truth. The control points' x,y,z are exact in the simulator's
mapping frame; a surveyor would pick them in a first map instead, so the test "picks" them
in the first build's odometry map (each point carried by the odometry pose at the time the
run passed it). The map is then built again anchored on them (`build --gcps`),
georeferenced from the same points, packed and served. Every section must come back
`localized: true` within 0.1 m and 0.5 deg of the manifest's truth; the unanchored build's
errors are printed beside them. Exit 0 = pass.
"""
import argparse
import bisect
import csv
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
from adit_server import start_server  # noqa: E402
from demo_error import pose_error  # noqa: E402


def run(cmd, timeout=900):
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    wall = time.time() - t0
    if r.returncode != 0:
        sys.exit(f"FAIL {os.path.basename(cmd[0])} {cmd[1]} exited {r.returncode}:\n"
                 f"{r.stdout}\n{r.stderr}")
    return r, wall


def read_tum(path):
    poses = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        poses.append((v[0], v[1:4], v[4:8]))
    return poses


def rot(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def at(poses, t):
    i = min(max(bisect.bisect_left([p[0] for p in poses], t), 0), len(poses) - 1)
    return poses[i]


def pick_gcps(gcp_csv, truth_tum, odometry_tum, out_csv):
    """Each control point into the odometry map: p_odo = T_odo(t) T_truth(t)^-1 p_truth at the
    time t the run came closest to it (the map the surveyor would pick it in)."""
    truth, odo = read_tum(truth_tum), read_tum(odometry_tum)
    rows = list(csv.DictReader(open(gcp_csv)))
    with open(out_csv, "w") as f:
        f.write("id,x,y,z,E,N,H\n")
        for r in rows:
            p = [float(r["x"]), float(r["y"]), float(r["z"])]
            t = min(truth, key=lambda s: sum((s[1][i] - p[i]) ** 2 for i in range(3)))
            Rt = rot(t[2])
            local = [sum(Rt[k][i] * (p[k] - t[1][k]) for k in range(3)) for i in range(3)]
            o = at(odo, t[0])
            Ro = rot(o[2])
            q = [o[1][i] + sum(Ro[i][k] * local[k] for k in range(3)) for i in range(3)]
            f.write(f"{r['id']},{q[0]:.4f},{q[1]:.4f},{q[2]:.4f},{r['E']},{r['N']},{r['H']}\n")


def localize_all(a, manifest, package, name, sections, failures, check):
    proc, url = start_server(a.server, [(name, package)], os.path.join(a.out, name + ".log"))
    try:
        for s in sections:
            out = os.path.join(a.out, f"{name}_{s['id']}.json")
            r = subprocess.run([a.client, "localize", "--server", url, "--map", name, "--json",
                                "-o", out, os.path.join(a.scenario, s["cloud"]), "--trajectory",
                                os.path.join(a.scenario, s["trajectory"])],
                               capture_output=True, text=True, timeout=600)
            if r.returncode not in (0, 3) or not os.path.exists(out):
                failures.append(f"{name} {s['id']}: adit exited {r.returncode}: {r.stderr.strip()}")
                continue
            result = json.load(open(out))
            if not result.get("localized"):
                if check:
                    failures.append(f"{name} {s['id']}: not localized ({result.get('reason')}: "
                                    f"{result.get('detail')})")
                print(f"{name} {s['id']}: not localized")
                continue
            t_err, r_err, d, _ = pose_error(result, manifest, s["id"])
            print(f"{name} {s['id']}: localized, error {t_err:.3f} m / {r_err:.3f} deg "
                  f"(dE {d[0]:+.3f} dN {d[1]:+.3f} dH {d[2]:+.3f})")
            if check and (t_err > 0.1 or r_err > 0.5):
                failures.append(f"{name} {s['id']}: error {t_err:.3f} m / {r_err:.3f} deg "
                                "> 0.1 m / 0.5 deg")
    finally:
        proc.terminate()
        proc.wait(timeout=60)


def build_georef_pack(a, manifest, name, gcps, extra):
    m = manifest["map"]
    built = os.path.join(a.out, name)
    r, wall = run([a.adit_map, "build", os.path.join(a.scenario, m["frames_dir"]), "--imu",
                   os.path.join(a.scenario, m["imu"]), "-o", built, "--quiet", *extra])
    print(r.stdout.strip())
    grid_cloud = os.path.join(a.out, name + "_grid.las")
    grid_traj = os.path.join(a.out, name + "_trajectory_grid.tum")
    georef = os.path.join(a.out, name + "_georef.json")
    run([a.adit_map, "georef", os.path.join(built, "map.las"), "--gcps", gcps, "--crs", a.crs,
         "-o", georef, "--apply", grid_cloud, "--trajectory", os.path.join(built, "trajectory.tum"),
         "--trajectory-out", grid_traj])
    print(f"{name} georef rms:", json.load(open(georef))["rms"])
    package = os.path.join(a.out, name + ".adm")
    run([a.adit_map, "pack", grid_cloud, "--trajectory", grid_traj, "--crs", a.crs,
         "--georef-report", georef, "-o", package])
    return built, package


def main():
    ap = argparse.ArgumentParser()
    for k in ("adit_map", "server", "client", "scenario", "out"):
        ap.add_argument("--" + k.replace("_", "-"), dest=k, required=True)
    ap.add_argument("--crs", default="EPSG:32652")
    ap.add_argument("--anchored-args", default="", help="extra adit-map build options")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    manifest = json.load(open(os.path.join(a.scenario, "manifest.json")))
    m = manifest["map"]
    if not m.get("frames_dir"):
        sys.exit(f"{a.scenario} has no raw mapping frames (simulate with --mapping-raw)")
    sections = [s for s in manifest["sections"] if s.get("in_map", True) and s.get("cloud")]
    failures = [] if sections else ["the scenario has no in-map sections"]
    gcps = os.path.join(a.scenario, manifest["control_points"]["file"])
    built, package = build_georef_pack(a, manifest, "plain", gcps, [])
    report = json.load(open(os.path.join(built, "report.json")))
    picked = os.path.join(a.out, "gcp_picked.csv")
    pick_gcps(gcps, os.path.join(a.scenario, m["mapping"]["trajectory"]),
              os.path.join(built, "odometry_trajectory.tum"), picked)
    localize_all(a, manifest, package, "plain", sections, failures, False)
    _, package = build_georef_pack(a, manifest, "anchored", picked, ["--gcps", picked, *a.anchored_args.split()])
    localize_all(a, manifest, package, "anchored", sections, failures, True)
    print(f"build: {report['wall_seconds']:.1f} s wall for {report['acquisition_seconds']:.1f} s "
          "of acquisition")
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
