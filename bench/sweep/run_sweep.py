#!/usr/bin/python3
"""bench/sweep/run_sweep.py: the Localizer across range noise, map spacing and bent maps.

For each preset, seed and range noise one scenario is simulated (`adit-map simulate
--range-noise N --map-voxel 0.05`, every sensor and the mapping run at that noise); each map
spacing and bend is a variant of its map (`adit-bench-map-variant`: thinned to the spacing,
bent by B m at 100 m, with the truths moved by the bend the simulator applied); each variant
is packed and its sections localized (`adit-bench-localize`). Raw output stays under --work;
--out gets one small summary: per cell of noise x spacing x bend (and per sensor) the
sections, correct (localized within 0.3 m / 2 deg), wrong (localized > 1 m off), localized
off otherwise, refused by reason, negatives localized, and the median measured band.

  bench/sweep/run_sweep.py --build-dir build --out bench/results/localize-sweep.json
  bench/sweep/run_sweep.py --noises 0.03 --spacings 0.2 --bends 0 --presets regular_drift \\
      --sections 4 --negatives 1 --out /tmp/one-cell.json      # one cell, quickly
  bench/sweep/run_sweep.py --noises 0 --spacings 0 --bends 0 --sim-map-voxel 0 --sections 0 \\
      --sensors vlp16,zeb_revo,ipad --lengths 10,20,30 --seeds 4,5 --out P.json
                                   # the presets as the simulator makes them (issue 28's
                                   # "default noise" check); add --set/--pack-arg for a peer
  bench/sweep/run_sweep.py --sensors ipad --lengths 10 --bends 0 --out T.json   # tablet 10 m
  bench/sweep/run_sweep.py --excavation 10 --bends 0 --out X.json   # maps older than the mine
  bench/sweep/run_sweep.py --table SUMMARY.json   # a summary's tables as Markdown

Standard library only; cached scenarios are reused when their arguments match.
"""
import argparse
import collections
import json
import os
import statistics
import subprocess
import sys
import time

BENCH = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(BENCH)
PRESETS = ["regular_drift", "intersection", "curved_drift", "irregular_ceiling", "railing_sump"]
DEFAULT_SENSORS, DEFAULT_LENGTHS = "vlp16,zeb_revo", "20,30"


def log(msg):
    print(f"[sweep {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def scenario_tag(a, preset, seed, noise):
    """Names a scenario; sensors, lengths and excavation only when not the defaults."""
    tag = f"{preset}_s{seed}_n{noise:g}_k{a.sections}_m{a.sim_map_voxel:g}"
    if a.excavation > 0:
        tag += f"_x{a.excavation:g}"
    if (a.sensors, a.lengths) != (DEFAULT_SENSORS, DEFAULT_LENGTHS):
        tag += "_" + a.sensors.replace(",", "+") + "_" + a.lengths.replace(",", "+")
    return tag


def simulate(b, a, preset, seed, noise, work):
    """noise 0: each sensor's own; --sim-map-voxel 0: the simulator's default map spacing."""
    out = os.path.join(work, "scenarios", scenario_tag(a, preset, seed, noise))
    args = ["simulate", "--preset", preset, "--seed", str(seed)]
    if noise > 0:
        args += ["--range-noise", str(noise)]
    if a.excavation > 0:
        args += ["--excavation", str(a.excavation)]
    if a.sim_map_voxel > 0:
        args += ["--map-voxel", str(a.sim_map_voxel)]
    args += ["--sensors", *a.sensors.split(","), "--lengths", *a.lengths.split(","),
             "--sections", str(a.sections), "--negatives", str(a.negatives),
             "--raw-frames", "none", "--quiet"]
    stamp = os.path.join(out, "args.json")
    if os.path.exists(stamp) and json.load(open(stamp)) == args:
        return os.path.join(out, "manifest.json")
    log(f"simulate {preset} seed {seed} noise {noise}")
    run([b("map_tools/adit-map"), *args, "--out", out])
    json.dump(args, open(stamp, "w"))
    return os.path.join(out, "manifest.json")


def cell_run(b, a, manifest, spacing, bend, tag, work):
    vdir = os.path.join(work, "variants", f"{tag}_v{spacing:g}_b{bend:g}_{a.label}")
    result = os.path.join(vdir, f"result_{a.label}.json")
    if os.path.exists(result) and not a.fresh:
        return json.load(open(result))
    run([b("bench/sweep/adit-bench-map-variant"), "--manifest", manifest, "--out", vdir,
         "--map-voxel", str(spacing), "--bend-m", str(bend)])
    vman = os.path.join(vdir, "manifest.json")
    pkg = os.path.join(vdir, "map.adm")
    run([b("map_tools/adit-map"), "pack", os.path.join(vdir, "map_grid.las"), "--trajectory",
         os.path.join(vdir, "trajectory_grid.tum"), "--crs", "EPSG:32652", "-o", pkg,
         *a.pack_arg])
    cmd = [b("bench/localize/adit-bench-localize"), "--map", pkg, "--manifest", vman,
           "--out", result, "--seed", "1"]
    if a.gravity:
        cmd.append("--gravity-aligned")
    for s in a.set:
        cmd += ["--set", s]
    run(cmd)
    return json.load(open(result))


def outcome(s):
    if not s.get("in_map", True):
        return "negative_localized" if s.get("localized") else "negative_refused"
    if s.get("localized"):
        t, r = s.get("t_err_m"), s.get("r_err_deg")
        if t is not None and t < 0.3 and r < 2.0:
            return "correct"
        return "wrong" if t is None or t > 1.0 else "localized_off"
    return s.get("reason") or "refused"


def summarize(cells):
    out = []
    for key, secs in sorted(cells.items()):
        noise, spacing, bend, sensor = key
        c = collections.Counter(outcome(s) for s in secs)
        pos = [s for s in secs if s.get("in_map", True)]
        bands = [s["measured"]["band_m"] for s in secs if s.get("measured")]
        ms = [s["total_ms"] for s in pos if s.get("total_ms") is not None]
        out.append({"noise_m": noise, "spacing_m": spacing, "bend_m": bend, "sensor": sensor,
                    "sections": len(pos), "negatives": len(secs) - len(pos),
                    "correct": c["correct"],
                    "correct_share": round(c["correct"] / len(pos), 3) if pos else None,
                    "wrong": c["wrong"], "localized_off": c["localized_off"],
                    "refused": {k: v for k, v in c.items() if k not in
                                ("correct", "wrong", "localized_off", "negative_localized",
                                 "negative_refused")},
                    "best_right": sum(1 for s in pos if s.get("first_correct_hypothesis") == 0),
                    "negatives_localized": c["negative_localized"],
                    "band_m_p50": round(statistics.median(bands), 4) if bands else None,
                    "ms_p50": round(statistics.median(ms)) if ms else None})
    return out


def markdown(summary, sensor="all"):
    """Tables of correct / sections per noise (rows) x spacing (columns), one per bend."""
    cells = [c for c in summary["cells"] if c["sensor"] == sensor]
    spacings = sorted({c["spacing_m"] for c in cells})
    lines = []
    for bend in sorted({c["bend_m"] for c in cells}):
        lines += [f"Bend {bend:g} m at 100 m ({sensor}): correct / in-map sections "
                  "(wrong > 1 m; negatives localized / negatives)", "",
                  "| noise \\ spacing | " + " | ".join(f"{s:g} m" for s in spacings) + " |",
                  "|---|" + "---|" * len(spacings)]
        for noise in sorted({c["noise_m"] for c in cells}):
            row = []
            for sp in spacings:
                c = next((c for c in cells if c["noise_m"] == noise and c["spacing_m"] == sp
                          and c["bend_m"] == bend), None)
                row.append("–" if c is None else
                           f"{c['correct']}/{c['sections']} ({c['wrong']}; "
                           f"{c['negatives_localized']}/{c['negatives']})")
            lines.append(f"| {noise:g} m | " + " | ".join(row) + " |")
        lines.append("")
    return "\n".join(lines)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--table":  # a summary's tables as Markdown
        summary = json.load(open(sys.argv[2]))
        for sensor in ["all"] + sorted({c["sensor"] for c in summary["cells"]} - {"all"}):
            print(markdown(summary, sensor))
        return
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--work", default=os.path.join(BENCH, "work", "sweep"))
    ap.add_argument("--out", required=True, help="summary JSON to write")
    ap.add_argument("--presets", default=",".join(PRESETS))
    ap.add_argument("--seeds", default="4")
    ap.add_argument("--noises", default="0.01,0.02,0.03,0.05")
    ap.add_argument("--spacings", default="0.05,0.1,0.2,0.3")
    ap.add_argument("--bends", default="0,1")
    ap.add_argument("--sensors", default=DEFAULT_SENSORS)
    ap.add_argument("--lengths", default=DEFAULT_LENGTHS)
    ap.add_argument("--excavation", type=float, default=0,
                    help="m the mine advanced past every dead end since the mapping run "
                         "(adit-map simulate --excavation): sections cross the old faces")
    ap.add_argument("--sections", type=int, default=8,
                    help="in-map sections per scenario (0: one per sensor and length)")
    ap.add_argument("--sim-map-voxel", type=float, default=0.05,
                    help="the simulated map's spacing before the variants thin it (0: the "
                         "simulator's default); --spacings 0 keeps it")
    ap.add_argument("--pack-arg", action="append", default=[],
                    help="an argument for adit-map pack (e.g. --pack-arg=--fixed-isolated-radius)")
    ap.add_argument("--negatives", type=int, default=2)
    ap.add_argument("--gravity", action="store_true", help="gravity-aligned (default 6-DoF)")
    ap.add_argument("--set", action="append", default=[], help="NAME=VALUE for the Localizer")
    ap.add_argument("--label", default="default", help="names this configuration's results")
    ap.add_argument("--fresh", action="store_true", help="localize again even if cached")
    a = ap.parse_args()
    b = lambda rel: os.path.join(os.path.abspath(a.build_dir), rel)
    work = os.path.abspath(a.work)
    os.makedirs(work, exist_ok=True)
    cells = collections.defaultdict(list)
    started = time.time()
    for seed in [int(s) for s in a.seeds.split(",")]:
        for noise in [float(x) for x in a.noises.split(",")]:
            for preset in a.presets.split(","):
                manifest = simulate(b, a, preset, seed, noise, work)
                tag = scenario_tag(a, preset, seed, noise)
                for spacing in [float(x) for x in a.spacings.split(",")]:
                    for bend in [float(x) for x in a.bends.split(",")]:
                        res = cell_run(b, a, manifest, spacing, bend, tag, work)
                        for s in res["sections"]:
                            s["preset"] = preset
                            cells[(noise, spacing, bend, "all")].append(s)
                            cells[(noise, spacing, bend, s.get("sensor", "?"))].append(s)
                        got = collections.Counter(outcome(s) for s in res["sections"])
                        log(f"{tag} spacing {spacing} bend {bend}: {dict(got)}")
    summary = {"tool": "bench/sweep/run_sweep.py", "args": vars(a),
               "minutes": round((time.time() - started) / 60, 1), "cells": summarize(cells)}
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(summary, f, indent=1)
    for c in summary["cells"]:
        if c["sensor"] == "all":
            log(f"noise {c['noise_m']} spacing {c['spacing_m']} bend {c['bend_m']}: "
                f"{c['correct']}/{c['sections']} correct, {c['wrong']} wrong, "
                f"negatives {c['negatives_localized']}/{c['negatives']} localized, "
                f"band {c['band_m_p50']}")


if __name__ == "__main__":
    main()
