"""Two hosts: the services split over two network namespaces this test
makes, joined by a veth pair with addresses it assigns (a random 10.x.y.0/24).

  "host" A: xhmap-camera (the static demo scene)
  "host" B: xhmap-obstacles and xhmap_service_probe

    netns_test.py --bin BUILD_DIR --config DIR --profiles XML CASE

  default           every process on the profile every program ships,
                    Fast DDS' default transports, with no ROS 2 variable
                    set (rcl's SUBNET): grids cross as over udp
  udp               every process on the udp profile: the probe in B gets
                    grids made from A's disparity, marking the scene's
                    obstacles occupied and its floor free
  discovery_server  every process a client (the discovery_client profile,
                    pointed at the veth address of A) of a discovery server:
                    while none runs nothing flows, not even within B; once
                    `fastdds discovery` runs in A, grids flow as over udp
  localhost         every process on the localhost profile: in the same
                    time the probe in B gets no grid, while an obstacle
                    service and a probe in A, next to the camera, do

In every case scripts/rtps_guard.py watches B's end of the veth: the flow
cases must see RTPS packets cross it (so the grids did not come through the
shared memory the namespaces share), the localhost case none.

Nothing here touches the machine's own interfaces: the veth pair is made
inside the two namespaces, and the namespaces (with the veth) and every
process are removed on exit, also on failure, SIGTERM or Ctrl-C. Exits 77
(skipped) with a message when namespaces cannot be made or a tool is
missing; 0 pass, 1 fail.
"""
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

from xhmap_testing import domains, probe, scene
from xhmap_testing.arguments import services_parser
from xhmap_testing.outcome import Failure, Skip, run_case
from xhmap_testing.process import Process, exit_on_signals
from xhmap_testing.services import clean_dds_env

GOOD_GRIDS = 3
FLOW_S = 60.0
# How long the probe in B must see nothing while A's own probe gets grids.
APART_S = 15.0
SERVER_PORT = 11811
GUARD = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                     "scripts", "rtps_guard.py")
GUARD_SEEN = 1  # its exit status when a packet crossed


def ip(*args, check=True):
    result = subprocess.run(["ip"] + [str(a) for a in args], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, universal_newlines=True)
    if check and result.returncode != 0:
        raise Failure("ip %s: %s" % (" ".join(map(str, args)), result.stdout.strip()))
    return result


class Hosts:
    """Two namespaces A and B joined by a veth pair; removed on exit."""

    def __init__(self):
        tag = "%d%04x" % (os.getpid() % 100000, random.randrange(0x10000))
        self.ns = {"A": "xhmap_a_" + tag, "B": "xhmap_b_" + tag}
        self.dev = {"A": "xa" + tag, "B": "xb" + tag}  # at most 15 characters
        net = "10.%d.%d" % (random.randrange(100, 250), random.randrange(1, 255))
        self.addr = {"A": net + ".1", "B": net + ".2"}
        self.made = []

    def __enter__(self):
        for host in ("A", "B"):
            result = ip("netns", "add", self.ns[host], check=False)
            if result.returncode != 0:
                raise Skip("cannot make a network namespace (ip netns add: %s)"
                           % result.stdout.strip())
            self.made.append(self.ns[host])
        # Made inside the namespaces: the veth never appears on the machine.
        ip("link", "add", self.dev["A"], "netns", self.ns["A"], "type", "veth", "peer", "name",
           self.dev["B"], "netns", self.ns["B"])
        for host in ("A", "B"):
            n = self.ns[host]
            ip("-n", n, "link", "set", "lo", "up")
            ip("-n", n, "addr", "add", self.addr[host] + "/24", "dev", self.dev[host])
            ip("-n", n, "link", "set", self.dev[host], "up")
            # Fast DDS' multicast discovery (udp profile) goes out on the veth.
            ip("-n", n, "route", "add", "224.0.0.0/4", "dev", self.dev[host])
        return self

    def __exit__(self, *exc):
        for n in reversed(self.made):
            ip("netns", "delete", n, check=False)  # deletes the veth with it
        self.made = []
        return False

    def wait_link(self, timeout_s=10.0):
        """Until both ends of the veth carry traffic (LOWER_UP)."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if all("LOWER_UP" in ip("-n", self.ns[h], "link", "show", "dev", self.dev[h]).stdout
                   for h in ("A", "B")):
                return
            time.sleep(0.2)
        raise Failure("the veth between A (%s) and B (%s) did not come up"
                      % (self.addr["A"], self.addr["B"]))


class Run:
    """Processes started in the namespaces, all stopped on exit."""

    def __init__(self, args, hosts, folder, case):
        self.args = args
        self.hosts = hosts
        self.domain = domains.random_domain()
        self.procs = []
        self.profiles = test_profiles(args.profiles, folder, hosts.addr["A"])
        self.folder = folder
        self.transport = {"default": "default", "udp": "udp",
                          "discovery_server": "discovery_client", "localhost": "localhost"}[case]
        self.configs = {name: config_copy(os.path.join(args.config, name), folder,
                                          self.transport)
                        for name in ("camera.yaml", "obstacle.yaml")}
        self.env = clean_dds_env(self.profiles)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for proc in reversed(self.procs):
            proc.__exit__(None, None, None)
        return False

    def spawn(self, host, name, argv):
        argv = ["ip", "netns", "exec", self.hosts.ns[host]] + [str(a) for a in argv]
        proc = Process(argv, env=self.env, name="%s:%s" % (host, name))
        proc.__enter__()
        self.procs.append(proc)
        return proc

    def service(self, host, program, config):
        return self.spawn(host, os.path.basename(program),
                          [os.path.join(self.args.bin, program), "--config", self.configs[config],
                           "--domain", self.domain])

    def probe(self, host, duration_s):
        argv = [os.path.join(self.args.bin, "tests/services/xhmap_service_probe"),
                "--domain", self.domain, "--duration", duration_s,
                "--transport", self.transport]
        argv += probe.expectation_args(scene.discs(), scene.FREE_POINTS)
        return self.spawn(host, "probe", argv)

    def watch_veth(self):
        """Starts rtps_guard on B's end of the veth; returns it once it watches."""
        ready = os.path.join(self.folder, "guard.ready")
        guard = self.spawn("B", "rtps_guard", [sys.executable, GUARD, "--ready", ready,
                                               "--interface", self.hosts.dev["B"]])
        deadline = time.monotonic() + 10
        while not os.path.exists(ready):
            if not guard.running() or time.monotonic() > deadline:
                raise Failure("rtps_guard did not start: %s" % guard.lines()[-3:])
            time.sleep(0.05)
        return guard

    def output(self):
        return "\n".join("--- %s (exit %s)\n%s" % (p.name, p.returncode, "\n".join(p.lines()[-15:]))
                         for p in self.procs)


def test_profiles(shipped, folder, server_addr):
    """The shipped profiles, but for discovery_client: the server at
    'server_addr' and UDP on every interface (the shipped client whitelists
    127.0.0.1, where its server is)."""
    with open(shipped) as f:
        text = f.read()
    start = text.index('<participant profile_name="discovery_client">')
    end = text.index("</participant>", start)
    client = text[start:end]
    client = client.replace("<transport_id>xhmap_udp_loopback</transport_id>",
                            "<transport_id>xhmap_udp</transport_id>")
    client, n = re.subn(r"<address>127\.0\.0\.1</address>",
                        "<address>%s</address>" % server_addr, client)
    if n != 1 or "xhmap_udp_loopback" in client:
        raise Failure("unexpected discovery_client profile in %s" % shipped)
    path = os.path.join(folder, "profiles.xml")
    with open(path, "w") as f:
        f.write(text[:start] + client + text[end:])
    return path


def config_copy(path, folder, transport):
    """The configuration 'path' with dds.transport 'transport' and its
    relative file names made absolute."""
    base = os.path.dirname(os.path.abspath(path))
    out = []
    with open(path) as f:
        for line in f:
            m = re.match(r"^(\s*transport:\s*)\S+(.*)$", line)
            if m:
                line = "%s%s%s\n" % (m.group(1), transport, m.group(2))
            m = re.match(r"^(\s*(?:file|pipeline_file):\s*)(\S+)(.*)$", line)
            if m and not os.path.isabs(m.group(2)):
                line = "%s%s%s\n" % (m.group(1), os.path.normpath(os.path.join(base, m.group(2))),
                                     m.group(3))
            out.append(line)
    copy = os.path.join(folder, os.path.basename(path))
    with open(copy, "w") as f:
        f.writelines(out)
    return copy


def wait_good_grids(proc, count, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and proc.running():
        if sum(1 for g in probe.grids(proc.lines()) if g.good) >= count:
            return True
        time.sleep(0.2)
    return sum(1 for g in probe.grids(proc.lines()) if g.good) >= count


def start_server(run):
    fastdds = shutil.which("fastdds")
    server = run.spawn("A", "fastdds", [fastdds, "discovery", "-i", 0, "-l",
                                        run.hosts.addr["A"], "-p", SERVER_PORT])
    if server.wait_for(r"Server is running", 15) is None:
        raise Failure("the discovery server did not start")


def case_flow(run):
    """Camera in A, obstacles and probe in B: good grids reach the probe.
    Discovery clients first run without their server: no grid, not even
    within B."""
    client = run.transport == "discovery_client"
    if client and shutil.which("fastdds") is None:
        raise Skip("no fastdds tool (Debian package fastdds-tools)")
    run.service("A", "services/camera/xhmap-camera", "camera.yaml")
    run.service("B", "services/obstacle/xhmap-obstacles", "obstacle.yaml")
    watch = run.probe("B", FLOW_S + APART_S + 10)
    if client:
        time.sleep(APART_S)
        if probe.grids(watch.lines()) or probe.diags(watch.lines()):
            raise Failure("clients met with no discovery server running")
        print("no server: no grid and no diagnostics in %.0f s" % APART_S)
        start_server(run)
    if not wait_good_grids(watch, GOOD_GRIDS, FLOW_S):
        raise Failure("the probe in B got %d good grids of %d (%d wanted) in %.0f s"
                      % (sum(g.good for g in probe.grids(watch.lines())),
                         len(probe.grids(watch.lines())), GOOD_GRIDS, FLOW_S))
    print("%s: %d grids in B from the camera in A, %d good"
          % (run.transport, len(probe.grids(watch.lines())),
             sum(g.good for g in probe.grids(watch.lines()))))


def case_apart(run):
    """Localhost: the probe in B sees no grid while one in A does."""
    run.service("A", "services/camera/xhmap-camera", "camera.yaml")
    run.service("A", "services/obstacle/xhmap-obstacles", "obstacle.yaml")
    run.service("B", "services/obstacle/xhmap-obstacles", "obstacle.yaml")
    near = run.probe("A", FLOW_S + APART_S + 10)
    far = run.probe("B", FLOW_S + APART_S + 10)
    if not wait_good_grids(near, GOOD_GRIDS, FLOW_S):
        raise Failure("the control probe in A got no %d good grids in %.0f s"
                      % (GOOD_GRIDS, FLOW_S))
    time.sleep(APART_S)
    crossed = probe.grids(far.lines())
    if crossed:
        raise Failure("%d grids reached B over the localhost profile" % len(crossed))
    if not probe.diags(far.lines()):
        raise Failure("the probe in B heard not even B's own obstacle service")
    print("localhost: A's probe %d grids, B's probe 0 grids and %d diagnostics of B's service"
          % (len(probe.grids(near.lines())), len(probe.diags(far.lines()))))


def main():
    parser = services_parser(__doc__)
    parser.add_argument("case", choices=("default", "udp", "discovery_server", "localhost"))
    args = parser.parse_args()
    exit_on_signals()
    runs = []  # the case's Run once made, for its output on failure

    def case():
        if shutil.which("ip") is None:
            raise Skip("no ip command (iproute2)")
        with Hosts() as hosts, tempfile.TemporaryDirectory(prefix="xhmap_netns_") as folder:
            hosts.wait_link()
            with Run(args, hosts, folder, args.case) as run:
                runs.append(run)
                guard = run.watch_veth()
                if args.case == "localhost":
                    case_apart(run)
                else:
                    case_flow(run)
                crossed = guard.stop() == GUARD_SEEN
                if crossed != (args.case != "localhost"):
                    raise Failure("RTPS on the veth: expected %s, rtps_guard said %s"
                                  % ("some" if args.case != "localhost" else "none",
                                     guard.lines()[-3:]))
                print("veth: %s" % "; ".join(guard.lines()[-3:]))

    return run_case(args.case, case, lambda: runs[0].output() if runs else None)

if __name__ == "__main__":
    sys.exit(main())
