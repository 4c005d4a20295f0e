#!/usr/bin/python3
"""bench/report.py RESULTS.json [--out BENCHMARK.md] [--plots DIR]

Turns one bench/run results file into BENCHMARK.md (tables) and PNG plots. Every number
it prints comes from that file; nothing is carried over from other runs.
"""
import argparse
import math
import os
import statistics
import sys

import json

VERDICT_NOTE = ("Errors are those of the best answer (Adit's first hypothesis, whatever its verdict; "
                "Open3D's only answer) against the simulator's ground truth, in grid coordinates. "
                "A section counts as a **success** when Adit says `localized: true` and its pose is "
                "within the threshold of the truth; Open3D has no verdict, so its every answer counts "
                "and success is the error alone.")


def pct(xs, q):
    xs = sorted(x for x in xs if x is not None and math.isfinite(x))
    if not xs:
        return None
    k = (len(xs) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return xs[lo] + (xs[hi] - xs[lo]) * (k - lo)


def f(x, nd=2, unit=""):
    if x is None:
        return "–"
    if isinstance(x, float) and not math.isfinite(x):
        return "–"
    return f"{x:.{nd}f}{unit}"


def rate(k, n):
    return f"{k}/{n} ({100.0 * k / n:.0f}%)" if n else "–"


def within(s, t, r):
    return (s.get("t_err_m") is not None and s.get("r_err_deg") is not None
            and s["t_err_m"] < t and s["r_err_deg"] < r)


def classify(s, thr):
    """How an in-map section ended: the verdict and whether the best hypothesis was right."""
    t, r = thr
    ok = within(s, t, r)
    if s.get("localized"):
        return "correct" if ok else "false_accept"
    if s.get("reason") == "ambiguous":
        return "ambiguous_best_right" if ok else "ambiguous_best_wrong"
    return f"{s.get('reason')}_best_right" if ok else f"{s.get('reason')}"


def failure_kind(s, thr):
    """For an in-map section whose best hypothesis is wrong: what kind of wrong."""
    if s.get("t_err_m") is None:
        return "no estimate"
    if within(s, *thr):
        return "right"
    if s["r_err_deg"] > 150:
        return "reversed (~180 deg)"
    if s["r_err_deg"] < 5:
        return "shifted along/into another drift (rotation right)"
    return "wrong orientation"


def adit_rows(runs, thr, tight):
    """Aggregates over Adit sections: the in-map ones and the negatives."""
    secs = [s for r in runs for s in r["sections"]]
    pos = [s for s in secs if s.get("in_map", True)]
    neg = [s for s in secs if not s.get("in_map", True)]
    loc = [s for s in pos if s.get("localized")]
    d = dict(n=len(pos), neg=len(neg))
    d["success"] = sum(1 for s in loc if within(s, *thr))
    d["tight"] = sum(1 for s in loc if within(s, *tight))
    d["best_right"] = sum(1 for s in pos if within(s, *thr))
    d["any_right"] = sum(1 for s in pos if s.get("first_correct_hypothesis", -1) >= 0)
    d["localized"] = len(loc)
    d["fa_pos"] = sum(1 for s in loc if not within(s, *thr))
    d["fa_neg"] = sum(1 for s in neg if s.get("localized"))
    amb = [s for s in pos if s.get("reason") == "ambiguous"]
    d["amb"] = len(amb)
    d["amb_right"] = sum(1 for s in amb if within(s, *thr))
    d["amb_neg"] = sum(1 for s in neg if s.get("reason") == "ambiguous")
    # Errors of the best hypothesis of every in-map section, whatever the verdict.
    te = [s["t_err_m"] for s in pos if s.get("t_err_m") is not None]
    re = [s["r_err_deg"] for s in pos if s.get("r_err_deg") is not None]
    d["t50"], d["t95"], d["r50"], d["r95"] = pct(te, .5), pct(te, .95), pct(re, .5), pct(re, .95)
    d["bt50"] = d["t50"]
    d["rmse50"] = pct([s.get("inlier_rmse_m") for s in loc], .5)
    lat = [s["total_ms"] / 1000 for s in secs if s.get("total_ms") is not None]
    d["l50"], d["l95"] = pct(lat, .5), pct(lat, .95)
    d["rss"] = max([s.get("peak_rss_mb", 0) for s in secs] or [0])
    d["refused"] = sum(1 for s in secs if s.get("error"))
    return d


def peer_rows(p, thr, tight):
    qs = p["queries"]
    pos = [q for q in qs if q.get("in_map", True)]
    neg = [q for q in qs if not q.get("in_map", True)]
    d = dict(n=len(pos), neg=len(neg))
    d["success"] = sum(1 for q in pos if within(q, *thr))
    d["tight"] = sum(1 for q in pos if within(q, *tight))
    d["best_right"] = d["success"]
    d["localized"] = len(pos)
    d["fa_pos"] = len(pos) - d["success"]
    d["fa_neg"] = len(neg)  # no verdict: it always answers
    te = [q["t_err_m"] for q in pos]
    re = [q["r_err_deg"] for q in pos]
    d["t50"], d["t95"], d["r50"], d["r95"] = pct(te, .5), pct(te, .95), pct(re, .5), pct(re, .95)
    d["rmse50"] = pct([q["inlier_rmse_m"] for q in pos], .5)
    lat = [q["total_s"] for q in qs]
    d["l50"], d["l95"] = pct(lat, .5), pct(lat, .95)
    return d


HEAD = ("| row | in-map queries | success <0.3 m/2° | tight <0.1 m/0.5° | best answer right (verdict aside) | "
        "best answer t err median / p95 (m) | r err median / p95 (°) | median inlier RMSE (m) | "
        "wrong answers given as localized | false accepts on negatives | latency p50 / p95 (s) |"
        "\n|---|---|---|---|---|---|---|---|---|---|---|")


def row_line(name, d):
    return (f"| {name} | {d['n']} | {rate(d['success'], d['n'])} | {rate(d['tight'], d['n'])} | "
            f"{rate(d['best_right'], d['n'])} | {f(d['t50'])} / {f(d['t95'])} | {f(d['r50'])} / {f(d['r95'])} | {f(d['rmse50'], 3)} | "
            f"{rate(d['fa_pos'], d['localized'])} | {rate(d['fa_neg'], d['neg'])} | "
            f"{f(d['l50'])} / {f(d['l95'])} |")


def plots(res, thr, outdir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    os.makedirs(outdir, exist_ok=True)
    made = []

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, name), dpi=110)
        plt.close(fig)
        return name

    grav = [r for r in res["runs"] if r["variant"] == "gravity" and not r.get("real")]
    # 1. CDF of translation error (best hypothesis / answer) per row.
    fig, ax = plt.subplots(figsize=(6.4, 4))
    series = [("Adit gravity (best hypothesis)",
               [s["t_err_m"] for r in grav for s in r["sections"]
                if s.get("in_map", True) and s.get("t_err_m") is not None])]
    for p in res["peers"]:
        series.append((f"Open3D {p['row']}", [q["t_err_m"] for q in p["queries"] if q.get("in_map", True)]))
    for name, xs in series:
        xs = sorted(max(x, 1e-3) for x in xs)
        if xs:
            ax.step(xs, [(i + 1) / len(xs) for i in range(len(xs))], where="post", label=f"{name} (n={len(xs)})")
    ax.axvline(thr[0], color="grey", ls="--", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("translation error (m)")
    ax.set_ylabel("share of in-map sections")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    made.append(save(fig, "error_cdf.png"))
    # 2. Latency per stage (median), Adit variants and Open3D rows.
    fig, ax = plt.subplots(figsize=(7.6, 4))
    bars = []
    for v in sorted({r["variant"] for r in res["runs"] if not r.get("real")}):
        secs = [s for r in res["runs"] if r["variant"] == v and not r.get("real") for s in r["sections"]]
        stages = {}
        for s in secs:
            for k, ms in s.get("stages_ms", {}).items():
                stages.setdefault(k, []).append(ms / 1000)
        bars.append((f"Adit {v}", {k: statistics.median(x) for k, x in stages.items()}))
    for p in res["peers"]:
        st = {}
        for q in p["queries"]:
            for k, sv in q["stages_s"].items():
                st.setdefault(k, []).append(sv)
        bars.append((f"Open3D {p['row']}", {k: statistics.median(x) for k, x in st.items()}))
    canon = ["downsample", "normals", "features", "fpfh", "matching", "ransac", "icp_coarse",
             "icp_fine", "icp", "verification", "verdict"]
    found = {k for _, st in bars for k in st}
    keys = [k for k in canon if k in found] + sorted(found - set(canon))
    colors = plt.get_cmap("tab20").colors
    bottom = [0.0] * len(bars)
    for i, k in enumerate(keys):
        vals = [st.get(k, 0) for _, st in bars]
        ax.barh(range(len(bars)), vals, left=bottom, label=k, color=colors[i % len(colors)])
        bottom = [b + v for b, v in zip(bottom, vals)]
    ax.set_yticks(range(len(bars)))
    ax.set_yticklabels([b[0] for b in bars], fontsize=7)
    ax.set_xlabel("median seconds per query, by stage")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    made.append(save(fig, "latency_stages.png"))
    # 3. Outcome per preset (gravity runs), stacked.
    presets = sorted({r["scenario"] for r in grav})
    cats = ["correct", "false_accept", "ambiguous_best_right", "ambiguous_best_wrong",
            "other reason, best right", "other reason, best wrong"]
    counts = {c: [] for c in cats}
    for p in presets:
        secs = [s for r in grav if r["scenario"] == p for s in r["sections"] if s.get("in_map", True)]
        cl = [classify(s, thr) for s in secs]
        cl = [x if x in cats else ("other reason, best right" if x.endswith("_best_right")
                                   else "other reason, best wrong") for x in cl]
        for c in cats:
            counts[c].append(cl.count(c))
    fig, ax = plt.subplots(figsize=(6.4, 4))
    bottom = [0] * len(presets)
    for c in cats:
        ax.bar(range(len(presets)), counts[c], bottom=bottom, label=c)
        bottom = [b + v for b, v in zip(bottom, counts[c])]
    ax.set_xticks(range(len(presets)))
    ax.set_xticklabels(presets, rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("in-map sections")
    ax.legend(fontsize=7)
    made.append(save(fig, "outcomes_by_scenario.png"))
    # 4. Error scatter: translation vs rotation, best hypotheses.
    fig, ax = plt.subplots(figsize=(6.4, 4))
    xs = [(max(s["t_err_m"], 1e-3), max(s["r_err_deg"], 1e-3), s.get("localized"))
          for r in grav for s in r["sections"] if s.get("in_map", True) and s.get("t_err_m") is not None]
    ax.scatter([x[0] for x in xs if x[2]], [x[1] for x in xs if x[2]], s=14, label="Adit localized")
    ax.scatter([x[0] for x in xs if not x[2]], [x[1] for x in xs if not x[2]], s=14, marker="x",
               label="Adit not localized (best hypothesis)")
    for p in res["peers"]:
        ax.scatter([max(q["t_err_m"], 1e-3) for q in p["queries"] if q.get("in_map", True)],
                   [max(q["r_err_deg"], 1e-3) for q in p["queries"] if q.get("in_map", True)],
                   s=14, marker="^", label=f"Open3D {p['row']}")
    ax.axvline(thr[0], color="grey", ls="--", lw=0.8)
    ax.axhline(thr[1], color="grey", ls="--", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("translation error (m)")
    ax.set_ylabel("rotation error (°)")
    ax.legend(fontsize=7)
    made.append(save(fig, "error_scatter.png"))
    return made


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--out", default="BENCHMARK.md")
    ap.add_argument("--plots", default="bench/plots")
    a = ap.parse_args()
    with open(a.results) as fh:
        res = json.load(fh)
    thr = tuple(res["thresholds"]["success"])
    tight = tuple(res["thresholds"]["tight"])
    m = res["machine"]
    L = []
    w = L.append
    w("# Adit benchmark\n")
    w(f"Generated by `bench/run` (matrix `{res['matrix']}`) from `{os.path.relpath(a.results, os.path.dirname(os.path.abspath(a.out)) or '.')}`. "
      f"Every number below comes from that one run.\n")
    w(f"- commit `{res['commit']}`{' (with uncommitted changes)' if res.get('dirty') else ''}, {res['date']}")
    w(f"- machine: {m['nproc']} cores, {m['cpu']}, {m['mem_mb']} MB RAM, Linux {m['kernel']}; "
      f"load average at start {', '.join(f'{x:.1f}' for x in m['loadavg'])} "
      f"(the machine was shared: latencies include waiting for a core)")
    w(f"- wall time {res.get('wall_s', 0) / 60:.1f} min")
    if res.get("skipped"):
        w(f"- **not run** (past the run's deadline `{res.get('deadline')}`): " + "; ".join(res["skipped"]))
    if res.get("problems_external"):
        w(f"- **steps that failed**: " + "; ".join(res["problems_external"]))
    if res.get("problems"):
        w(f"- **harness problems**: " + "; ".join(res["problems"]))
    w("")
    w(VERDICT_NOTE + " Negatives are sections from drifts that are not in the map: any "
      "`localized: true` for them is a false accept.\n")

    grav = [r for r in res["runs"] if r["variant"] == "gravity" and not r.get("real")]
    six = [r for r in res["runs"] if r["variant"] == "6dof" and not r.get("real")]
    # Headline
    w("## Headline\n")
    w(HEAD)
    w(row_line("Adit, gravity-aligned, all scenarios", adit_rows(grav, thr, tight)))
    if six:
        w(row_line(f"Adit, free 6-DoF ({len(six)} scenarios)", adit_rows(six, thr, tight)))
    subset_ids = set()
    for p in res["peers"]:
        subset_ids |= {(q["scenario"], q["id"]) for q in p["queries"]}
    sub = [dict(r, sections=[s for s in r["sections"] if (r["scenario"], s["id"]) in subset_ids]) for r in grav]
    dsub = adit_rows(sub, thr, tight)
    if subset_ids:
        w(row_line(f"Adit, gravity-aligned, on the Open3D subset", dsub))
    prow = {}
    for p in res["peers"]:
        prow[p["row"]] = peer_rows(p, thr, tight)
        label = ("Open3D, seed paper's parameters" if p["row"] == "paper"
                 else "Open3D, tuned fairly (radius FPFH, oriented normals)")
        w(row_line(label, prow[p["row"]]))
    w("")
    if res["peers"]:
        n = len(res["peers"][0]["queries"])
        w(f"Open3D ran on an evenly spread subset of **{n} sections** (of "
          f"{sum(len(r['sections']) for r in grav)} in the gravity runs), the same files Adit got; "
          f"its map features were computed once per map and are not in its query time. Open3D "
          f"{res['peers'][0].get('open3d_version', '')}.\n")
        w("Ratios on that subset (Open3D ÷ Adit):\n")
        w("| Open3D row | latency p50 | success | median t err (best answer) |\n|---|---|---|---|")
        for row, d in prow.items():
            sp = d["l50"] / dsub["l50"] if d["l50"] and dsub["l50"] else None
            su = (f"{d['success']} vs {dsub['success']}")
            bt = pct([q["t_err_m"] for p in res["peers"] if p["row"] == row for q in p["queries"]
                      if q.get("in_map", True)], .5)
            er = bt / dsub["bt50"] if bt is not None and dsub.get("bt50") else None
            w(f"| {row} | {'–' if sp is None else f'{sp:.3g}'}× | {su} | "
              f"{'–' if er is None else f'{er:.3g}'}× |")
        w("")

    # Outcomes per scenario
    w("## Adit outcomes per scenario (gravity-aligned)\n")
    w("Outcome of every in-map section: `correct` = localized and within 0.3 m / 2°; "
      "`false_accept` = localized but wrong; `ambiguous_best_right/wrong` = reported ambiguous, "
      "best hypothesis right/wrong; other reasons as the Localizer gave them (with `_best_right` "
      "when its best hypothesis was nevertheless right). `any hyp.` = a correct pose among the "
      "returned hypotheses.\n")
    w("| scenario | in-map | correct | outcomes | any hyp. right | negatives localized | "
      "median best-hyp. t err (m) | truth support (min) |\n|---|---|---|---|---|---|---|---|")
    for r in grav:
        pos = [s for s in r["sections"] if s.get("in_map", True)]
        neg = [s for s in r["sections"] if not s.get("in_map", True)]
        cl = [classify(s, thr) for s in pos]
        out = ", ".join(f"{c} {cl.count(c)}" for c in sorted(set(cl)))
        anyr = sum(1 for s in pos if s.get("first_correct_hypothesis", -1) >= 0)
        w(f"| {r['scenario']} | {len(pos)} | {cl.count('correct')} | {out} | {anyr} | "
          f"{sum(1 for s in neg if s.get('localized'))}/{len(neg)} | "
          f"{f(pct([s.get('t_err_m') for s in pos], .5))} | "
          f"{f(min([s.get('truth_support', 0) for s in pos] or [0]))} |")
    w("")
    w("`truth support` checks the ground truth itself: the share of scan points the true pose "
      "puts within 0.1 m of the map surface (negatives excluded).\n")

    # How the failures fail
    w("## How the failures fail (gravity-aligned, in-map sections)\n")
    kinds = {}
    for r in grav:
        for s in r["sections"]:
            if s.get("in_map", True):
                kinds.setdefault(failure_kind(s, thr), []).append(f"{r['scenario']}/{s['id']}")
    w("| best hypothesis | sections | examples |\n|---|---|---|")
    for k, v in sorted(kinds.items(), key=lambda kv: -len(kv[1])):
        w(f"| {k} | {len(v)} | {', '.join(v[:4])}{' …' if len(v) > 4 else ''} |")
    w("")

    # Per sensor and length
    w("## Per sensor and length (gravity-aligned)\n")
    w("| sensor | length (m) | in-map | correct | ambiguous | any hyp. right | median best-hyp. t err (m) | "
      "latency p50 (s) |\n|---|---|---|---|---|---|---|---|")
    groups = {}
    for r in grav:
        for s in r["sections"]:
            if s.get("in_map", True):
                groups.setdefault((s.get("sensor"), s.get("length_m")), []).append(s)
    for (sen, ln), ss in sorted(groups.items(), key=lambda kv: (str(kv[0][0]), kv[0][1] or 0)):
        w(f"| {sen} | {f(ln, 0)} | {len(ss)} | {sum(1 for s in ss if classify(s, thr) == 'correct')} | "
          f"{sum(1 for s in ss if s.get('reason') == 'ambiguous')} | "
          f"{sum(1 for s in ss if s.get('first_correct_hypothesis', -1) >= 0)} | "
          f"{f(pct([s.get('t_err_m') for s in ss], .5))} | "
          f"{f(pct([s['total_ms'] / 1000 for s in ss], .5))} |")
    w("")

    # Variants
    w("## Variants: 6-DoF, prior, degraded inputs\n")
    w("Each variant against the gravity-aligned run **on the same sections**. prior = a 30 m "
      "sphere centred 10 m (horizontally) from the true scanner position; noise2x = Gaussian "
      "noise added so the total is twice the sensor's range noise (isotropic, σ·√3 added); "
      "outliers5 = uniform points in the scan's bounding box making 5% of the cloud. Moving "
      "objects (a person and a vehicle) and dust clouds are in **every** simulated section.\n")
    w(HEAD.replace("| row |", "| scenario / variant |"))
    shown = set()
    for r in res["runs"]:
        if r["variant"] == "gravity" or r.get("real"):
            continue
        ids = {s["id"] for s in r["sections"]}
        base = [dict(g, sections=[s for s in g["sections"] if s["id"] in ids])
                for g in grav if g["scenario"] == r["scenario"]]
        shared = sum(len(b["sections"]) for b in base)
        key = (r["scenario"], frozenset(ids))
        if base and shared and key not in shown:  # the baseline once per scenario and sections
            shown.add(key)
            note = "same sections" if shared == len(ids) else f"only {shared} of its {len(ids)} sections"
            w(row_line(f"{r['scenario']} gravity ({note})", adit_rows(base, thr, tight)))
        w(row_line(f"{r['scenario']} {r['variant']}", adit_rows([r], thr, tight)))
    w("")
    exc = [r for r in grav if r["scenario"].endswith("_excavated")]
    if exc:
        w("**A map that predates new excavation** (`adit-map simulate --excavation 10`): every "
          "dead-end heading advanced 10 m after the mapping run; the map holds the old face and "
          "nothing past it, and every in-map section is taken across an old face, so part of each "
          "scan is rock the map never saw. Beside it, the same preset and seed with an up-to-date "
          "map (other sections, placed anywhere in the mine):\n")
        w(HEAD.replace("| row |", "| scenario |"))
        for r in exc:
            base = r["scenario"][: -len("_excavated")]
            w(row_line(f"{base} (map up to date)", adit_rows([g for g in grav if g["scenario"] == base], thr, tight)))
            w(row_line(f"{r['scenario']} (map predates 10 m of excavation)", adit_rows([r], thr, tight)))
        w("")
    else:
        w("Not run: **a map that predates new excavation** (no `_excavated` scenario in this matrix).\n")

    # Ambiguity
    w("## Ambiguity: when it is reported, was it right to be?\n")
    alls = [s for r in res["runs"] if not r.get("real") for s in r["sections"]]
    amb = [s for s in alls if s.get("reason") == "ambiguous"]
    ar = sum(1 for s in amb if s.get("in_map", True) and within(s, *thr))
    aw = sum(1 for s in amb if s.get("in_map", True) and not within(s, *thr))
    an = sum(1 for s in amb if not s.get("in_map", True))
    ah = sum(1 for s in amb if s.get("in_map", True) and s.get("first_correct_hypothesis", -1) >= 0)
    w(f"Over all runs: {len(amb)} of {len(alls)} answers were `ambiguous`. Of these, "
      f"{ar} had a correct best hypothesis (the verdict was over-cautious), {aw} a wrong one on an "
      f"in-map section (right to refuse; the truth was among the hypotheses in {ah}), and {an} were "
      f"negatives (right to refuse).\n")

    # Latency and resources
    w("## Latency per stage (s), memory, pack and load\n")
    order = ["downsample", "normals", "features", "matching", "ransac", "icp_coarse", "icp_fine",
             "icp", "verification", "verdict"]
    found = {k for r in res["runs"] for s in r["sections"] for k in s.get("stages_ms", {})}
    stage_names = [k for k in order if k in found] + sorted(found - set(order))
    w("Adit's stages as its Localizer names them (median / p95 seconds); Open3D's features "
      "column holds its downsampling, normals and FPFH.\n")
    w("| variant | queries | " + " | ".join(stage_names)
      + " | end to end p50 / p95 | peak RSS (MB) |\n|---|---|" + "---|" * len(stage_names) + "---|---|")
    for v in sorted({r["variant"] for r in res["runs"] if not r.get("real")}):
        secs = [s for r in res["runs"] if r["variant"] == v and not r.get("real") for s in r["sections"]]
        cells = []
        for st in stage_names:
            xs = [s["stages_ms"][st] / 1000 for s in secs if st in s.get("stages_ms", {})]
            cells.append(f"{f(pct(xs, .5))} / {f(pct(xs, .95))}")
        tot = [s["total_ms"] / 1000 for s in secs]
        w(f"| Adit {v} | {len(secs)} | " + " | ".join(cells) +
          f" | {f(pct(tot, .5))} / {f(pct(tot, .95))} | {f(max(s.get('peak_rss_mb', 0) for s in secs), 0)} |")
    for p in res["peers"]:
        st = lambda k: [q["stages_s"].get(k, 0) for q in p["queries"]]
        feat = [q["prep_s"] for q in p["queries"]]
        tot = [q["total_s"] for q in p["queries"]]
        cells = []
        for k in stage_names:
            if k == "features":
                cells.append(f"{f(pct(feat, .5))} / {f(pct(feat, .95))}")
            elif k in ("ransac", "icp_fine"):
                xs = st("ransac" if k == "ransac" else "icp")
                cells.append(f"{f(pct(xs, .5))} / {f(pct(xs, .95))}" + ("" if k == "ransac" else " (ICP)"))
            else:
                cells.append("–")
        w(f"| Open3D {p['row']} | {len(p['queries'])} | " + " | ".join(cells) +
          f" | {f(pct(tot, .5))} / {f(pct(tot, .95))} | – |")
    w("")
    w("| scenario | map points (input) | package | pack (s) | load + Localizer set-up (s) | simulate (s) |\n|---|---|---|---|---|---|")
    seen = set()
    for r in res["runs"]:
        if r["scenario"] in seen:
            continue
        seen.add(r["scenario"])
        sc = res["scenarios"].get(r["scenario"], {})
        mp = r["map"]
        w(f"| {r['scenario']} | {sc.get('map_points', '–')} | {mp['points']} points, "
          f"{mp['file_bytes'] / 1e6:.1f} MB | {f(sc.get('pack_s'), 1)} | "
          f"{f(mp['load_ms'] / 1000)} (package {f(mp['package_load_ms'] / 1000)}) | "
          f"{f(sc.get('simulate_s'), 0) if sc.get('simulate_s') else 'cached'} |")
    w("")
    if res.get("map_packages"):
        w("Map packages (`bench/map/bench_map`, best of 3 loads; targets: pack ≤ 30 s, load ≤ 0.5 s "
          "for ~1e5 points). *Load* maps the file, checks every checksum, restores the stored FPFH "
          "index and builds the point kd-tree and the occupancy octree; the last column is the "
          "same load when the FPFH index has to be built instead (a loader asking for another "
          "index config, or a package without one).\n")
        w("| input | input points | package | pack (s): downsample / normals / FPFH / occupancy / "
          "write | load (s) | load building the FPFH index (s) |\n|---|---|---|---|---|---|")
        for mp in res["map_packages"]:
            b = mp["build_seconds"]
            w(f"| {mp['name']} | {mp['input_points']} | {mp['map_points']} points, "
              f"{mp['file_bytes'] / 1e6:.1f} MB | {f(mp['pack_seconds'], 1)}: {f(b['downsample'])} / "
              f"{f(b['normals'])} / {f(b['fpfh'])} / {f(b['occupancy'])} / {f(mp['write_seconds'])} | "
              f"{f(mp['load_seconds'])} | {f(mp['load_seconds_building_feature_index'])} |")
        w("")

    # Real pairs
    real = [r for r in res["runs"] if r.get("real")]
    if real:
        w("## Real pairs (reference transforms from registration, good to a few cm)\n")
        w("The target cloud is packed as a map (sensor at its origin), the source localized against it.\n")
        w("| pair | variant | localized / reason | t err (m) | r err (°) | inlier RMSE (m) | latency (s) |\n|---|---|---|---|---|---|---|")
        for r in real:
            for s in r["sections"]:
                w(f"| {s['id']} | {r['variant']} | {'yes' if s.get('localized') else s.get('reason')} | "
                  f"{f(s.get('t_err_m'), 3)} | {f(s.get('r_err_deg'))} | {f(s.get('inlier_rmse_m'), 3)} | "
                  f"{f(s['total_ms'] / 1000)} |")
        w("")

    # Side by side per query
    if res["peers"]:
        w("## Side by side, per query (Open3D subset)\n")
        rows = {}
        for p in res["peers"]:
            for q in p["queries"]:
                rows.setdefault((q["scenario"], q["id"]), {})[p["row"]] = q
        adit = {(r["scenario"], s["id"]): s for r in grav for s in r["sections"]}
        w("| section | Adit verdict | Adit t / r err | Adit s | " +
          " | ".join(f"Open3D {p['row']} t / r err, s" for p in res["peers"]) + " |")
        w("|---|---|---|---|" + "---|" * len(res["peers"]))
        for k, v in rows.items():
            s = adit.get(k, {})
            cells = []
            for p in res["peers"]:
                q = v.get(p["row"])
                cells.append(f"{f(q['t_err_m'])} m / {f(q['r_err_deg'], 1)}°, {f(q['total_s'], 1)}" if q else "–")
            w(f"| {k[0]}/{k[1]} | {'localized' if s.get('localized') else s.get('reason')} | "
              f"{f(s.get('t_err_m'))} m / {f(s.get('r_err_deg'), 1)}° | {f(s.get('total_ms', 0) / 1000, 1)} | "
              + " | ".join(cells) + " |")
        w("")

    made = plots(res, thr, a.plots)
    if made:
        w("## Plots\n")
        rel = os.path.relpath(a.plots, os.path.dirname(os.path.abspath(a.out)))
        for p in made:
            w(f"![{p}]({rel}/{p})\n")
    w("## Reproduce\n")
    w("```sh\nbench/run                    # full matrix (builds adit-map and adit-bench-localize first)\n"
      "bench/run --matrix standard  # the smaller matrix\nbench/run --quick --build-dir build   # harness smoke test (part of the test command)\n```")
    with open(a.out, "w") as fh:
        fh.write("\n".join(L) + "\n")
    print(f"report: {a.out}, {len(made)} plots in {a.plots}", file=sys.stderr)


if __name__ == "__main__":
    main()
