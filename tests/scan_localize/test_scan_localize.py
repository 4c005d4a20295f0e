#!/usr/bin/python3
"""Raw frames -> `adit localize --frames` -> adit-server, against the simulator's truth.

Starts the real adit-server (port 0) on the demo map package, then localizes one section
twice with the real `adit` client: from its raw, motion-distorted frames and IMU (the
client runs the SLAM front end and uploads the cloud and trajectory it built) and from the
simulator's own accumulated cloud. Both must come back `localized: true` within 0.1 m and
0.5 deg of the manifest's ground truth. Exit 0 = pass.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
from adit_server import start_server  # noqa: E402
from demo_error import pose_error  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    for k in ("server", "client", "map", "scenario", "section", "out"):
        ap.add_argument("--" + k, required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    manifest = json.load(open(os.path.join(a.scenario, "manifest.json")))
    section = next(s for s in manifest["sections"] if s["id"] == a.section)
    if not section.get("frames_dir") or not section.get("imu"):
        sys.exit(f"{a.section} has no raw frames or IMU in {a.scenario}")
    proc, url = start_server(a.server, [("demo", a.map)], os.path.join(a.out, "adit-server.log"))
    failures = []
    try:
        runs = {
            "frames": ["--frames", os.path.join(a.scenario, section["frames_dir"]),
                       "--imu", os.path.join(a.scenario, section["imu"])],
            "simulator_cloud": [os.path.join(a.scenario, section["cloud"]), "--trajectory",
                                os.path.join(a.scenario, section["trajectory"])],
        }
        for name, args in runs.items():
            out = os.path.join(a.out, f"{name}.json")
            t0 = time.time()
            r = subprocess.run([a.client, "localize", "--server", url, "--map", "demo", "--json",
                                "-o", out, *args], capture_output=True, text=True, timeout=600)
            wall = time.time() - t0
            if r.returncode not in (0, 3) or not os.path.exists(out):
                failures.append(f"{name}: adit exited {r.returncode}: {r.stderr.strip()}")
                continue
            result = json.load(open(out))
            if not result.get("localized"):
                failures.append(f"{name}: not localized ({result.get('reason')}: "
                                f"{result.get('detail')})")
                continue
            t_err, r_err, _, _ = pose_error(result, manifest, a.section)
            print(f"{name}: localized, error {t_err:.3f} m / {r_err:.3f} deg "
                  f"({wall:.1f} s end to end){' ' + r.stderr.strip() if name == 'frames' else ''}")
            if r.returncode != 0:
                failures.append(f"{name}: localized but adit exited {r.returncode}")
            if t_err > 0.1 or r_err > 0.5:
                failures.append(f"{name}: error {t_err:.3f} m / {r_err:.3f} deg > 0.1 m / 0.5 deg")
            traj = result.get("trajectory_crs")
            if not traj:
                failures.append(f"{name}: no trajectory in the grid came back")
    finally:
        proc.terminate()
        proc.wait(timeout=60)
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
