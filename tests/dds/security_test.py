"""DDS Security between processes, on a random domain over the loopback
only, with a keystore made by scripts/security.sh in a temporary folder
that is removed at the end.

    security_test.py --bin BUILD_DIR --source SOURCE_DIR --profiles XML CASE

  flow      the secured obstacle service and a secured probe (the listener
            enclave) on UDP alone (the localhost profile without shared
            memory). A participant without security on the same domain
            matches none of the secured endpoints, reads no grid, and the
            disparity frames it publishes are not processed (the obstacle
            service's diagnostics count 0 frames). Then the secured camera
            starts: grids of the scene flow and frames are counted. A raw
            capture of the domain's UDP ports sees the plaintext USER_DATA
            of the participant announcements and, from a pair of
            participants without security, their disparity's frame id, but
            none of the secured payloads' frame ids.
  refusals  with the obstacle service secured: a participant whose
            certificate comes from another CA never matches its grid
            writer (an enrolled one does); the tilt enclave cannot make a
            writer of rt/obstacles/grid (the obstacle enclave can); an
            expired certificate and a changed permissions.p7s stop the
            participant with a line naming the file and what is wrong; a
            missing key under Enforce is exit status 2 naming the file,
            under Permissive a warning and the service runs.
Exit: 0 pass, 1 fail, 77 skipped (no raw socket for the capture).
"""
import os
import re
import shutil
import sys
import tempfile
import time

from xhmap_testing import probe, scene
from xhmap_testing.arguments import program_parser
from xhmap_testing.capture import CaptureUnavailable, LoopbackCapture
from xhmap_testing.domains import random_domain
from xhmap_testing.outcome import Failure, Skip, check, run_case
from xhmap_testing.process import Process, exit_on_signals
from xhmap_testing.services import PROBE, PROGRAMS, clean_dds_env

SECURITY_VARIABLES = ("ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE",
                      "ROS_SECURITY_ENCLAVE_OVERRIDE")
FASTDDS_PEER = "tests/dds/xhmap_fastdds_peer"
RAW_PUBLISHER = "tests/dds/xhmap_raw_publisher"
# In the secured samples: the camera's disparity and the grid's frame ids.
SECRETS = (b"camera_left_optical_frame", b"base_link")
# Plaintext a listener on the wire sees: the participants' USER_DATA, and
# the frame id of the pair without security's disparity.
ANNOUNCED = b"enclave=/xhmap/obstacles;"
PLAIN_DISPARITY = b"stereo_left"
# xhmap_fastdds_peer's status for a DDS error.
EXIT_DDS_ERROR = 4
# Fast DDS colours its log lines.
ANSI_COLOUR = re.compile(r"\x1b\[[0-9;]*m")
# The disparity stream carries at least this much over UDP while it flows [bytes].
MIN_CAPTURED_BYTES = 5 * 1024 * 1024


class Run:
    """The processes and the keystore of one case; all gone at the end."""

    def __init__(self, args):
        self.args = args
        self.domain = random_domain()
        self.folder = tempfile.mkdtemp(prefix="xhmap_security_")
        self.keystore = os.path.join(self.folder, "keystore")
        self.procs = []
        self.plain_env = self.secure_env = None

    def prepare(self):
        """The environments and the demo keystore."""
        profiles = self._udp_only_profiles()
        self.plain_env = clean_dds_env(profiles, ROS_LOCALHOST_ONLY="1")
        for name in SECURITY_VARIABLES:
            self.plain_env.pop(name, None)
        self.secure_env = dict(self.plain_env, ROS_SECURITY_ENABLE="true",
                               ROS_SECURITY_STRATEGY="Enforce", ROS_SECURITY_KEYSTORE=self.keystore)
        self.security_sh("demo", self.keystore)
        print("security_test: domain %d, keystore %s" % (self.domain, self.keystore), flush=True)

    def _udp_only_profiles(self):
        """The shipped profiles with shared memory taken out of 'localhost'."""
        with open(self.args.profiles) as f:
            text = f.read()
        start = text.index('<participant profile_name="localhost">')
        end = text.index("</participant>", start)
        shm_line = "<transport_id>xhmap_shm</transport_id>"
        block = text[start:end]
        if shm_line not in block:
            raise Failure("no shared-memory transport in the localhost profile of %s"
                          % self.args.profiles)
        path = os.path.join(self.folder, "udp_only_profiles.xml")
        with open(path, "w") as f:
            f.write(text[:start] + block.replace(shm_line, "") + text[end:])
        return path

    def security_sh(self, *argv):
        script = os.path.join(self.args.source, "scripts", "security.sh")
        p = self.spawn("security.sh", ["bash", script] + list(argv), self.plain_env)
        if p.wait(60) != 0:
            raise Failure("security.sh %s failed:\n%s" % (" ".join(argv), p.describe()))

    def spawn(self, name, argv, env):
        p = Process(argv, env=env, name=name)
        self.procs.append(p)
        return p

    def bin(self, relative):
        return os.path.join(self.args.bin, relative)

    def env(self, enclave=None, **extra):
        """The secured environment, the files of 'enclave' when given."""
        env = dict(self.secure_env, **extra)
        if enclave:
            env["ROS_SECURITY_ENCLAVE_OVERRIDE"] = enclave
        return env

    def service(self, name, env=None):
        program, config = PROGRAMS[name]
        return self.spawn(name, [self.bin(program), "--config",
                                 os.path.join(self.args.source, "tests", "services", config),
                                 "--domain", str(self.domain)], env or self.env())

    def peer(self, name, mode, topic, env, *extra):
        return self.spawn(name, [self.bin(FASTDDS_PEER), mode, "--domain", str(self.domain),
                                 "--topic", topic] + [str(e) for e in extra], env)

    def finish(self):
        for p in reversed(self.procs):
            p.stop()
        shutil.rmtree(self.folder, ignore_errors=True)

    def describe(self):
        return "\n".join(p.describe() for p in self.procs)


def frames_counted(lines):
    """The obstacle service's 'frames' diagnostics values in 'lines'."""
    return [d.number("frames") for d in probe.diags(lines, "xhmap_obstacles")]


def case_flow(run):
    try:
        capture = LoopbackCapture(run.domain, SECRETS + (ANNOUNCED, PLAIN_DISPARITY))
    except CaptureUnavailable as e:
        raise Skip(str(e))
    with capture:
        run.service("obstacles")
        watch = run.spawn("probe", [run.bin(PROBE), "--domain", run.domain, "--duration", 60] +
                          probe.expectation_args(scene.discs(), scene.FREE_POINTS),
                          run.env("/xhmap/listener"))
        check(watch.wait_for(r"^DIAG name=xhmap_obstacles ", 20) is not None,
              "the secured probe gets the obstacle service's diagnostics")
        intruder = run.peer("intruder", "recv-grid", "rt/obstacles/grid", run.plain_env,
                            "--timeout", 6)
        fake = run.spawn("fake_frames", [run.bin(RAW_PUBLISHER), "--domain", run.domain, "--case",
                                         "good", "--count", 40, "--rate", 10, "--wait", 4,
                                         "--unmatched", "--linger", 1], run.plain_env)
        plain_reader = run.peer("plain_reader", "recv-disparity", "rt/plain_control",
                                run.plain_env, "--timeout", 15, "--count", 3)
        plain_writer = run.peer("plain_writer", "send-disparity", "rt/plain_control",
                                run.plain_env, "--timeout", 15)
        status = intruder.wait(20)
        line = intruder.wait_for(r"^TIMEOUT", 1) or ""
        check(status == 3 and "0 of 1 received" in line and "matched writers 0)" in line,
              "a participant without security reads no grid and matches no writer: %s" % line)
        check(fake.wait(20) == 0 and fake.wait_for(r"^NO READER", 1) is not None,
              "its disparity writer matched no reader; it sent its frames all the same")
        mark = watch.line_count()
        time.sleep(1.5)  # a diagnostics period after the last fake frame
        counted = frames_counted(watch.lines())
        check(len(counted) >= 3 and all(n == 0 for n in counted),
              "the obstacle service processed none of them: frames %s" % counted[-5:])
        check(plain_reader.wait(20) == 0 and plain_writer.wait(20) == 0,
              "the pair without security exchanged disparity frames")
        run.service("camera")
        tilt = run.service("tilt")
        deadline = time.monotonic() + 30
        while True:
            good = [g for g in probe.grids(watch.lines(mark)) if g.good]
            counted = max(frames_counted(watch.lines(mark)) or [0])
            if (len(good) >= 5 and counted > 0) or time.monotonic() > deadline:
                break
            time.sleep(0.5)
        check(len(good) >= 5, "with the secured camera, grids of the scene flow: %d good grids"
              % len(good))
        check(counted > 0, "and the obstacle service counts its frames: %d" % counted)
        diag = watch.wait_for(r"^DIAG name=xhmap_tilt .* tf_static=sent", 10, mark)
        check(diag is not None and tilt.running(),
              "the secured tilt service publishes, its static transform included: %s"
              % (diag or tilt.lines()[-3:]))
        for p in reversed(run.procs):
            p.stop()
    print("capture: %d datagrams, %d bytes to the domain's ports; %s" % (
        capture.packets, capture.payload_bytes,
        ", ".join("%s in %d" % (p.decode(), n) for p, n in capture.counts.items())), flush=True)
    check(capture.payload_bytes >= MIN_CAPTURED_BYTES,
          "the disparity went over UDP (%d bytes captured)" % capture.payload_bytes)
    check(capture.counts[ANNOUNCED] > 0 and capture.counts[PLAIN_DISPARITY] > 0,
          "the capture sees plaintext: the announced enclave and the unsecured pair's frame id")
    check(all(capture.counts[s] == 0 for s in SECRETS),
          "no secured frame id is in the clear: %s" % [s.decode() for s in SECRETS])


def case_refusals(run):
    keys = run.keystore
    run.security_sh("create-enclave", keys, "/test/expired", "--subscribe", "rt/obstacles/grid",
                    "--valid-from", "20200101000000Z", "--valid-until", "20210101000000Z")
    other = os.path.join(run.folder, "other_keystore")
    run.security_sh("create-keystore", other)
    run.security_sh("create-enclave", other, "/xhmap/listener")
    tampered = os.path.join(keys, "enclaves", "test", "tampered")
    shutil.copytree(os.path.join(keys, "enclaves", "xhmap", "listener"), tampered, symlinks=True)
    with open(os.path.join(tampered, "permissions.p7s")) as f:
        text = f.read()
    with open(os.path.join(tampered, "permissions.p7s"), "w") as f:
        f.write(text.replace("<topic>rt/tilt/imu</topic>", "<topic>rt/*</topic>"))
    nokey = os.path.join(keys, "enclaves", "test", "nokey")
    shutil.copytree(os.path.join(keys, "enclaves", "xhmap", "tilt"), nokey, symlinks=True)
    os.remove(os.path.join(nokey, "key.pem"))

    obstacles = run.service("obstacles")
    enrolled = run.peer("enrolled", "recv-grid", "rt/obstacles/grid", run.env("/xhmap/listener"),
                        "--timeout", 6)
    stranger = run.peer("other_ca", "recv-grid", "rt/obstacles/grid",
                        run.env("/xhmap/listener", ROS_SECURITY_KEYSTORE=other), "--timeout", 6)
    enrolled.wait(20)
    stranger.wait(20)
    line = enrolled.wait_for(r"^TIMEOUT", 1) or ""
    check("matched writers 1)" in line, "an enrolled reader matches the grid writer: %s" % line)
    line = stranger.wait_for(r"^TIMEOUT", 1) or ""
    check("matched writers 0)" in line,
          "a certificate of another CA is refused, no writer matched: %s" % line)

    def refused(name, env, mode, topic, patterns, *extra):
        p = run.peer(name, mode, topic, env, *extra)
        rc = p.wait(20)
        for pattern in patterns:
            line = p.wait_for(pattern, 1)
            check(rc == EXIT_DDS_ERROR and line is not None,
                  "%s: exit status %s (expected %d) and %r" % (name, rc, EXIT_DDS_ERROR, line))
            print("  printed: %s" % ANSI_COLOUR.sub("", line).strip(), flush=True)

    refused("tilt_writes_grid", run.env("/xhmap/tilt"), "send-grid", "rt/obstacles/grid",
            [r"rt/obstacles/grid topic not found in allow rule",
             r"cannot create a writer on 'rt/obstacles/grid'"], "--count", 1, "--linger", 0)
    owner = run.peer("obstacles_writes_grid", "send-grid", "rt/obstacles/grid",
                     run.env("/xhmap/obstacles"), "--count", 1, "--linger", 0)
    check(owner.wait(20) == 0, "the obstacle enclave may write rt/obstacles/grid")
    refused("expired", run.env("/test/expired"), "recv-grid", "rt/obstacles/grid",
            [r"certificate '.*/test/expired/cert.pem' expired on 2021-01-01"], "--timeout", 2)
    refused("tampered", run.env("/test/tampered"), "recv-grid", "rt/obstacles/grid",
            [r"signature of '.*/test/tampered/permissions.p7s' does not verify"], "--timeout", 2)

    tilt = run.service("tilt", run.env("/test/nokey"))
    rc = tilt.wait(20)
    line = tilt.wait_for(r"/test/nokey/key.pem' is missing", 1)
    check(rc == 2 and line is not None,
          "Enforce, no key.pem: exit status %s (expected 2), %r" % (rc, line))
    print("  printed: %s" % line.strip(), flush=True)
    tilt = run.service("tilt", run.env("/test/nokey", ROS_SECURITY_STRATEGY="Permissive"))
    line = tilt.wait_for(r"warning: security: .*key.pem' is missing; running without security", 10)
    check(line is not None and tilt.running(),
          "Permissive, no key.pem: the service runs without security, warning %r" % line)
    check(obstacles.running(), "the obstacle service ran through all of it")


CASES = {"flow": case_flow, "refusals": case_refusals}


def main():
    parser = program_parser(__doc__)
    parser.add_argument("--bin", required=True, help="build folder")
    parser.add_argument("--source", required=True, help="source folder")
    parser.add_argument("--profiles", required=True, help="the shipped Fast DDS XML profiles")
    parser.add_argument("case", choices=sorted(CASES))
    args = parser.parse_args()
    exit_on_signals()
    run = Run(args)
    try:
        def case():
            run.prepare()
            CASES[args.case](run)

        return run_case("security_" + args.case, case, run.describe)
    finally:
        run.finish()


if __name__ == "__main__":
    sys.exit(main())
