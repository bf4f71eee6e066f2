#!/usr/bin/env python3
"""The docker-compose deployment end to end, checked from this host.

  PYTHONPATH=tests/support compose_test.py [--probe FILE] [--collect S]

Builds the image and starts docker/compose.yaml detached on a random domain
(each engine step is a scripts/compose.sh subcommand), checks with
xhmap_service_probe that the grids mark the default scene's obstacles
(check_grids.py), stops the deployment, checks that every service exited
with status 0 on SIGTERM, removes it, and checks that no container and no
shared-memory file of the domain is left. The deployment is removed and
the probe stopped however the test ends.

  --probe FILE  the xhmap_service_probe to use (default: the build folder's,
                XHMAP_BUILD_DIR or build/, built when missing)
  --collect S   seconds of grids to collect after the first (default 10)

Environment: as for scripts/compose.sh (XHMAP_COMPOSE_PROJECT, ...).
Exit 0 pass, 1 fail, 2 bad arguments.
"""
import argparse
import os
import sys
import time

import check_grids
from xhmap_testing import process, shm
from xhmap_testing.domains import claim_domain
from xhmap_testing.process import Process

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
COMPOSE_SH = os.path.join(ROOT, "scripts", "compose.sh")
PROFILES = os.path.join(ROOT, "qos_profiles", "xhmap_profiles.xml")
# Budgets of the steps [s]: the first image build on a machine compiles the
# services inside it.
BUILD_TIMEOUT_S = 3000
STEP_TIMEOUT_S = 300
FIRST_GRID_TIMEOUT_S = 180
PROBE_DURATION_S = 900


def log(text):
    print("compose: %s" % text, flush=True)


def compose(*args, env=None, timeout_s=STEP_TIMEOUT_S, quiet=False):
    """Runs scripts/compose.sh ARGS to its end, stopping it after 'timeout_s';
    returns the ended Process. Its output is shown as it comes; quiet keeps
    stdout apart in lines() (stderr in errors()) and shows both only on
    failure."""
    name = "compose.sh %s" % args[0]
    shown = 0

    def show_new(step):
        nonlocal shown
        for line in step.lines(shown):
            print("%s| %s" % (name, line), flush=True)
            shown += 1

    with Process(["bash", COMPOSE_SH] + list(args), env=env, name=name,
                 separate_stderr=quiet) as step:
        deadline = time.monotonic() + timeout_s
        while step.wait(min(1.0, max(0.0, deadline - time.monotonic()))) is None:
            if not quiet:
                show_new(step)
            if time.monotonic() >= deadline:
                log("compose.sh %s did not finish within %g s" % (" ".join(args), timeout_s))
                break
    if not quiet or step.returncode != 0:
        show_new(step)
        for line in step.errors():
            print("%s! %s" % (name, line), flush=True)
    return step


def build_probe():
    """The build folder's probe, built first when it is missing."""
    build_dir = os.environ.get("XHMAP_BUILD_DIR") or os.path.join(ROOT, "build")
    path = os.path.join(build_dir, "tests", "services", "xhmap_service_probe")
    if not os.access(path, os.X_OK):
        for argv in (["bash", os.path.join(ROOT, "scripts", "setup.sh")],
                     ["cmake", "-S", ROOT, "-B", build_dir, "-G", "Ninja",
                      "-DCMAKE_BUILD_TYPE=Release"],
                     ["cmake", "--build", build_dir, "--target", "xhmap_service_probe"]):
            step = process.run(argv, BUILD_TIMEOUT_S)
            print("\n".join(step.lines()), flush=True)
            if step.returncode != 0:
                break
    return path


class ComposeTest:
    def __init__(self, probe_path, collect_s):
        self.probe_path = probe_path
        self.collect_s = collect_s
        self.passed = True

    def check(self, ok, what):
        log("%s %s" % ("PASS" if ok else "FAIL", what))
        self.passed = self.passed and ok
        return ok

    def run(self):
        if not self.check(compose("build", timeout_s=BUILD_TIMEOUT_S).returncode == 0,
                          "the image builds"):
            return
        if compose("status", quiet=True).lines():
            self.check(False, "the project has no containers yet (run scripts/compose.sh down)")
            return
        with claim_domain() as claim:
            self.run_on(claim.domain)

    def run_on(self, domain):
        log("test on domain %d" % domain)
        env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=PROFILES, ROS_LOCALHOST_ONLY="1")
        argv = [self.probe_path, "--domain", domain, "--duration", PROBE_DURATION_S]
        services_log = []
        started = False
        with Process(argv + check_grids.probe_args(), env=env, name="probe") as watch:
            try:
                watch.wait_for("^READY", 10)
                t_up = time.monotonic()
                started = True
                up = compose("compose", "up", "-d", env=dict(os.environ, ROS_DOMAIN_ID=str(domain)))
                self.check(up.returncode == 0, "the deployment starts")
                first = up.returncode == 0 and watch.wait_for("^GRID", FIRST_GRID_TIMEOUT_S)
                if self.check(bool(first), "a grid arrives within %d s of 'up -d'"
                              % FIRST_GRID_TIMEOUT_S):
                    log("first grid %.1f s after 'up -d'; collecting for %g s"
                        % (time.monotonic() - t_up, self.collect_s))
                    time.sleep(self.collect_s)
                self.check(watch.stop() == 0, "the probe exits with status 0")
                services_log = compose("compose", "logs", "--no-color", quiet=True).lines()
                self.stop_deployment()
            finally:
                if started:
                    self.check(compose("down").returncode == 0,
                               "the deployment is removed, no container left")
        if not check_grids.report(watch.lines()):
            self.passed = False
        leftovers = sorted(shm.domain_port_files(shm.files(), domain))
        self.check(not leftovers, "no shared-memory files of domain %d left %s"
                   % (domain, " ".join(leftovers)))
        if not self.passed:
            print("--- probe (last 40 lines)\n" + "\n".join(watch.lines()[-40:]))
            print("--- services (last 60 lines)\n" + "\n".join(services_log[-60:]), flush=True)

    def stop_deployment(self):
        """Stops the containers and checks how each service ended."""
        t_stop = time.monotonic()
        self.check(compose("compose", "stop").returncode == 0, "the deployment stops")
        log("stop took %.1f s" % (time.monotonic() - t_stop))
        containers = compose("status", quiet=True).lines()
        self.check(bool(containers), "the stopped containers are there to inspect")
        for line in containers:
            name, state, code = (line.split() + ["?", "?"])[:3]
            self.check(state == "exited" and code == "0",
                       "%s exited with status %s on SIGTERM (%s)" % (name, code, state))


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--probe", help="the xhmap_service_probe to use")
    parser.add_argument("--collect", type=float, default=10.0, metavar="S",
                        help="seconds of grids after the first")
    args = parser.parse_args()
    process.exit_on_signals()
    probe_path = os.path.abspath(args.probe) if args.probe else build_probe()
    if not os.access(probe_path, os.X_OK):
        log("FAIL no probe at %s" % probe_path)
        return 1
    test = ComposeTest(probe_path, args.collect)
    test.run()
    log("PASS" if test.passed else "FAIL")
    return 0 if test.passed else 1


if __name__ == "__main__":
    sys.exit(main())
