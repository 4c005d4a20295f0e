#!/usr/bin/python3
"""bench/localize/run_timing.py: per-answer latency of the Localizer, configurations interleaved.

Issue 28's timing targets: 20 m VLP-16 sections of the railing_sump preset (the feature-rich
one: pipes, railings, a sump), 6-DoF, on 2 cores; localized answers and refused negatives
counted apart. Each round runs every configuration on every scenario in turn, so that a busy
machine slows them alike; the summary gives p50 / p90 per configuration and kind.

  for s in 4 5; do
    adit-map simulate --preset railing_sump --seed $s --sensors vlp16 --lengths 20 \\
        --sections 8 --negatives 8 --raw-frames none --out bench/work/timing/rs_s$s
    adit-map pack bench/work/timing/rs_s$s/map/map_grid.las \\
        --trajectory bench/work/timing/rs_s$s/map/trajectory_grid.tum --crs EPSG:32652 \\
        -o bench/work/timing/rs_s$s/map.adm          # (+ --fixed-isolated-radius: map_before.adm)
  done
  bench/localize/run_timing.py --build-dir build --scenarios bench/work/timing/rs_s4,bench/work/timing/rs_s5 \\
      --config now=map.adm: --config before=map_before.adm:band_sigmas=0,widen_band=0 \\
      --rounds 2 --out bench/results/localize-timing.json

A configuration is NAME=PACKAGE:SET,SET... (PACKAGE relative to each scenario folder);
--binary NAME=PATH runs that configuration with another adit-bench-localize (a snapshot of
an older commit, for a before / after in one run). Negatives are also summarised per kind of
drift (the manifest's `drift`). Standard library only.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile


def quantile(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))] if v else None


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default="build")
    ap.add_argument("--scenarios", required=True, help="comma-separated scenario folders")
    ap.add_argument("--config", action="append", required=True, help="NAME=PACKAGE:SET,...")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--gravity", action="store_true")
    ap.add_argument("--binary", action="append", default=[],
                    help="NAME=PATH: configuration NAME's adit-bench-localize")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    tool = os.path.join(a.build_dir, "bench", "localize", "adit-bench-localize")
    configs = []
    for c in a.config:
        name, _, rest = c.partition("=")
        pkg, _, sets = rest.partition(":")
        items = []
        for s in sets.split(","):  # a piece without '=' continues a list: turn_probe_m=0.5,1
            if items and "=" not in s:
                items[-1] += "," + s
            elif s:
                items.append(s)
        configs.append((name, pkg, items))
    binaries = dict(b.partition("=")[::2] for b in a.binary)
    times = {name: {"localized": [], "refused_in_map": [], "negative": []} for name, _, _ in configs}
    by_drift = {name: {} for name, _, _ in configs}
    outcomes = {name: {"correct": 0, "in_map": 0, "negatives_localized": 0, "negatives": 0}
                for name, _, _ in configs}
    with tempfile.TemporaryDirectory() as tmp:
        for rnd in range(a.rounds):
            for scen in a.scenarios.split(","):
                for name, pkg, sets in configs:
                    out = os.path.join(tmp, "r.json")
                    cmd = [binaries.get(name, tool), "--map", os.path.join(scen, pkg), "--manifest",
                           os.path.join(scen, "manifest.json"), "--out", out]
                    if a.gravity:
                        cmd.append("--gravity-aligned")
                    for s in sets:
                        cmd += ["--set", s]
                    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
                    for s in json.load(open(out))["sections"]:
                        kind = ("negative" if not s["in_map"]
                                else "localized" if s["localized"] else "refused_in_map")
                        times[name][kind].append(s["total_ms"])
                        if kind == "negative":
                            by_drift[name].setdefault(s.get("drift", "?"), []).append(s["total_ms"])
                        if rnd:
                            continue
                        o = outcomes[name]
                        if s["in_map"]:
                            o["in_map"] += 1
                            o["correct"] += bool(s["localized"] and s["t_err_m"] < 0.3
                                                 and s["r_err_deg"] < 2.0)
                        else:
                            o["negatives"] += 1
                            o["negatives_localized"] += bool(s["localized"])
    summary = {"tool": "bench/localize/run_timing.py", "scenarios": a.scenarios.split(","),
               "rounds": a.rounds, "gravity_aligned": a.gravity, "configs": {}}
    for name, pkg, sets in configs:
        summary["configs"][name] = {
            "package": pkg, "set": sets, "binary": binaries.get(name, tool),
            "outcomes": outcomes[name],
            "negative_p50_by_drift": {k: quantile(v, 0.5) for k, v in sorted(by_drift[name].items())},
            "ms": {k: {"n": len(v), "p50": quantile(v, 0.5), "p90": quantile(v, 0.9),
                       "mean": round(statistics.mean(v), 1) if v else None}
                   for k, v in times[name].items()}}
        print(name, json.dumps(summary["configs"][name]["ms"]), outcomes[name])
    with open(a.out, "w") as f:
        json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
