#!/usr/bin/env python3
"""Tests of xhmap-foxglove with the running services (the test
configurations of tests/services: tilt, obstacles and camera on the
synthetic scene), its clients being npm's Foxglove packages
(tests/record/node_modules, installed by scripts/setup.sh) and Debian's
Chromium:

  client     @foxglove/ws-protocol's FoxgloveClient sees serverInfo and the
             advertised channels (every default topic, cdr, its ros2msg
             schema name and text), subscribes to the grid and decodes
             grids with the advertised schema: they equal what a DDS probe
             received (size, resolution, cell counts by stamp). With the
             obstacle service stopped, a client that joins late still gets
             the last grid at once. GET / is the self-contained page,
             another path 404.
  hostile    bad JSON, unknown ops, unknown channels, a duplicate
             subscription id, deep nesting, binary and oversized messages
             get status errors on a connection that goes on; a message
             over the hard limit closes that connection only; no
             subprotocol and client 17 are refused; a client that never
             reads, subscribed to the disparity too, does not grow the
             bridge's memory (RSS) while another client still gets grids.
  browser    headless Chromium (puppeteer-core) loads the page: its
             screenshot (kept as build/tests/foxglove/browser_view.png)
             shows occupied cells at the scene's four obstacles and free
             floor in front of them, and the track list shows ids.
  arguments  bad --port and --bind values, an unknown topic and a port in
             use exit 2 with a message naming them.

usage: PYTHONPATH=tests/support run_foxglove.py --bin BUILD_DIR --config DIR
           --profiles FILE --scenario NAME [--artifacts DIR]
Every process started is stopped at the end, also on failure, SIGTERM or
Ctrl-C. Exit 0 pass, 1 fail.
"""
import json
import os
import re
import signal
import socket
import sys
import time
import urllib.error
import urllib.request

from xhmap_testing import scene
from xhmap_testing.arguments import services_parser
from xhmap_testing.domains import random_domain
from xhmap_testing.grid_records import compare_by_stamp, fields, probe_grids
from xhmap_testing.outcome import Failure, Skip, check, check_refused, run_case
from xhmap_testing.process import Process, exit_on_signals
from xhmap_testing.services import Services, dds_env

BRIDGE = "clients/foxglove/xhmap-foxglove"
HERE = os.path.dirname(os.path.abspath(__file__))
NODE_MODULES = os.path.join(HERE, "..", "record", "node_modules")
CHROMIUM = "/usr/bin/chromium"
DEFAULT_TOPICS = {
    "/obstacles/grid": "nav_msgs/msg/OccupancyGrid",
    "/obstacles/tracks": "xhmap_msgs/msg/ObstacleArray",
    "/obstacles/xhmap": "xhmap_msgs/msg/XHMap",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
    "/tilt/imu": "sensor_msgs/msg/Imu",
}
# How much the bridge's resident memory may grow while a client never reads
# disparity frames of 1.2 MB at 10 Hz [MB]: its queue is bounded to 16 MiB.
RSS_GROWTH_LIMIT_MB = 60


def need_node_packages(*names):
    for name in names:
        if not os.path.isdir(os.path.join(NODE_MODULES, *name.split("/"))):
            raise Failure("npm package %s is not installed in %s (scripts/setup.sh installs it)"
                          % (name, NODE_MODULES))


def node(script, *argv, name=None):
    """A node script of this folder, as a Process."""
    return Process(["node", os.path.join(HERE, script)] + [str(a) for a in argv],
                   name=name or script)


def check_node_script(name, status, lines, what):
    """Shows a node script's output and checks that it exited 0 after an OK line."""
    for line in lines:
        print("  %s| %s" % (name, line))
    check(status == 0 and any(l.startswith("OK") for l in lines), "%s (exit %s)" % (what, status))


def start_bridge(run, extra=(), env=None):
    """xhmap-foxglove on a port the system picks; (process, port)."""
    bridge = run.spawn("foxglove", [run.bin(BRIDGE), "--domain", str(run.domain), "--port", "0"]
                       + list(extra), env=env)
    line = bridge.wait_for(r"serving http://127\.0\.0\.1:\d+/", 20)
    check(line is not None, "xhmap-foxglove serves: %s" % " / ".join(bridge.lines()[-5:]))
    return bridge, int(re.search(r"127\.0\.0\.1:(\d+)/", line).group(1))


def start_services(run):
    for name in ("tilt", "obstacles", "camera"):
        run.start(name)


def rss_mb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def http_get(port, path):
    """(status, content type, body) of GET path."""
    try:
        with urllib.request.urlopen("http://127.0.0.1:%d%s" % (port, path), timeout=10) as r:
            return r.status, r.headers.get("Content-Type", ""), r.read().decode("utf-8", "replace")
    except urllib.error.HTTPError as e:
        return e.code, e.headers.get("Content-Type", ""), e.read().decode("utf-8", "replace")


def finish(bridge):
    """Stops the bridge with SIGINT: exit 0 and its last lines."""
    status = bridge.stop(signal.SIGINT)
    check(status == 0, "SIGINT stops xhmap-foxglove with status 0 (%s): %s"
          % (status, " / ".join(bridge.lines()[-3:])))


def scenario_client(args):
    need_node_packages("@foxglove/ws-protocol", "ws", "@foxglove/rosmsg2-serialization")
    domain = random_domain()
    print("run_foxglove: services on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        start_services(run)
        probe = run.probe(60, extra=["--cells"])
        bridge, port = start_bridge(run)
        check(probe.wait_for(r"^GRID ", 30) is not None, "the services publish grids")

        status, kind, body = http_get(port, "/")
        check(status == 200 and kind.startswith("text/html") and "xhmap live view" in body,
              "GET / is the page (%s, %s, %d bytes)" % (status, kind, len(body)))
        external = re.findall(r"""(?:src|href)\s*=\s*["'](?!data:)|https?://|@import|fetch\(""", body)
        check(not external, "the page loads nothing from anywhere: %s" % external[:3])
        status, _, _ = http_get(port, "/nothing/here")
        check(status == 404, "GET /nothing/here: %s" % status)

        with node("ws_client.mjs", "ws://127.0.0.1:%d" % port, 8, 30) as client:
            client.wait(40)
            lines = client.lines()
        for line in lines:
            if not line.startswith("GRID"):
                print("  client| " + line)
        check(any(l.startswith("OK grids=8") for l in lines), "the client decodes 8 grids")
        server = next((fields(l) for l in lines if l.startswith("SERVER")), {})
        check(server.get("name") == "xhmap-foxglove" and server.get("encodings") == "cdr",
              "serverInfo: %s" % server)
        channels = {fields(l)["topic"]: fields(l) for l in lines if l.startswith("CHANNEL")}
        check(set(channels) == set(DEFAULT_TOPICS) and all(
            c["encoding"] == "cdr" and c["schemaEncoding"] == "ros2msg" and
            c["schemaName"] == DEFAULT_TOPICS[t] and int(c["schemaBytes"]) > 100
            for t, c in channels.items()), "one channel per default topic: %s" % channels)
        grids = [fields(l) for l in lines if l.startswith("GRID ")]
        time.sleep(1.0)
        ok, said = compare_by_stamp(grids, probe_grids(probe.lines()), minimum=5)
        check(ok, "grids over the WebSocket: %s" % said)

        # The last grid for a late joiner, with no grid published any more.
        obstacles = next(p for p in run.procs if p.name == "obstacles")
        obstacles.stop()
        time.sleep(1.5)
        with node("ws_client.mjs", "ws://127.0.0.1:%d" % port, 1, 10, name="late") as late:
            late.wait(15)
            lines = late.lines()
        late_grids = [l for l in lines if l.startswith("GRID ")]
        check(any(l.startswith("OK grids=1") for l in lines) and late_grids,
              "a client joining after the last grid gets it at once: %s"
              % " / ".join(late_grids or lines[-3:]))
        stamp = fields(late_grids[0])["stamp"]
        last = probe_grids(probe.lines())[-1]["stamp"]
        check(stamp == last, "the late joiner's grid is the last one published (%s, last %s)"
              % (stamp, last))
        finish(bridge)


def stuck_client(port):
    """A WebSocket client subscribed to channels 1 to 4 that never reads."""
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.sendall(("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
               "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
               "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n"
               "\r\n").encode())
    check(s.recv(12).startswith(b"HTTP/1.1 101"), "a client that will never read connects")
    text = json.dumps({"op": "subscribe", "subscriptions": [
        {"id": i, "channelId": i} for i in range(1, 5)]}).encode()
    mask = os.urandom(4)
    s.sendall(bytes([0x81, 0x80 | 126, len(text) >> 8, len(text) & 255]) + mask +
              bytes(b ^ mask[i % 4] for i, b in enumerate(text)))
    return s


def scenario_hostile(args):
    need_node_packages("ws")
    domain = random_domain()
    print("run_foxglove: services on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        start_services(run)
        # The disparity too: 1.2 MB frames that a client that never reads
        # would pile up without the bounds.
        # In the sanitized tree ASan keeps freed memory in its quarantine
        # (256 MB): RSS would measure that, not the bridge's bounds. The
        # option means nothing to a build without ASan.
        env = dict(run.env)
        env["ASAN_OPTIONS"] = ":".join(filter(None, [env.get("ASAN_OPTIONS", ""),
                                                     "quarantine_size_mb=0"]))
        bridge, port = start_bridge(run, ["/obstacles/grid", "/obstacles/tracks", "/diagnostics",
                                          "/stereo/disparity"], env=env)
        time.sleep(3.0)
        before = rss_mb(bridge.pid)
        peak = before
        with node("hostile.mjs", "127.0.0.1", port, name="hostile") as hostile:
            while hostile.running():
                peak = max(peak, rss_mb(bridge.pid))
                time.sleep(0.2)
            status = hostile.wait(60)
            lines = hostile.lines()
        check_node_script("hostile", status, lines, "the hostile clients get what they should")
        check(bridge.running(), "xhmap-foxglove is still running")
        check(peak - before < RSS_GROWTH_LIMIT_MB,
              "memory stays bounded with a client that never reads: RSS %.0f MB -> peak %.0f MB "
              "(limit +%d MB)" % (before, peak, RSS_GROWTH_LIMIT_MB))
        # Stopping does not wait for a client that never reads, nor for
        # one that sent half a request.
        stuck = stuck_client(port)
        half = socket.create_connection(("127.0.0.1", port), timeout=5)
        half.sendall(b"GET / HTTP/1.1\r\nHost: x\r\n")
        time.sleep(2.0)
        started = time.monotonic()
        finish(bridge)
        check(time.monotonic() - started < 3.0, "it stops at once with them connected (%.1f s)"
              % (time.monotonic() - started))
        stuck.close()
        half.close()
        said = " / ".join(bridge.lines())
        dropped = re.findall(r"(\d+) dropped for slow clients", said)
        check(dropped and int(dropped[-1]) > 0,
              "the slow client's oldest messages were dropped and counted: %s" % dropped[-1:])


def scenario_browser(args):
    need_node_packages("puppeteer-core")
    if not os.access(CHROMIUM, os.X_OK):
        raise Failure("%s is missing (scripts/setup.sh installs Debian's chromium)" % CHROMIUM)
    os.makedirs(args.artifacts, exist_ok=True)
    shot = os.path.join(args.artifacts, "browser_view.png")
    domain = random_domain()
    print("run_foxglove: services on domain %d" % domain, flush=True)
    with Services(args.bin, args.config, domain, dds_env(args.profiles)) as run:
        start_services(run)
        bridge, port = start_bridge(run)
        expect = {"obstacles": [list(d) for d in scene.discs()],
                  "free": [list(p) for p in scene.FREE_POINTS]}
        with node("browser.mjs", "http://127.0.0.1:%d/" % port, shot, json.dumps(expect),
                  name="browser") as browser:
            status = browser.wait(120)
            lines = browser.lines()
        check_node_script("browser", status, lines,
                          "the page in headless Chromium shows the obstacles and the tracks")
        check(os.path.getsize(shot) > 1000, "screenshot kept: %s" % shot)
        print("SCREENSHOT %s" % shot, flush=True)
        finish(bridge)


def scenario_arguments(args):
    env = dds_env(args.profiles)
    bridge = os.path.join(args.bin, BRIDGE)
    taken = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    taken.bind(("127.0.0.1", 0))
    taken.listen(1)
    busy = taken.getsockname()[1]
    try:
        cases = [
            (["--port", "-1"], "--port"),
            (["--port", "65536"], "--port"),
            (["--port", "http"], "--port"),
            (["--bind", "999.1.2.3"], "999.1.2.3"),
            (["--bind", "localhost.invalid"], "localhost.invalid"),
            (["--bind", "192.0.2.1", "--port", "0"], "192.0.2.1"),  # TEST-NET: not this machine's
            (["--port", "0", "/no/such/topic"], "/no/such/topic"),
            (["--domain", "999"], "--domain"),
            (["--port", str(busy)], "127.0.0.1:%d" % busy),
        ]
        check_refused([bridge], cases, env, "foxglove")
    finally:
        taken.close()


SCENARIOS = {"client": scenario_client, "hostile": scenario_hostile,
             "browser": scenario_browser, "arguments": scenario_arguments}


def main():
    parser = services_parser(__doc__)
    parser.add_argument("--scenario", required=True, choices=sorted(SCENARIOS))
    parser.add_argument("--artifacts", default=os.path.join(os.getcwd()),
                        help="where the browser screenshot is kept (default: here)")
    args = parser.parse_args()
    exit_on_signals()
    return run_case("foxglove " + args.scenario, lambda: SCENARIOS[args.scenario](args))


if __name__ == "__main__":
    sys.exit(main())
