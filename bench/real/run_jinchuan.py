#!/usr/bin/python3
"""bench/real/run_jinchuan.py: the Localizer on the real Jinchuan mine, per split.

Packs the mine's map with `adit-map pack`, localizes the pieces of `jinchuan_pieces.py`'s
manifest with `adit-bench-localize` (6-DoF: the recording is tilted to the map), once per
configuration, and writes one small summary: per configuration and split (calibration,
held_out) the pieces, correct (localized within 0.3 m / 2 deg of the stored truth), wrong
(localized > 1 m off), localized off otherwise, refused by reason, best hypothesis right,
the pieces the truth's agreement filter dropped, and the median total time.

  bench/real/run_jinchuan.py --build-dir build --pieces bench/work/jinchuan \\
      --config default= --config fixed_band=band_sigmas=0,widen_band=0 \\
      --config before=pack:--fixed-isolated-radius,band_sigmas=0,widen_band=0 \\
      --out bench/results/localize-jinchuan.json

A configuration is NAME=ITEM[,ITEM...]: an ITEM is a `--set NAME=VALUE` of adit-bench-localize,
or pack:ARG, an argument for adit-map pack (e.g.
before=pack:--fixed-isolated-radius,band_sigmas=0,widen_band=0 is the Localizer as it was).
Standard library only. Raw per-piece output stays under --work.
"""
import argparse
import collections
import json
import os
import statistics
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MAP = os.path.join(ROOT, "..", "shared", "data", "real", "jinchuan_mine", "21_all_25_all.pcd")
CRS = "tm:lat0=38.5,lon0=102.2,k=1,x0=0,y0=0,ellps=GRS80"  # a local grid near the mine


def outcome(s):
    if s.get("localized"):
        if s["t_err_m"] < 0.3 and s["r_err_deg"] < 2.0:
            return "correct"
        return "wrong" if s["t_err_m"] > 1.0 else "localized_off"
    return s.get("reason") or "refused"


def parse_config(text):
    """NAME=ITEM,ITEM...: an ITEM pack:ARG goes to adit-map pack, any other to --set; a piece
    without '=' continues the list value before it (turn_probe_m=0.5,1)."""
    name, _, rest = text.partition("=")
    items = []
    for s in rest.split(","):
        if items and "=" not in s and not s.startswith("pack:"):
            items[-1] += "," + s
        elif s:
            items.append(s)
    pack = [s[len("pack:"):] for s in items if s.startswith("pack:")]
    sets = [s for s in items if not s.startswith("pack:")]
    return name, sets, pack


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--pieces", default=os.path.join(ROOT, "bench", "work", "jinchuan"),
                    help="jinchuan_pieces.py's --out folder (manifest.json, pieces/)")
    ap.add_argument("--work", default=os.path.join(ROOT, "bench", "work", "jinchuan-runs"))
    ap.add_argument("--config", action="append", default=[],
                    help="NAME=SET,SET... (default: one run at the defaults)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    b = lambda rel: os.path.join(os.path.abspath(a.build_dir), rel)
    os.makedirs(a.work, exist_ok=True)
    manifest = json.load(open(os.path.join(a.pieces, "manifest.json")))
    split = {s["id"]: s.get("split", "?") for s in manifest["sections"]}
    length = {s["id"]: s.get("length_m", 0) for s in manifest["sections"]}
    summary = {"tool": "bench/real/run_jinchuan.py", "pieces": len(split),
               "dropped_by_agreement": sum(1 for d in manifest.get("dropped", [])
                                           if "agree" in str(d.get("reason", ""))),
               "dropped": len(manifest.get("dropped", [])), "configs": {}}
    for text in a.config or ["default="]:
        name, sets, pack = parse_config(text)
        pkg = os.path.join(a.work, f"map_{name}.adm")
        subprocess.run([b("map_tools/adit-map"), "pack", MAP, "--crs", CRS, "-o", pkg, *pack],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        out = os.path.join(a.work, f"result_{name}.json")
        cmd = [b("bench/localize/adit-bench-localize"), "--map", pkg, "--manifest",
               os.path.join(a.pieces, "manifest.json"), "--out", out]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        rows = {}
        secs = json.load(open(out))["sections"]
        for part in ("calibration", "held_out"):
            ss = [s for s in secs if split.get(s["id"]) == part]
            c = collections.Counter(outcome(s) for s in ss)
            rows[part] = {"pieces": len(ss), "correct": c["correct"], "wrong": c["wrong"],
                          "localized_off": c["localized_off"],
                          "refused": {k: v for k, v in c.items()
                                      if k not in ("correct", "wrong", "localized_off")},
                          "best_right": sum(1 for s in ss if s.get("first_correct_hypothesis") == 0),
                          "pieces_16_30m": sum(1 for s in ss if length[s["id"]] >= 16),
                          "correct_16_30m": sum(1 for s in ss if length[s["id"]] >= 16
                                                and outcome(s) == "correct"),
                          "ms_p50": round(statistics.median(s["total_ms"] for s in ss)) if ss else None,
                          "band_m_p50": round(statistics.median(s["measured"]["band_m"] for s in ss), 3)
                          if ss else None}
        summary["configs"][name] = {"set": sets, "pack": pack, "splits": rows}
        print(name, json.dumps(rows))
    with open(a.out, "w") as f:
        json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()
