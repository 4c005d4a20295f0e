#!/usr/bin/python3
"""Independent reference for tests/io/test_real_data.cpp: every .pcd and .ply file under
the shared real-data folder, read by Debian's Open3D (python3-open3d), not by Adit.

Run once with Debian's python (it has open3d):
    /usr/bin/python3 tests/data/make_real_reference.py [DATA_DIR] > tests/data/real_reference.json
DATA_DIR defaults to ../shared/data/real beside the repository.

Per file (path relative to DATA_DIR): the points Open3D read (NaN/Inf included), how many
of them are finite, and the min/max of the finite points at full double precision
(Python's repr, which round-trips exactly).
"""
import json
import pathlib
import sys

import numpy as np
import open3d as o3d


def main() -> None:
    here = pathlib.Path(__file__).resolve().parent
    root = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here.parents[2] / "shared/data/real"
    root = root.resolve()
    files = sorted(p for p in root.rglob("*") if p.suffix.lower() in (".pcd", ".ply"))
    out = {"generator": "open3d " + o3d.__version__, "files": []}
    for path in files:
        cloud = o3d.io.read_point_cloud(str(path), remove_nan_points=False,
                                        remove_infinite_points=False)
        xyz = np.asarray(cloud.points, dtype=np.float64)
        finite = xyz[np.isfinite(xyz).all(axis=1)]
        if len(xyz) == 0:
            raise SystemExit(f"{path}: Open3D read no points")
        out["files"].append({
            "file": str(path.relative_to(root)),
            "points": int(len(xyz)),
            "finite_points": int(len(finite)),
            "min": [float(v) for v in finite.min(axis=0)],
            "max": [float(v) for v in finite.max(axis=0)],
        })
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
