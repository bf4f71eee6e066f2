#!/usr/bin/env python3
"""The docker-compose deployment end to end, checked from this host.

  PYTHONPATH=tests/support compose_test.py [--probe FILE] [--collect S] [--secure]

Checks the compose file (no 'version:' key, a restart policy and a non-root
user for each service), builds the image and checks that it has a
HEALTHCHECK, starts docker/compose.yaml detached on a random domain (each
engine step is a scripts/compose.sh subcommand), checks with
xhmap_service_probe that the grids mark the default scene's obstacles
(check_grids.py), and while they flow that every service runs as the
deployment's non-root uid and passes its health command (run here with
'docker exec': podman runs HEALTHCHECKs only from systemd timers). Then it
stops the deployment, checks that every service exited with status 0 on
SIGTERM, removes it, and checks that no container and no shared-memory file
of the domain is left. The deployment is removed and the probe stopped
however the test ends. It prints the host's net.core.rmem_max, with a
warning when it is below what the DDS settings ask for.

The services run as XHMAP_UID:XHMAP_GID, by default this user's, or
1000:1000 when this is root; the probe runs as the same uid (Fast DDS
shared memory of another uid delivers nothing).

  --probe FILE  the xhmap_service_probe to use (default: the build folder's,
                XHMAP_BUILD_DIR or build/, built when missing)
  --collect S   seconds of grids to collect after the first (default 10)
  --secure      the same with DDS Security: a keystore made now with
                scripts/security.sh demo (owned by the services' uid), the
                services in their enclaves (docker/compose.secure.yaml,
                Enforce) and the probe in /xhmap/listener

Environment: as for scripts/compose.sh (XHMAP_COMPOSE_PROJECT, ...).
Exit 0 pass, 1 fail, 2 bad arguments.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

import check_grids
import deployment_checks
from xhmap_testing import process, shm
from xhmap_testing.arguments import program_parser
from xhmap_testing.domains import claim_domain
from xhmap_testing.process import Process

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
COMPOSE_SH = os.path.join(ROOT, "scripts", "compose.sh")
SECURITY_SH = os.path.join(ROOT, "scripts", "security.sh")
PROBE_ENCLAVE = "/xhmap/listener"
PROFILES = os.path.join(ROOT, "qos_profiles", "xhmap_profiles.xml")
COMPOSE_FILE = os.path.join(ROOT, "docker", "compose.yaml")
IMAGE = "xhmap:latest"
HEALTH_COMMAND = "/opt/xhmap/bin/xhmap-health"
# The image's user, for a deployment started by root.
DEFAULT_ID = 1000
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


def deployment_ids():
    """(uid, gid) the services run as: XHMAP_UID/XHMAP_GID, else this
    process's, else DEFAULT_ID when this is root."""
    def pick(variable, own):
        value = os.environ.get(variable)
        if value:
            return int(value)
        return own if own != 0 else DEFAULT_ID
    return pick("XHMAP_UID", os.getuid()), pick("XHMAP_GID", os.getgid())


class ComposeTest:
    def __init__(self, probe_path, collect_s, keystore=None):
        self.probe_path = probe_path
        self.collect_s = collect_s
        self.passed = True
        self.uid, self.gid = deployment_ids()
        self.env = dict(os.environ, XHMAP_UID=str(self.uid), XHMAP_GID=str(self.gid))
        self.probe_env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=PROFILES,
                              ROS_LOCALHOST_ONLY="1")
        self.secure = bool(keystore)
        if keystore:
            self.env.update(XHMAP_KEYSTORE=keystore, ROS_SECURITY_STRATEGY="Enforce")
            self.probe_env.update(ROS_SECURITY_ENABLE="true", ROS_SECURITY_STRATEGY="Enforce",
                                  ROS_SECURITY_KEYSTORE=keystore,
                                  ROS_SECURITY_ENCLAVE_OVERRIDE=PROBE_ENCLAVE)

    def check(self, ok, what):
        log("%s %s" % ("PASS" if ok else "FAIL", what))
        self.passed = self.passed and ok
        return ok

    def check_all(self, results):
        for ok, what in results:
            self.check(ok, what)

    def run(self):
        log(deployment_checks.host_rmem_max()[1])
        self.check_all(deployment_checks.compose_file(COMPOSE_FILE, self.env))
        if not self.check(compose("build", timeout_s=BUILD_TIMEOUT_S).returncode == 0,
                          "the image builds"):
            return
        # The engine's own CLI: podman's Docker API leaves the HEALTHCHECK out.
        inspect = compose("engine", "image", "inspect", IMAGE, quiet=True)
        self.check_all(deployment_checks.image_healthcheck(inspect.lines()))
        if compose("status", quiet=True).lines():
            self.check(False, "the project has no containers yet (run scripts/compose.sh down)")
            return
        with claim_domain() as claim:
            self.run_on(claim.domain)

    def run_on(self, domain):
        log("test on domain %d, services as uid %d gid %d" % (domain, self.uid, self.gid))
        self.env["ROS_DOMAIN_ID"] = str(domain)
        env = self.probe_env
        argv = [self.probe_path, "--domain", domain, "--duration", PROBE_DURATION_S]
        if os.getuid() == 0 and self.uid != 0:
            # The probe takes the services' uid, so that shared memory delivers.
            argv = ["setpriv", "--reuid", self.uid, "--regid", self.gid, "--clear-groups"] + argv
        services_log = []
        started = False
        with Process(argv + check_grids.probe_args(), env=env, name="probe") as watch:
            try:
                watch.wait_for("^READY", 10)
                t_up = time.monotonic()
                started = True
                up = compose("compose", "up", "-d", env=self.env)
                self.check(up.returncode == 0, "the deployment starts")
                first = up.returncode == 0 and watch.wait_for("^GRID", FIRST_GRID_TIMEOUT_S)
                if self.check(bool(first), "a grid arrives within %d s of 'up -d'"
                              % FIRST_GRID_TIMEOUT_S):
                    log("first grid %.1f s after 'up -d'; collecting for %g s"
                        % (time.monotonic() - t_up, self.collect_s))
                    if self.secure:
                        self.check_outsider(argv)
                    else:
                        time.sleep(self.collect_s)
                    self.check_running()
                self.check(watch.stop() == 0, "the probe exits with status 0")
                services_log = compose("compose", "logs", "--no-color", env=self.env,
                                       quiet=True).lines()
                self.stop_deployment()
            finally:
                if started:
                    self.check(compose("down", env=self.env).returncode == 0,
                               "the deployment is removed, no container left")
        if not check_grids.report(watch.lines()):
            self.passed = False
        leftovers = sorted(shm.domain_port_files(shm.files(), domain))
        self.check(not leftovers, "no shared-memory files of domain %d left %s"
                   % (domain, " ".join(leftovers)))
        if not self.passed:
            print("--- probe (last 40 lines)\n" + "\n".join(watch.lines()[-40:]))
            print("--- services (last 60 lines)\n" + "\n".join(services_log[-60:]), flush=True)

    def check_outsider(self, argv):
        """While the secured grids flow: a probe without security gets none."""
        plain = {k: v for k, v in self.probe_env.items() if not k.startswith("ROS_SECURITY_")}
        with Process(argv[:argv.index("--duration") + 1] + [self.collect_s], env=plain,
                     name="outsider") as outsider:
            outsider.wait(self.collect_s + 10)
            grids = sum(1 for line in outsider.lines() if line.startswith("GRID"))
        self.check(grids == 0, "a probe without security gets no grid in %g s (%d)"
                   % (self.collect_s, grids))

    def check_running(self):
        """While the grids flow: each service's uid and health command."""
        names = [line.split()[0] for line in compose("status", quiet=True).lines()]
        if not self.check(bool(names), "the running containers are there to inspect"):
            return
        fields = "{{.Name}} {{.State.Pid}} {{.Config.User}} {{if .State.Health}}" \
                 "{{.State.Health.Status}}{{else}}-{{end}}"
        inspect = compose("docker", "inspect", "--format", fields, *names, quiet=True)
        for line in inspect.lines():
            name, pid, user, engine_health = (line.split() + ["?"] * 4)[:4]
            name = name.lstrip("/")
            uid = deployment_checks.process_uid(int(pid)) if pid.isdigit() else None
            if uid is not None:
                self.check(uid == self.uid, "%s: the service process %s runs as uid %d (%s)"
                           % (name, pid, uid, user))
            exec_id = compose("docker", "exec", name, "id", "-u", quiet=True)
            seen = (exec_id.lines() + ["?"])[0]
            self.check(exec_id.returncode == 0 and seen == str(self.uid) and seen != "0",
                       "%s: commands in it run as uid %s, not root (engine health: %s)"
                       % (name, seen, engine_health))
            health = compose("docker", "exec", name, HEALTH_COMMAND, quiet=True)
            self.check(health.returncode == 0, "%s: the health command passes: %s"
                       % (name, " ".join(health.lines()) or "exit %s" % health.returncode))

    def stop_deployment(self):
        """Stops the containers and checks how each service ended."""
        t_stop = time.monotonic()
        self.check(compose("compose", "stop", env=self.env).returncode == 0,
                   "the deployment stops")
        log("stop took %.1f s" % (time.monotonic() - t_stop))
        containers = compose("status", quiet=True).lines()
        self.check(bool(containers), "the stopped containers are there to inspect")
        for line in containers:
            name, state, code = (line.split() + ["?", "?"])[:3]
            self.check(state == "exited" and code == "0",
                       "%s exited with status %s on SIGTERM (%s)" % (name, code, state))


def main():
    parser = program_parser(__doc__)
    parser.add_argument("--probe", help="the xhmap_service_probe to use")
    parser.add_argument("--collect", type=float, default=10.0, metavar="S",
                        help="seconds of grids after the first")
    parser.add_argument("--secure", action="store_true", help="with DDS Security")
    args = parser.parse_args()
    process.exit_on_signals()
    probe_path = os.path.abspath(args.probe) if args.probe else build_probe()
    if not os.access(probe_path, os.X_OK):
        log("FAIL no probe at %s" % probe_path)
        return 1
    folder = tempfile.mkdtemp(prefix="xhmap_compose_")
    try:
        keystore = make_keystore(os.path.join(folder, "keystore")) if args.secure else None
        test = ComposeTest(probe_path, args.collect, keystore)
        test.run()
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    log("PASS" if test.passed else "FAIL")
    return 0 if test.passed else 1


def make_keystore(path):
    """A demo keystore at 'path', readable by the services' uid (and the
    probe's, the same): key.pem is mode 600."""
    subprocess.run(["bash", SECURITY_SH, "demo", path], check=True, stdout=subprocess.DEVNULL)
    uid, gid = deployment_ids()
    os.chmod(os.path.dirname(path), 0o755)
    for top, dirs, files in os.walk(path):
        for name in [top] + [os.path.join(top, n) for n in dirs + files]:
            os.chown(name, uid, gid, follow_symlinks=False)
    log("keystore %s for uid %d" % (path, uid))
    return path


if __name__ == "__main__":
    sys.exit(main())
