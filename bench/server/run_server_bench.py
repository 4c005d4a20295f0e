#!/usr/bin/python3
"""End-to-end latency and throughput of the real adit-server on the demo map.

usage: run_server_bench.py --server BUILD/server/adit-server --map BUILD/maps/demo.adm
         --demo maps/demo --out FILE.json [--length 20] [--repeat 3] [--clients 8]
         [--gravity-aligned]

Issue 6's benchmark. Every in-map section of the demo manifest of the given length (m) is
uploaded as `multipart/form-data` (the cloud and its trajectory, as `adit localize` sends
them), first one request at a time (`--repeat` rounds: latency p50 / p95 from the client's
clock and the median of each stage the server reports in `timing_ms`), then by `--clients`
clients at once, each sending every section (throughput in requests per second, latency
under load, and how many came back 503). Each result is checked against the simulator's
truth, so a fast wrong answer shows. Writes the figures as JSON and prints a summary.
"""
import argparse
import concurrent.futures
import http.client
import json
import os
import statistics
import sys
import tempfile
import time
import urllib.parse

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "common"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
from adit_server import start_server  # noqa: E402
from demo_error import pose_error  # noqa: E402
from uploads import multipart, percentile  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--server", required=True)
    ap.add_argument("--map", required=True)
    ap.add_argument("--demo", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--length", type=float, default=20.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--gravity-aligned", action="store_true",
                    help="send gravity_aligned=true (the demo sections from handheld sensors are not levelled)")
    a = ap.parse_args()
    manifest = json.load(open(os.path.join(a.demo, "manifest.json")))
    sections = [s for s in manifest["sections"]
                if s["in_map"] and abs(s["length_m"] - a.length) < 0.5]
    if not sections:
        sys.exit(f"no in-map {a.length:g} m sections in {a.demo}/manifest.json")
    uploads = []
    for s in sections:
        ctype, body = multipart([
            ("scan", os.path.basename(s["cloud"]), open(os.path.join(a.demo, s["cloud"]), "rb").read()),
            ("trajectory", "trajectory.tum",
             open(os.path.join(a.demo, s["trajectory"]), "rb").read())])
        uploads.append((s, ctype, body))
    query = "?gravity_aligned=true" if a.gravity_aligned else ""
    log = os.path.join(tempfile.gettempdir(), "adit_server_bench.log")
    proc, url = start_server(a.server, [("demo", a.map)], log)
    host = urllib.parse.urlparse(url)

    def send(upload):
        s, ctype, body = upload
        conn = http.client.HTTPConnection(host.hostname, host.port, timeout=600)
        t0 = time.perf_counter()
        conn.request("POST", "/v1/maps/demo/localize" + query, body=body,
                     headers={"Content-Type": ctype})
        resp = conn.getresponse()
        data = resp.read()
        wall = time.perf_counter() - t0
        conn.close()
        return s, resp.status, wall, json.loads(data)

    def outcome(s, status, result):
        if status != 200:
            return f"HTTP {status} {result.get('title', '')}".strip()
        if not result["localized"]:
            return result["reason"]
        t_err, r_err, _, _ = pose_error(result, manifest, s["id"])
        return "correct" if t_err <= 0.1 and r_err <= 0.5 else "wrong"

    report = {"benchmark": "adit-server end to end", "map": a.map, "length_m": a.length,
              "gravity_aligned": a.gravity_aligned, "sections": [s["id"] for s in sections],
              "cpu_count": os.cpu_count()}
    try:
        send(uploads[0])  # warm-up (page cache, first allocation)
        walls, stages, outcomes, per_request = [], {}, {}, []
        for _ in range(a.repeat):
            for u in uploads:
                s, status, wall, result = send(u)
                walls.append(wall)
                per_request.append({"section": s["id"], "wall_s": wall,
                                    "server_total_ms": result.get("timing_ms", {}).get("total")})
                for k, v in result.get("timing_ms", {}).items():
                    stages.setdefault(k, []).append(v)
                o = outcome(s, status, result)
                if status != 200:
                    print(f"{s['id']}: {o}: {result.get('detail')}", flush=True)
                outcomes[o] = outcomes.get(o, 0) + 1
        report["sequential"] = {
            "requests": len(walls), "latency_p50_s": percentile(walls, 50),
            "latency_p95_s": percentile(walls, 95),
            "stage_median_ms": {k: statistics.median(v) for k, v in stages.items()},
            "outcomes": outcomes, "per_request": per_request}
        jobs = [u for _ in range(a.clients) for u in uploads]
        t0 = time.perf_counter()
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.clients) as pool:
            done = list(pool.map(send, jobs))
        total = time.perf_counter() - t0
        ok = [d for d in done if d[1] in (200, 422)]  # 422: answered, the scan unusable
        busy = sum(1 for d in done if d[1] == 503)
        report["concurrent"] = {
            "clients": a.clients, "requests": len(jobs), "ok": len(ok), "http_503": busy,
            "other_errors": len(jobs) - len(ok) - busy, "wall_s": total,
            "throughput_rps": len(ok) / total,
            "latency_p50_s": percentile([d[2] for d in ok], 50) if ok else None,
            "latency_p95_s": percentile([d[2] for d in ok], 95) if ok else None,
            "outcomes": {}}
        for s, status, _, result in ok:
            o = outcome(s, status, result)
            report["concurrent"]["outcomes"][o] = report["concurrent"]["outcomes"].get(o, 0) + 1
    finally:
        proc.terminate()
        proc.wait(timeout=120)
    with open(a.out, "w") as f:
        json.dump(report, f, indent=2)
    q, c = report["sequential"], report["concurrent"]
    print(f"{len(sections)} sections of {a.length:g} m, one at a time x{a.repeat}: "
          f"p50 {q['latency_p50_s']:.2f} s, p95 {q['latency_p95_s']:.2f} s; {q['outcomes']}")
    print("  stage medians (ms): " +
          ", ".join(f"{k} {v:.0f}" for k, v in q["stage_median_ms"].items()))
    print(f"{a.clients} clients at once: {c['ok']}/{c['requests']} answered "
          f"({c['http_503']} busy), {c['throughput_rps']:.2f} requests/s, "
          f"p50 {c['latency_p50_s']:.2f} s, p95 {c['latency_p95_s']:.2f} s; {c['outcomes']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
