"""Starts the real adit-server for Python integration tests (port 0, reports its URL)."""
import os
import re
import subprocess
import time


def start_server(binary, maps, log_path, token=None):
    """Runs `binary` with --map NAME=PATH for each (name, path) in `maps` on 127.0.0.1:0,
    with ADIT_TOKEN set to `token` (or unset); returns (process, "http://127.0.0.1:PORT")."""
    log = open(log_path, "w")
    args = [binary, "--listen", "127.0.0.1:0"]
    for name, path in maps:
        args += ["--map", name + "=" + path]
    env = dict(os.environ)
    env.pop("ADIT_TOKEN", None)
    if token:
        env["ADIT_TOKEN"] = token
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=log, text=True, env=env)
    deadline = time.time() + 120
    url = None
    while time.time() < deadline:
        line = proc.stdout.readline()
        if not line:
            if proc.poll() is not None:
                raise RuntimeError("adit-server exited with %s; see %s" % (proc.returncode, log_path))
            continue
        log.write(line)
        log.flush()
        m = re.search(r"listening on (http://127\.0\.0\.1:\d+)", line)
        if m:
            url = m.group(1)
            break
    if url is None:
        proc.kill()
        raise RuntimeError("adit-server printed no port within 120 s")
    return proc, url
