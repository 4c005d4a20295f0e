#!/usr/bin/python3
"""Every demo section in every upload format -> the real `adit` client -> adit-server.

usage: run_demo_manifest.py --server BUILD/server/adit-server --client BUILD/client/adit
         --convert BUILD/bench/demo_manifest/convert_cloud --map DEMO.adm --demo maps/demo
         --out DIR [--check-response BUILD/tests/demo_manifest/check_response]
         (DEMO.adm: `adit-map pack` of maps/demo/map, as scripts/demo.sh does)

Issue 6's acceptance: each section the demo manifest lists, converted to each supported
upload format and sent with its trajectory, localizes within 0.1 m and 0.5 deg of the
simulator's truth or comes back `ambiguous`; a negative section (a drift not in the map)
comes back not localized; with --check-response, every answer conforms to the OpenAPI
document the server serves. Prints the count of each outcome; a run where nothing
localizes fails. Exit 0 = pass.
"""
import argparse
import collections
import concurrent.futures
import json
import os
import subprocess
import sys
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "common"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
from adit_server import start_server  # noqa: E402
from demo_error import pose_error  # noqa: E402

# name -> (file suffix, extra convert_cloud arguments); "pcd" is the committed file itself.
FORMATS = {
    "pcd": None,
    "pcd_ascii": (".pcd", ["--pcd-ascii"]),
    "las": (".las", []),
    "ply": (".ply", []),
    "xyz": (".xyz", []),
}


def schema_violations(checker, url, out, answers):
    """Each answer checked against the OpenAPI document the server itself serves."""
    doc = os.path.join(out, "openapi.json")
    with urllib.request.urlopen(url + "/openapi.json", timeout=60) as r, open(doc, "wb") as f:
        f.write(r.read())
    r = subprocess.run([checker, doc, "/v1/maps/{map}/localize", "post", "200", *answers],
                       capture_output=True, text=True)
    if r.returncode == 2:
        return [f"schema check could not run: {r.stderr.strip()}"]
    print(f"schema: {len(answers)} answers checked against GET /openapi.json, "
          f"{len(r.stdout.splitlines())} violations", flush=True)
    return [f"schema: {line}" for line in r.stdout.splitlines()]


def main():
    ap = argparse.ArgumentParser()
    for k in ("server", "client", "convert", "map", "demo", "out"):
        ap.add_argument("--" + k, required=True)
    ap.add_argument("--check-response", help="check_response binary: validate every answer "
                    "against the server's GET /openapi.json")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    manifest = json.load(open(os.path.join(a.demo, "manifest.json")))

    jobs = []  # (section, format name, cloud path)
    for s in manifest["sections"]:
        source = os.path.join(a.demo, s["cloud"])
        for name, conv in FORMATS.items():
            path = source
            if conv is not None:
                path = os.path.join(a.out, f"{s['id']}_{name}{conv[0]}")
                r = subprocess.run([a.convert, source, path, *conv[1]], capture_output=True,
                                   text=True)
                if r.returncode != 0:
                    sys.exit(f"converting {source} to {name} failed: {r.stderr.strip()}")
            jobs.append((s, name, path))

    proc, url = start_server(a.server, [("demo", a.map)], os.path.join(a.out, "adit-server.log"))

    def localize(job):
        s, name, path = job
        out = os.path.join(a.out, f"{s['id']}_{name}.json")
        r = subprocess.run([a.client, "localize", "--server", url, "--map", "demo", "--json",
                            "-o", out, path, "--trajectory", os.path.join(a.demo, s["trajectory"])],
                           capture_output=True, text=True, timeout=900)
        if r.returncode not in (0, 3) or not os.path.exists(out):
            return job, None, f"adit exited {r.returncode}: {r.stderr.strip()}"
        return job, json.load(open(out)), None

    counts = collections.Counter()
    failures = []
    answers = []  # response files, for the schema check
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            for (s, name, _), result, error in pool.map(localize, jobs):
                what = f"{s['id']} as {name}"
                if error:
                    failures.append(f"{what}: {error}")
                    continue
                if not s["in_map"]:
                    outcome = "negative localized" if result["localized"] else "negative refused"
                    if result["localized"]:
                        failures.append(f"{what}: a scan from outside the map was localized")
                elif result["localized"]:
                    t_err, r_err, _, _ = pose_error(result, manifest, s["id"])
                    outcome = "localized"
                    if t_err > 0.1 or r_err > 0.5:
                        outcome = "localized wrong"
                        failures.append(f"{what}: localized {t_err:.3f} m / {r_err:.3f} deg off")
                elif result["reason"] == "ambiguous":
                    outcome = "ambiguous"
                else:
                    outcome = "refused " + result["reason"]
                    failures.append(f"{what}: not localized and not ambiguous "
                                    f"({result['reason']}: {result.get('detail')})")
                counts[outcome] += 1
                answers.append(os.path.join(a.out, f"{s['id']}_{name}.json"))
                print(f"{what}: {outcome} ({result['timing_ms']['total']:.0f} ms)", flush=True)
        if a.check_response:
            failures += schema_violations(a.check_response, url, a.out, answers)
    finally:
        proc.terminate()
        proc.wait(timeout=120)
    print("outcomes:", ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    if counts["localized"] == 0:
        failures.append("no section localized in any format")
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
