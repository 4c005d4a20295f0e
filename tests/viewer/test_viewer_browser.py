#!/usr/bin/python3
"""End-to-end test of the web viewer in headless Chromium (Debian chromium + chromium-driver,
driven by python3-selenium).

Starts the real adit-server on port 0 with the demo map package, loads the page, checks the
map drew, uploads a demo scan with its trajectory through the page's file picker, waits for
the result, checks the pose the page reports against the manifest's ground truth, opens the
provenance page, saves screenshots into --out, and proves that no request went anywhere but
the server: Chromium resolves every other host to NOTFOUND (--host-resolver-rules) and every
request in the performance log (CDP Network events) must be to the server's origin.

usage: test_viewer_browser.py --server BIN --map FILE --manifest FILE --section ID --out DIR
Exit code 0 when every check passes; prints each check and a closing 'N passed, N failed'.
"""
import argparse
import base64
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from adit_server import start_server  # noqa: E402

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

POSITION_TOL_M = 0.1
INTERNAL_SCHEMES = {"chrome", "chrome-untrusted", "about", "data", "blob"}
ROTATION_TOL_DEG = 0.5


class Checks:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        return ok


def make_driver(profile_dir):
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for arg in [
        "--headless=new",
        "--no-sandbox",  # the test runs as root
        "--disable-dev-shm-usage",  # containers often have a tiny /dev/shm
        "--window-size=1400,1000",
        "--user-data-dir=" + profile_dir,
        # Everything but the server's loopback address resolves to nothing.
        "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
        "--no-proxy-server",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-default-apps",
        "--disable-sync",
        "--disable-extensions",
        "--no-first-run",
        "--no-default-browser-check",
        "--metrics-recording-only",
        # WebGL on the CPU (SwiftShader): headless machines have no GPU.
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--ignore-gpu-blocklist",
    ]:
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL", "browser": "ALL"})
    service = Service(executable_path="/usr/bin/chromedriver")
    return webdriver.Chrome(service=service, options=options)


def wait_state(driver, states, timeout_s):
    """Waits until body[data-state] is one of `states` (or 'error'); returns it."""
    WebDriverWait(driver, timeout_s, poll_frequency=0.2).until(
        lambda d: d.execute_script("return document.body.dataset.state") in states + ["error"])
    return driver.execute_script("return document.body.dataset.state")


def rotation_angle_deg(R_est, R_true):
    tr = sum(R_est[k][i] * R_true[k][i] for i in range(3) for k in range(3))
    return math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1) / 2))))


def network_requests(driver):
    """Every request URL the page's targets sent (CDP Network.requestWillBeSent)."""
    urls = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg.get("method") == "Network.requestWillBeSent":
            urls.append(msg["params"]["request"]["url"])
    return urls


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--map", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--section", default="vlp16_20m_03")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    for tool in ["/usr/bin/chromium", "/usr/bin/chromedriver", a.server, a.map]:
        if not os.path.exists(tool):
            print("FAIL missing %s (scripts/install-deps.sh installs chromium, chromium-driver, "
                  "python3-selenium)" % tool)
            print("0 passed, 1 failed")
            return 1
    manifest = json.load(open(a.manifest))
    section = next(s for s in manifest["sections"] if s["id"] == a.section)
    base = os.path.dirname(os.path.abspath(a.manifest))
    cloud = os.path.join(base, section["cloud"])
    trajectory = os.path.join(base, section["trajectory"])
    T = section["T_map_scan"]
    origin = manifest["map_origin"]
    truth = [origin[i] + T[4 * i + 3] for i in range(3)]
    R_true = [[T[4 * r + c] for c in range(3)] for r in range(3)]

    os.makedirs(a.out, exist_ok=True)
    checks = Checks()
    t_start = time.time()
    # The same package under two names, so the page has a map list to choose from.
    server, url = start_server(a.server, [("demo", a.map), ("demo_copy", a.map)],
                               os.path.join(a.out, "adit-server.log"))
    token_server = None
    profile = tempfile.mkdtemp(prefix="adit-viewer-chromium-")
    driver = None
    try:
        driver = make_driver(profile)
        driver.set_page_load_timeout(60)
        print("server %s" % url, flush=True)

        # 1. The page and the map.
        driver.get(url + "/")
        state = wait_state(driver, ["ready"], 90)
        checks.check(state == "ready", "page loaded the map (state %s, error %s)" % (
            state, driver.execute_script("return window.aditState.error")))
        points = driver.execute_script("return window.aditState.mapPoints")
        checks.check(points > 1000, "map cloud has %d points" % points)
        options = driver.find_elements(By.CSS_SELECTOR, "#map-select option")
        checks.check([o.get_attribute("value") for o in options] == ["demo", "demo_copy"],
                     "map list shows the server's two maps")
        driver.execute_script("""const s = document.getElementById('map-select');
            s.value = 'demo_copy'; s.dispatchEvent(new Event('change'));""")
        state = wait_state(driver, ["ready"], 90)
        switched = driver.execute_script("return window.aditState.map && window.aditState.map.name")
        checks.check(state == "ready" and switched == "demo_copy", "switching maps loads the other")
        driver.execute_script("""const s = document.getElementById('map-select');
            s.value = 'demo'; s.dispatchEvent(new Event('change'));""")
        wait_state(driver, ["ready"], 90)

        # The ellipsoid's eigen-decomposition, run in the page: a rotated diag(9, 4, 1).
        eig = driver.execute_async_script("""const done = arguments[arguments.length - 1];
            import('/ui/linalg.js').then((m) => {
              const c = Math.cos(0.3), s = Math.sin(0.3);
              const R = [[c, -s, 0], [s, c, 0], [0, 0, 1]], d = [9, 4, 1];
              const A = [0, 1, 2].map((i) => [0, 1, 2].map((j) =>
                  [0, 1, 2].reduce((a, k) => a + R[i][k] * d[k] * R[j][k], 0)));
              done(m.symmetricEigen3(A));
            }).catch((e) => done(String(e)));""")
        ok = isinstance(eig, dict) and all(abs(v - t) < 1e-9 for v, t in zip(eig["values"], [9, 4, 1]))
        ok = ok and abs(abs(eig["vectors"][0][0]) - math.cos(0.3)) < 1e-9
        checks.check(ok, "covariance eigen-decomposition in the page: %s" % (
            eig["values"] if isinstance(eig, dict) else eig))
        time.sleep(1.0)  # a few frames
        drawn = driver.execute_script("return window.aditScene.drawnFraction()")
        checks.check(drawn > 0.01, "the map is drawn (%.1f%% of the canvas)" % (100 * drawn))
        driver.save_screenshot(os.path.join(a.out, "viewer_map.png"))

        # 2. Upload the scan with its trajectory through the file picker.
        t0 = time.time()
        driver.find_element(By.ID, "scan-input").send_keys(cloud + "\n" + trajectory)
        state = wait_state(driver, ["done"], 400)
        elapsed = time.time() - t0
        checks.check(state == "done", "localization finished in %.1f s (state %s, error %s)" % (
            elapsed, state, driver.execute_script("return window.aditState.error")))
        result = driver.execute_script("return window.aditState.result") or {}
        checks.check(result.get("localized") is True,
                     "the scan localized (reason %s)" % result.get("reason"))
        verdict = driver.find_element(By.ID, "verdict").text
        checks.check(verdict == "localized", "the page says '%s'" % verdict)

        # 3. The pose the page shows, against ground truth.
        shown = []
        for id_ in ["pose-e", "pose-n", "pose-h"]:
            v = driver.find_element(By.ID, id_).get_attribute("data-value")
            shown.append(float(v) if v else float("nan"))
        pc = result.get("pose_crs") or {}
        checks.check(all(abs(s - r) < 1e-6 for s, r in zip(
            shown, [pc.get("easting", 0), pc.get("northing", 0), pc.get("height", 0)])),
            "the page shows the server's grid pose")
        err = math.sqrt(sum((s - t) ** 2 for s, t in zip(shown, truth)))
        checks.check(err <= POSITION_TOL_M, "position error %.3f m (tolerance %.1f m)" % (
            err, POSITION_TOL_M))
        M = (result.get("pose_map") or {}).get("matrix") or [[0] * 4] * 4
        angle = rotation_angle_deg([[M[r][c] for c in range(3)] for r in range(3)], R_true)
        checks.check(angle <= ROTATION_TOL_DEG, "rotation error %.3f deg (tolerance %.1f deg)" % (
            angle, ROTATION_TOL_DEG))
        rmse = driver.find_element(By.ID, "q-rmse").get_attribute("data-value")
        checks.check(rmse is not None and float(rmse) > 0, "quality block shows the inlier RMSE")
        rows = driver.find_elements(By.CSS_SELECTOR, "#hypotheses tbody tr")
        checks.check(len(rows) == len(result.get("hypotheses", [])) and len(rows) >= 1,
                     "hypotheses table lists %d candidates" % len(rows))
        traj = result.get("trajectory_crs") or []
        checks.check(len(traj) > 10, "the trajectory came back with %d poses" % len(traj))
        scan_points = driver.execute_script("return window.aditState.scanPoints")
        checks.check(scan_points > 1000, "the scan was decoded for drawing (%d points)" % scan_points)
        time.sleep(1.0)
        drawn = driver.execute_script("return window.aditScene.drawnFraction()")
        checks.check(drawn > 0.01, "the result is drawn (%.1f%% of the canvas)" % (100 * drawn))
        driver.save_screenshot(os.path.join(a.out, "viewer_localized.png"))
        # The grid coordinates under the cursor: the view is centred on the scan's pose.
        canvas = driver.find_element(By.CSS_SELECTOR, "#view canvas")
        ActionChains(driver).move_to_element(canvas).move_by_offset(2, 2).perform()
        text = ""
        for _ in range(50):
            text = driver.find_element(By.ID, "readout").text
            if text.startswith("E "):
                break
            time.sleep(0.1)
        m = re.match(r"E (\S+)\s+N (\S+)\s+H (\S+)\s+\((.*)\)", text)
        near = m is not None and math.hypot(float(m.group(1)) - truth[0],
                                            float(m.group(2)) - truth[1]) < 60
        checks.check(near and "EPSG:32652" in m.group(4),
                     "cursor readout in the map's CRS near the scan: '%s'" % text)
        # Fly mode: holding W moves the camera forward. The camera moves once per drawn
        # frame, and a software-rendered frame of the map can take longer than a short key
        # press on a loaded machine, so W is held until it has moved (at most 10 s).
        driver.find_element(By.ID, "mode-fly").click()
        before = driver.execute_script("return window.aditScene.camera.position.toArray()")
        ActionChains(driver).key_down("w").perform()
        moved = 0.0
        for _ in range(100):
            time.sleep(0.1)
            after = driver.execute_script("return window.aditScene.camera.position.toArray()")
            moved = math.dist(before, after)
            if moved > 1.0:
                break
        ActionChains(driver).key_up("w").perform()
        checks.check(moved > 1.0, "fly mode moves the camera (%.1f m)" % moved)
        driver.find_element(By.ID, "mode-orbit").click()
        driver.find_element(By.ID, "view-scan").click()
        driver.execute_script("document.getElementById('q-rmse').scrollIntoView()")
        driver.save_screenshot(os.path.join(a.out, "viewer_quality.png"))

        # 3b. The same files dropped on the page (a synthetic drop event carrying them).
        files = []
        for path in [cloud, trajectory]:
            with open(path, "rb") as f:
                files.append([os.path.basename(path), base64.b64encode(f.read()).decode()])
        runs = driver.execute_script("return window.aditState.runs")
        driver.execute_script("""
            const dt = new DataTransfer();
            for (const [name, b64] of arguments[0]) {
              const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
              dt.items.add(new File([bytes], name));
            }
            document.getElementById('drop-zone').dispatchEvent(
                new DragEvent('drop', {dataTransfer: dt, bubbles: true, cancelable: true}));
        """, files)
        WebDriverWait(driver, 400, poll_frequency=0.2).until(
            lambda d: d.execute_script("return window.aditState.runs") > runs or
            d.execute_script("return document.body.dataset.state") == "error")
        dropped = driver.execute_script("return window.aditState.result") or {}
        dpc = dropped.get("pose_crs") or {}
        derr = math.sqrt(sum((dpc.get(k, 0) - t) ** 2
                             for k, t in zip(["easting", "northing", "height"], truth)))
        checks.check(dropped.get("localized") is True and derr <= POSITION_TOL_M,
                     "a dropped scan localizes too (error %.3f m)" % derr)

        # 3c. A scan from outside the map: not localized, and the page says so and draws
        # every candidate in the alternatives' colours with its score.
        negative = next((x for x in manifest["sections"] if not x.get("in_map", True)), None)
        if checks.check(negative is not None, "the manifest has a scan from outside the map"):
            runs = driver.execute_script("return window.aditState.runs")
            driver.find_element(By.ID, "scan-input").send_keys(os.path.join(base, negative["cloud"]))
            WebDriverWait(driver, 400, poll_frequency=0.2).until(
                lambda d: d.execute_script("return window.aditState.runs") > runs or
                d.execute_script("return document.body.dataset.state") == "error")
            neg = driver.execute_script("return window.aditState.result") or {}
            verdict = driver.find_element(By.ID, "verdict").text
            checks.check(neg.get("localized") is False and verdict == neg.get("reason"),
                         "%s: not localized, the page says '%s'" % (negative["id"], verdict))
            labels = driver.execute_script(
                "return [...document.querySelectorAll('#labels .label')].map((e) => e.textContent)")
            scored = [t for t in labels if re.match(r"^#\d+ score \d", t)]
            checks.check(len(scored) == len(neg.get("hypotheses", [])) and scored,
                         "every candidate drawn with its score: %s" % scored)
            time.sleep(0.5)
            driver.save_screenshot(os.path.join(a.out, "viewer_not_localized.png"))

        # 4. The provenance page: ground control residuals as a table and a plot.
        driver.get(url + "/ui/provenance.html?map=demo")
        WebDriverWait(driver, 30).until(
            lambda d: d.execute_script("return document.body.dataset.state") in ["ready", "error"])
        gcp_rows = driver.find_elements(By.CSS_SELECTOR, "#gcp-table tbody tr")
        expected = manifest["control_points"]["count"]
        checks.check(len(gcp_rows) == expected, "provenance lists %d of %d control points" % (
            len(gcp_rows), expected))
        bars = driver.find_elements(By.CSS_SELECTOR, "#gcp-plot .bar")
        checks.check(len(bars) == expected, "residual plot has %d bars" % len(bars))
        driver.execute_script("document.getElementById('gcp-table').scrollIntoView()")
        driver.save_screenshot(os.path.join(a.out, "viewer_provenance.png"))

        # 5. Nothing but the server was asked for anything.
        # Chromium's own pages (chrome://, the blank start page) and data: URLs never reach
        # the network; every other request must be to the server's origin.
        urls = network_requests(driver)
        internal = [u for u in urls if u.split(":", 1)[0] in INTERNAL_SCHEMES]
        network = [u for u in urls if u not in internal]
        foreign = [u for u in network if not (u == url or u.startswith(url + "/"))]
        checks.check(len(network) > 5 and not foreign,
                     "%d network requests, all to %s (%d browser-internal)%s" % (
                         len(network), url, len(internal),
                         "" if not foreign else "; others: %s" % foreign[:5]))
        with open(os.path.join(a.out, "requests.txt"), "w") as f:
            f.write("\n".join(urls) + "\n")
        severe = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
        checks.check(not severe, "no errors in the browser console%s" % (
            "" if not severe else ": %s" % [e["message"] for e in severe[:3]]))

        # 6. A server with a token: the page loads, asks for the token, then shows the map.
        token_server, url2 = start_server(a.server, [("demo", a.map)],
                                          os.path.join(a.out, "adit-server-token.log"), "s3cret")
        driver.get(url2 + "/")
        state = wait_state(driver, ["ready"], 90)
        box = driver.find_element(By.ID, "token-box").is_displayed()
        checks.check(state == "error" and box, "with a token required, the page asks for it")
        driver.find_element(By.ID, "token-input").send_keys("s3cret")
        driver.find_element(By.ID, "token-save").click()
        state = wait_state(driver, ["ready"], 90)
        points = driver.execute_script("return window.aditState.mapPoints")
        checks.check(state == "ready" and points > 1000,
                     "with the token the map loads (%d points)" % points)
        urls = [u for u in network_requests(driver) if u.split(":", 1)[0] not in INTERNAL_SCHEMES]
        foreign = [u for u in urls if not (u == url2 or u.startswith(url2 + "/"))]
        checks.check(urls and not foreign, "%d network requests, all to %s" % (len(urls), url2))

        # 7. The cut is in force: any other host fails to resolve, without a DNS query.
        try:
            driver.get("http://viewer-test.example.com/")
        except Exception:
            pass
        page = driver.page_source
        checks.check("ERR_NAME_NOT_RESOLVED" in page,
                     "an outside host does not resolve in this browser")
    except Exception as e:  # a failed wait or a crashed browser is a failed check, with why
        checks.check(False, "unexpected %s: %s" % (type(e).__name__, e))
        if driver is not None:
            try:
                driver.save_screenshot(os.path.join(a.out, "viewer_failure.png"))
                for entry in driver.get_log("browser"):
                    print("console:", entry.get("level"), entry.get("message"))
            except Exception:
                pass
    finally:
        if driver is not None:
            driver.quit()
        for proc in [server, token_server]:
            if proc is None:
                continue
            proc.terminate()
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
        shutil.rmtree(profile, ignore_errors=True)
    print("browser test took %.1f s; screenshots in %s" % (time.time() - t_start, a.out))
    print("%d passed, %d failed" % (checks.passed, checks.failed))
    return 0 if checks.failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
