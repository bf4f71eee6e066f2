#!/usr/bin/env python3
"""Runs two DDS peer processes against each other on a fresh domain.

Process A starts first. Process B starts once A has printed a line matching
--b-after (if given), then after --b-delay seconds. Both must finish with their
expected exit status (default 0) within --timeout seconds, and their output
must match the --a-match / --b-match patterns, otherwise this script fails
and prints everything both processes said. With --a-stop-after-b, A is a
service that runs until B has finished: it must still be running then, and
after SIGTERM it must exit with its expected status. Both run in their own process
group, which is stopped whenever this script ends, however it ends.

Commands are given whole and split like a shell would (no shell is run);
"{domain}" in a command or in an --env value is replaced by the domain id,
picked at random per run by xhmap_testing.domains (in 1..99 but 42, none
that another test on the machine holds) unless --domain is given. The domain is also
exported as ROS_DOMAIN_ID. --cyclone-config sets CYCLONEDDS_URI, so a
Cyclone DDS peer stays on the interfaces that file allows; a peer of another
vendor gets its own settings through --env.

Exit status: 0 pass, 1 a check failed, 2 bad arguments.
Needs PYTHONPATH=tests/support (its ctest entries set it).

Example:
  run_peer_pair.py --cyclone-config cyclonedds_localhost.xml \\
      --a "peer send-grid --domain {domain} --topic rt/obstacles/grid" \\
      --b "peer recv-grid --domain {domain} --topic rt/obstacles/grid" \\
      --b-after "^WROTE "
"""

import argparse
import os
import re
import shlex
import sys
import time

from xhmap_testing.domains import claim_domain
from xhmap_testing.process import Process, exit_on_signals

PREFIX = "run_peer_pair:"
# How long a peer that is still running at the end gets for SIGTERM [s].
STOP_TIMEOUT_S = 5.0


def parse_args(argv):
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--a", required=True, help="command of process A (started first)")
    parser.add_argument("--b", help="command of process B (optional)")
    parser.add_argument(
        "--b-after", metavar="REGEX", help="start B once a line of A's stdout matches"
    )
    parser.add_argument(
        "--b-delay", type=float, default=0.0, metavar="S", help="then wait S seconds more"
    )
    parser.add_argument(
        "--a-stop-after-b", action="store_true",
        help="A runs until B has finished, then gets SIGTERM (A is a service)",
    )
    parser.add_argument("--a-expect", type=int, default=0, metavar="RC", help="A's exit status")
    parser.add_argument("--b-expect", type=int, default=0, metavar="RC", help="B's exit status")
    parser.add_argument(
        "--a-match", action="append", default=[], metavar="REGEX",
        help="a line of A's stdout must match (repeatable)",
    )
    parser.add_argument(
        "--b-match", action="append", default=[], metavar="REGEX",
        help="a line of B's stdout must match (repeatable)",
    )
    parser.add_argument(
        "--timeout", type=float, default=60.0, metavar="S", help="budget for the whole pair"
    )
    parser.add_argument("--domain", type=int, help="domain id (default: a random free one)")
    parser.add_argument(
        "--cyclone-config", metavar="FILE", help="Cyclone DDS XML file, exported as CYCLONEDDS_URI"
    )
    parser.add_argument(
        "--env", action="append", default=[], metavar="KEY=VALUE",
        help="extra environment for both processes (repeatable)",
    )
    args = parser.parse_args(argv)
    if args.b is None and (args.b_after or args.b_match or args.b_delay or args.a_stop_after_b):
        parser.error("--b-after, --b-delay, --b-match and --a-stop-after-b need --b")
    if args.domain is not None and not 0 <= args.domain <= 232:
        parser.error("--domain must be in 0..232")
    if args.timeout <= 0 or args.b_delay < 0:
        parser.error("--timeout must be positive and --b-delay not negative")
    if args.cyclone_config and not os.path.isfile(args.cyclone_config):
        parser.error("--cyclone-config file not found: " + args.cyclone_config)
    for item in args.env:
        if "=" not in item or item.startswith("="):
            parser.error("--env expects KEY=VALUE, got " + repr(item))
    for pattern in [args.b_after or ""] + args.a_match + args.b_match:
        try:
            re.compile(pattern)
        except re.error as error:
            parser.error("bad regular expression %r: %s" % (pattern, error))
    return args


def check(peer, status, expected, patterns):
    """Problems found with one finished (or not) peer, as messages."""
    problems = []
    if status is None:
        problems.append("%s did not finish in time" % peer.name)
    elif status != expected:
        problems.append("%s exited with %d, expected %d" % (peer.name, status, expected))
    for pattern in patterns:
        regex = re.compile(pattern)
        if not any(regex.search(line) for line in peer.lines()):
            problems.append("%s printed no line matching %r" % (peer.name, pattern))
    return problems


def start(name, argv, env):
    return Process(argv, env=env, name=name, separate_stderr=True, stop_timeout_s=STOP_TIMEOUT_S)


def run(args):
    claim = None  # held until this process exits
    if args.domain is not None:
        domain = args.domain
    else:
        claim = claim_domain()
        domain = claim.domain
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain)
    if args.cyclone_config:
        env["CYCLONEDDS_URI"] = "file://" + os.path.abspath(args.cyclone_config)
    for item in args.env:
        key, value = item.split("=", 1)
        env[key] = value.replace("{domain}", str(domain))

    def command(text):
        return [part.replace("{domain}", str(domain)) for part in shlex.split(text)]

    print("%s domain %d" % (PREFIX, domain), flush=True)
    deadline = time.monotonic() + args.timeout
    peers = []
    problems = []
    try:
        a = start("A", command(args.a), env)
        peers.append(a)
        b = None
        if args.b is not None:
            ready = True
            if args.b_after:
                ready = a.wait_for(args.b_after, deadline - time.monotonic()) is not None
                if not ready:
                    problems.append("A printed no line matching %r before B was due" % args.b_after)
            if ready:
                time.sleep(min(args.b_delay, max(0.0, deadline - time.monotonic())))
                b = start("B", command(args.b), env)
                peers.append(b)
        if args.a_stop_after_b and b is not None:
            b_status = b.wait(max(0.0, deadline - time.monotonic()))
            if not a.running():
                problems.append("A ended (status %s) before B had finished" % a.returncode)
            problems += check(a, a.stop(), args.a_expect, args.a_match)
            problems += check(b, b_status, args.b_expect, args.b_match)
        else:
            problems += check(a, a.wait(max(0.0, deadline - time.monotonic())), args.a_expect,
                              args.a_match)
            if b is not None:
                problems += check(b, b.wait(max(0.0, deadline - time.monotonic())),
                                  args.b_expect, args.b_match)
    except OSError as error:
        problems.append("cannot start a process: %s" % error)
    finally:
        for peer in peers:
            peer.stop()
        if claim is not None:
            claim.release()

    for peer in peers:
        print(peer.describe(tail=None), flush=True)
    if problems:
        for problem in problems:
            print("%s FAIL: %s" % (PREFIX, problem), flush=True)
        return 1
    print("%s PASS" % PREFIX, flush=True)
    return 0


def main(argv):
    args = parse_args(argv)
    # SIGTERM (e.g. a ctest timeout) unwinds through run()'s cleanup.
    exit_on_signals()
    return run(args)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
