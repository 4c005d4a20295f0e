#!/usr/bin/env python3
"""Prints a localization result's error against the simulator's ground truth.

usage: demo_error.py RESULT.json MANIFEST.json SECTION_ID
Ground truth T_map_scan in the manifest is relative to its map_origin; the server's
pose_crs gives the scan frame's position in the grid, so both compare in grid metres.
"""
import json
import math
import sys


def pose_error(result, manifest, section_id):
    """A localized result against the manifest's truth for `section_id`: (translation error
    in m, rotation error in deg, [dE, dN, dH], truth [E, N, H]); None without a pose."""
    section = next(s for s in manifest["sections"] if s["id"] == section_id)
    T = section["T_map_scan"]
    origin = manifest["map_origin"]
    truth = [origin[i] + T[4 * i + 3] for i in range(3)]
    if not result.get("pose_crs"):
        return None
    p = result["pose_crs"]
    est = [p["easting"], p["northing"], p["height"]]
    d = [e - t for e, t in zip(est, truth)]
    # Rotation error from the 3x3 blocks (estimate's matrix is in the package's map frame,
    # whose axes are the grid's, like the truth's).
    M = result["pose_map"]["matrix"]
    tr = sum(M[k][i] * T[4 * k + i] for i in range(3) for k in range(3))
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))
    return math.sqrt(sum(x * x for x in d)), angle, d, truth


def main():
    result = json.load(open(sys.argv[1]))
    manifest = json.load(open(sys.argv[2]))
    err = pose_error(result, manifest, sys.argv[3])
    if err is None:
        print(f"not localized ({result.get('reason')}): no pose to compare")
        return 0
    t_err, angle, d, truth = err
    print(f"ground truth  E {truth[0]:.3f}  N {truth[1]:.3f}  H {truth[2]:.3f}")
    print(f"error         {t_err:.3f} m "
          f"(dE {d[0]:+.3f}, dN {d[1]:+.3f}, dH {d[2]:+.3f}), rotation {angle:.2f} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
