"""Discovery as the ROS 2 variables ask for it, between separate processes
(xhmap_discovery_peer, each writing its own topic and reading its peers'),
on a random domain and the loopback only.

    discovery_test.py --peer BIN --profiles XML --test-profiles XML CASE

  crowd          10 processes with the localhost profile all see each
                 other's topics (participant ids 0..9 are within its
                 maxInitialPeersRange of 32)
  crowd_range_4  the same profile with Fast DDS' default range of 4: some
                 pair never meets (what 32 is for)
  off            ROS_AUTOMATIC_DISCOVERY_RANGE=OFF discovers nothing from a
                 LOCALHOST process and is not discovered by it, nor by
                 another OFF one; two LOCALHOST processes meet in the same
                 time
  static_peers   with a profile that announces to no peer and listens to
                 no multicast, ROS_STATIC_PEERS=127.0.0.1 makes two
                 processes meet; without it, unset or with
                 ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (the same), they do
                 not
"""
import os
import re
import sys
import tempfile
import time

from xhmap_testing import domains
from xhmap_testing.arguments import program_parser
from xhmap_testing.outcome import Failure, run_case
from xhmap_testing.process import Process, exit_on_signals
from xhmap_testing.services import clean_dds_env as clean_env

CROWD = 10
# Long enough for two LOCALHOST processes (250 ms announcements) to meet
# many times over on a loaded machine; the negative cases wait as long.
MEET_S = 20.0
APART_S = 8.0


class Peers:
    """Peer processes, all stopped on exit however the test ends."""

    def __init__(self, args, domain):
        self.args = args
        self.domain = domain
        self.procs = {}

    def start(self, name, others, env, transport="localhost", profiles=None):
        argv = [self.args.peer, "--name", name, "--peers", ",".join(others),
                "--domain", self.domain, "--transport", transport, "--timeout", 120]
        if profiles:
            argv += ["--profiles", profiles]
        proc = Process(argv, env=env, name=name)
        proc.__enter__()
        self.procs[name] = proc
        return proc

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for proc in self.procs.values():
            proc.__exit__(None, None, None)
        return False

    def ready(self):
        for name, proc in self.procs.items():
            if proc.wait_for("^READY$", 30) is None:
                raise Failure("%s never got ready: %s" % (name, proc.lines()[-5:]))

    def seen(self, name):
        return {line.split(" ", 1)[1] for line in self.procs[name].lines()
                if line.startswith("SAW ")}

    def wait_all(self, timeout_s):
        """True once every process printed ALL within 'timeout_s'."""
        deadline = time.monotonic() + timeout_s
        for proc in self.procs.values():
            if proc.wait_for("^ALL$", max(0.0, deadline - time.monotonic())) is None:
                return False
        return True

    def report(self):
        return "; ".join("%s saw %s" % (n, sorted(self.seen(n))) for n in self.procs)


def crowd(args, profiles, expect_all):
    names = ["p%d" % i for i in range(CROWD)]
    with Peers(args, domains.random_domain()) as peers:
        for name in names:
            peers.start(name, [n for n in names if n != name], clean_env(profiles))
        peers.ready()
        if expect_all:
            if not peers.wait_all(60.0):
                raise Failure("not every one of %d saw all others: %s" % (CROWD, peers.report()))
            print("all %d processes saw the other %d topics" % (CROWD, CROWD - 1))
        else:
            if peers.wait_all(APART_S * 2):
                raise Failure("with a range of 4 every process met every other: %s"
                              % peers.report())
            unseen = sum(CROWD - 1 - len(peers.seen(n)) for n in names)
            print("range 4: %d of %d sightings missing" % (unseen, CROWD * (CROWD - 1)))


def pair(args, env_a, env_b, meet, transport="localhost", profiles=None):
    with Peers(args, domains.random_domain()) as peers:
        peers.start("a", ["b"], env_a, transport, profiles)
        peers.start("b", ["a"], env_b, transport, profiles)
        peers.ready()
        if meet:
            if not peers.wait_all(MEET_S):
                raise Failure("a and b did not meet in %.0f s: %s" % (MEET_S, peers.report()))
        else:
            time.sleep(APART_S)
            if peers.seen("a") or peers.seen("b"):
                raise Failure("a and b met: %s" % peers.report())
        print("%s: %s" % ("met" if meet else "apart", peers.report()))


def off(args):
    shipped = args.profiles
    local = clean_env(shipped, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    offed = clean_env(shipped, ROS_AUTOMATIC_DISCOVERY_RANGE="OFF")
    pair(args, local, local, meet=True)
    pair(args, offed, local, meet=False)
    pair(args, local, offed, meet=False)
    pair(args, offed, offed, meet=False)


def static_peers(args):
    # The test profiles' "default" profile announces to a dead port only.
    plain = clean_env(args.test_profiles)
    peered = clean_env(args.test_profiles, ROS_STATIC_PEERS="127.0.0.1")
    pair(args, plain, plain, meet=False, transport="default")
    # SUBNET is what unset means: the configured profile, so still apart.
    subnet_alone = clean_env(args.test_profiles, ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET")
    pair(args, subnet_alone, subnet_alone, meet=False, transport="default")
    pair(args, peered, peered, meet=True, transport="default")
    # Peers added by a range that keeps the configured profile.
    subnet = clean_env(args.test_profiles, ROS_STATIC_PEERS="127.0.0.1",
                       ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET")
    pair(args, subnet, subnet, meet=True, transport="default")


def range_4_profiles(shipped, folder):
    with open(shipped) as f:
        text = f.read()
    text, n = re.subn(r"<maxInitialPeersRange>32<", "<maxInitialPeersRange>4<", text)
    if n != 1:
        raise Failure("expected one maxInitialPeersRange of 32 in %s, found %d" % (shipped, n))
    path = os.path.join(folder, "range_4.xml")
    with open(path, "w") as f:
        f.write(text)
    return path


def main():
    parser = program_parser(__doc__)
    parser.add_argument("--peer", required=True)
    parser.add_argument("--profiles", required=True, help="the shipped profiles file")
    parser.add_argument("--test-profiles", required=True)
    parser.add_argument("case", choices=("crowd", "crowd_range_4", "off", "static_peers"))
    args = parser.parse_args()
    exit_on_signals()

    def case():
        if args.case == "crowd":
            crowd(args, args.profiles, expect_all=True)
        elif args.case == "crowd_range_4":
            with tempfile.TemporaryDirectory(prefix="xhmap_discovery_") as folder:
                crowd(args, range_4_profiles(args.profiles, folder), expect_all=False)
        elif args.case == "off":
            off(args)
        else:
            static_peers(args)

    return run_case(args.case, case)

if __name__ == "__main__":
    sys.exit(main())
