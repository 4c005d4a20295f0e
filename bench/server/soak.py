#!/usr/bin/python3
"""Soak: the real adit-server at its default settings under hostile and valid load.

usage: soak.py --server BUILD/server/adit-server --map MAP.adm --demo maps/demo --out R.json
         [--minutes 20] [--clients 8] [--seed 1]

`--clients` clients send, for `--minutes`, a seeded mix of: valid scans of the demo manifest
(multipart with their trajectory), the same with a 100 000-pose trajectory, random bytes, a
truncated PCD, a wrong content type, an oversized Content-Length, malformed options JSON, a
slow sender (the body in pieces over seconds) and a client that hangs up mid-upload. Every
5 s it samples the server's RSS and open descriptors. Writes per minute the valid requests'
p50 / p99 latency, every status code per kind, RSS at start, peak and over the first and
last 5 minutes (a quarter of a shorter run), descriptors at start and end, and whether the server survived; prints
the issue's acceptance checks. Standard library only.
"""
import argparse
import http.client
import json
import os
import random
import socket
import sys
import tempfile
import threading
import time
import urllib.parse

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "common"))
from adit_server import start_server  # noqa: E402
from uploads import multipart, percentile  # noqa: E402

# Kind -> share of requests. 'valid', 'long_trajectory' and 'slow_sender' (a valid scan sent
# in pieces) must be answered 200; every other kind that gets an answer must get a 4xx.
VALID_KINDS = ("valid", "long_trajectory", "slow_sender")
MIX = [("valid", 40), ("long_trajectory", 5), ("random_bytes", 10), ("truncated_pcd", 8),
       ("wrong_type", 7), ("oversized", 7), ("bad_options", 8), ("slow_sender", 7),
       ("hang_up", 8)]


def raw_request(host, port, head, body, pieces=1, pause=0.0, hang_up=False, timeout=300):
    """Sends head + body over a socket (in `pieces` with `pause` s between); the status or
    None (hung up, or no answer)."""
    s = socket.create_connection((host, port), timeout=timeout)
    try:
        s.sendall(head)
        if hang_up:  # half the body, then gone
            s.sendall(body[:len(body) // 2])
            return None
        step = max(1, len(body) // pieces)
        for i in range(0, len(body), step):
            s.sendall(body[i:i + step])
            if pause:
                time.sleep(pause)
        data = b""
        while b"\r\n" not in data:
            chunk = s.recv(4096)
            if not chunk:
                break
            data += chunk
        parts = data.split(b" ", 2)
        return int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else None
    except OSError:
        return None
    finally:
        s.close()


class Load:
    def __init__(self, a, url):
        u = urllib.parse.urlparse(url)
        self.host, self.port = u.hostname, u.port
        manifest = json.load(open(os.path.join(a.demo, "manifest.json")))
        self.uploads = []
        for s in manifest["sections"]:
            if s["in_map"] and s.get("length_m", 0) <= 20:
                scan = open(os.path.join(a.demo, s["cloud"]), "rb").read()
                traj = open(os.path.join(a.demo, s["trajectory"]), "rb").read()
                self.uploads.append((s["cloud"], scan, traj))
        pcd = next((u for u in self.uploads if u[0].endswith(".pcd")), self.uploads[0])
        self.truncated = pcd[1][:len(pcd[1]) // 2]
        self.long_traj = "".join(f"{i * 0.001:.3f} {i * 1e-5:.5f} 0 1.5 0 0 0 1\n"
                                 for i in range(100000)).encode()
        self.lock = threading.Lock()
        self.counts = {}
        self.valid = []  # (t since start, latency s, ok)
        self.t0 = time.time()

    def post(self, target, ctype, body):
        conn = http.client.HTTPConnection(self.host, self.port, timeout=600)
        try:
            conn.request("POST", target, body=body, headers={"Content-Type": ctype})
            resp = conn.getresponse()
            return resp.status, resp.read()
        except (OSError, http.client.HTTPException):
            return None, b""
        finally:
            conn.close()

    def one(self, kind, rng):
        name, scan, traj = rng.choice(self.uploads)
        target = "/v1/maps/demo/localize"
        if kind in ("valid", "long_trajectory"):
            t = traj if kind == "valid" else self.long_traj
            ctype, body = multipart([("scan", os.path.basename(name), scan),
                                     ("trajectory", "t.tum", t)])
            t0 = time.perf_counter()
            status, data = self.post(target, ctype, body)
            ok = status == 200
            if ok and kind == "long_trajectory":
                ok = len(json.loads(data).get("trajectory_crs", [])) <= 2000
            with self.lock:
                self.valid.append((time.time() - self.t0, time.perf_counter() - t0, ok))
            return status
        if kind == "random_bytes":
            return self.post(target, "application/octet-stream", rng.randbytes(rng.randint(1, 65536)))[0]
        if kind == "truncated_pcd":
            return self.post(target, "application/octet-stream", self.truncated)[0]
        if kind == "wrong_type":
            return self.post(target, "text/plain", scan)[0]
        if kind == "bad_options":
            ctype, body = multipart([("scan", "s.pcd", scan),
                                     ("options", "o.json", b'{"prior": [1e400, 0, 0, 1]')])
            return self.post(target, ctype, body)[0]
        head = (f"POST {target} HTTP/1.1\r\nHost: soak\r\nContent-Type: application/octet-stream"
                f"\r\nContent-Length: ").encode()
        if kind == "oversized":
            return raw_request(self.host, self.port, head + b"4294967296\r\n\r\n", b"")
        full = head + str(len(scan)).encode() + b"\r\n\r\n"
        if kind == "slow_sender":
            return raw_request(self.host, self.port, full, scan, pieces=4, pause=0.5)
        return raw_request(self.host, self.port, full, scan, hang_up=True)

    def client(self, index, seed, deadline):
        rng = random.Random(seed * 1000 + index)
        kinds = [k for k, w in MIX for _ in range(w)]
        while time.time() < deadline:
            kind = rng.choice(kinds)
            status = self.one(kind, rng)
            with self.lock:
                per = self.counts.setdefault(kind, {})
                per[str(status)] = per.get(str(status), 0) + 1


def sample(pid):
    with open(f"/proc/{pid}/status") as f:
        rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS")) / 1024.0
    return rss, len(os.listdir(f"/proc/{pid}/fd"))


def summarize(load, samples, minutes, alive):
    per_minute = []
    for m in range(int(minutes + 0.999)):
        lat = [d for t, d, ok in load.valid if m * 60 <= t < (m + 1) * 60 and ok]
        per_minute.append({"minute": m, "valid": len(lat), "p50_s": percentile(lat, 50),
                           "p99_s": percentile(lat, 99)})
    # The first and last 5 minutes (a quarter of a shorter run each).
    window = min(300.0, minutes * 15.0)
    end = samples[-1][0]
    head = [r for t, r, _ in samples if t <= window] or [samples[0][1]]
    tail = [r for t, r, _ in samples if t >= end - window] or [samples[-1][1]]
    first, last = sum(head) / len(head), sum(tail) / len(tail)
    server_errors = sum(c for per in load.counts.values() for s, c in per.items()
                        if s.isdigit() and int(s) >= 500 and s != "503")
    malformed_not_4xx = sum(c for k, per in load.counts.items() if k not in VALID_KINDS
                            for s, c in per.items() if s.isdigit() and not 400 <= int(s) < 500)
    return {"minutes": minutes, "requests": load.counts,
            "valid": {"sent": len(load.valid), "failed": sum(1 for *_, ok in load.valid if not ok),
                      "per_minute": per_minute},
            "server_5xx_not_503": server_errors, "malformed_answered_not_4xx": malformed_not_4xx,
            "rss_mb": {"start": samples[0][1], "peak": max(r for _, r, _ in samples),
                       "window_s": window, "first_window_mean": first, "last_window_mean": last,
                       "growth_pct": 100.0 * (last - first) / first},
            "fds": {"start": samples[0][2], "end": samples[-1][2]},
            "server_survived": alive}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--server", required=True)
    ap.add_argument("--map", required=True)
    ap.add_argument("--demo", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--minutes", type=float, default=20.0)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--smoke", action="store_true",
                    help="a short run in the test suite: RSS growth, which needs a long run to "
                         "mean anything, is reported but not checked")
    a = ap.parse_args()
    log = os.path.join(tempfile.gettempdir(), "adit_soak_server.log")
    proc, url = start_server(a.server, [("demo", a.map)], log)
    load = Load(a, url)
    samples = [(0.0, *sample(proc.pid))]
    deadline = time.time() + a.minutes * 60
    threads = [threading.Thread(target=load.client, args=(i, a.seed, deadline), daemon=True)
               for i in range(a.clients)]
    for t in threads:
        t.start()
    while any(t.is_alive() for t in threads) and proc.poll() is None:
        time.sleep(5)
        if proc.poll() is None:
            samples.append((time.time() - load.t0, *sample(proc.pid)))
    for t in threads:
        t.join(timeout=600)
    time.sleep(3)  # lingering connections close
    alive = proc.poll() is None
    if alive:
        samples.append((time.time() - load.t0, *sample(proc.pid)))
        proc.terminate()
        proc.wait(timeout=120)
    result = summarize(load, samples, a.minutes, alive)
    result.update(benchmark="adit-server soak", clients=a.clients, seed=a.seed,
                  map=os.path.basename(a.map), exit_code=proc.returncode)
    with open(a.out, "w") as f:
        json.dump(result, f, indent=1)
    slow = load.counts.get("slow_sender", {})
    checks = [("server survived and exited 0", alive and proc.returncode == 0, True),
              ("no valid request failed", result["valid"]["failed"] == 0, True),
              ("every slow sender answered 200", set(slow) <= {"200"}, True),
              ("every answered malformed request a 4xx", result["malformed_answered_not_4xx"] == 0,
               True),
              ("no 5xx but 503", result["server_5xx_not_503"] == 0, True),
              ("peak RSS <= 1 GB", result["rss_mb"]["peak"] <= 1024, True),
              ("RSS growth < 5%", result["rss_mb"]["growth_pct"] < 5, not a.smoke),
              ("descriptors back to the start", result["fds"]["end"] <= result["fds"]["start"],
               True)]
    for what, ok, checked in checks:
        print(f"{'ok  ' if ok else 'FAIL' if checked else 'n/a '} {what}")
    print(json.dumps({k: result[k] for k in ("requests", "rss_mb", "fds")}, indent=1))
    return 0 if all(ok for _, ok, checked in checks if checked) else 1

if __name__ == "__main__":
    sys.exit(main())
