#!/usr/bin/env python3
"""Runs two DDS peer processes against each other on a fresh domain.

Process A starts first. Process B starts once A has printed a line matching
--b-after (if given), then after --b-delay seconds. Both must finish with their
expected exit status (default 0) within --timeout seconds, and their output
must match the --a-match / --b-match patterns, otherwise this script fails
and prints everything both processes said. Children are killed whenever this
script ends, however it ends.

Commands are given whole and split like a shell would (no shell is run);
"{domain}" in a command or in an --env value is replaced by the domain id,
picked at random in [1, 200] per run (skipping ids that another run of this
script on the machine holds) unless --domain is given. The domain is also
exported as ROS_DOMAIN_ID. --cyclone-config sets CYCLONEDDS_URI, so a
Cyclone DDS peer stays on the interfaces that file allows; a peer of another
vendor gets its own settings through --env.

Exit status: 0 pass, 1 a check failed, 2 bad arguments.

Example:
  run_peer_pair.py --cyclone-config cyclonedds_localhost.xml \\
      --a "peer send-grid --domain {domain} --topic rt/obstacles/grid" \\
      --b "peer recv-grid --domain {domain} --topic rt/obstacles/grid" \\
      --b-after "^WROTE "
"""

import argparse
import fcntl
import os
import random
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import threading
import time

PREFIX = "run_peer_pair:"
DOMAIN_MIN = 1
DOMAIN_MAX = 200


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
    parser.add_argument("--domain", type=int, help="domain id (default: random in [1, 200])")
    parser.add_argument(
        "--cyclone-config", metavar="FILE", help="Cyclone DDS XML file, exported as CYCLONEDDS_URI"
    )
    parser.add_argument(
        "--env", action="append", default=[], metavar="KEY=VALUE",
        help="extra environment for both processes (repeatable)",
    )
    args = parser.parse_args(argv)
    if args.b is None and (args.b_after or args.b_match or args.b_delay):
        parser.error("--b-after, --b-delay and --b-match need --b")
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


def _load_prctl():
    """prctl from libc, or None where it is not available."""
    try:
        import ctypes

        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


_PRCTL = _load_prctl()
_PR_SET_PDEATHSIG = 1


def _die_with_parent():
    """Runs in the child before exec: it gets SIGTERM if this script dies."""
    if _PRCTL is not None:
        _PRCTL(_PR_SET_PDEATHSIG, int(signal.SIGTERM))


class Peer:
    """One child process whose stdout and stderr are collected line by line."""

    def __init__(self, name, command, env):
        self.name = name
        self.command = command
        self.lines = []
        self.stderr_lines = []
        self._lock = threading.Condition()
        self.process = subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            env=env,
            start_new_session=True,
            preexec_fn=_die_with_parent,
            universal_newlines=True,
            errors="replace",
        )
        self._readers = [
            threading.Thread(target=self._pump, args=(self.process.stdout, self.lines), daemon=True),
            threading.Thread(
                target=self._pump, args=(self.process.stderr, self.stderr_lines), daemon=True
            ),
        ]
        for reader in self._readers:
            reader.start()

    def _pump(self, stream, sink):
        for line in stream:
            with self._lock:
                sink.append(line.rstrip("\n"))
                self._lock.notify_all()
        with self._lock:
            self._lock.notify_all()

    def wait_for_line(self, pattern, deadline):
        """True once a stdout line matches; False if the process ends or time runs out."""
        regex = re.compile(pattern)
        seen = 0
        with self._lock:
            while True:
                for line in self.lines[seen:]:
                    if regex.search(line):
                        return True
                seen = len(self.lines)
                if self.process.poll() is not None and not self._readers[0].is_alive():
                    return False
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._lock.wait(min(remaining, 0.1))

    def wait(self, deadline):
        """The exit status, or None if the process is still running at the deadline."""
        try:
            self.process.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            return None
        for reader in self._readers:
            reader.join(timeout=2.0)
        return self.process.returncode

    def kill(self):
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.process.wait()

    def report(self):
        status = self.process.poll()
        out = ["--- %s: %s" % (self.name, " ".join(shlex.quote(c) for c in self.command))]
        out.append("--- %s exit status: %s" % (self.name, "running" if status is None else status))
        out.extend("%s| %s" % (self.name, line) for line in self.lines)
        out.extend("%s! %s" % (self.name, line) for line in self.stderr_lines)
        return "\n".join(out)


def claim_domain():
    """A random free domain id and the open lock file that reserves it.

    Runs of this script on one machine (e.g. ctest -j) hold an exclusive lock
    per domain, so two pairs never share a domain and see each other's
    samples. The lock goes away with the process, however it ends.
    """
    candidates = list(range(DOMAIN_MIN, DOMAIN_MAX + 1))
    random.shuffle(candidates)
    for domain in candidates:
        path = os.path.join(tempfile.gettempdir(), "xhmap_interop_domain_%d.lock" % domain)
        lock = open(path, "a")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        return domain, lock
    raise RuntimeError("every domain in [%d, %d] is in use" % (DOMAIN_MIN, DOMAIN_MAX))


def check(peer, status, expected, patterns):
    """Problems found with one finished (or not) peer, as messages."""
    problems = []
    if status is None:
        problems.append("%s did not finish in time" % peer.name)
    elif status != expected:
        problems.append("%s exited with %d, expected %d" % (peer.name, status, expected))
    for pattern in patterns:
        regex = re.compile(pattern)
        if not any(regex.search(line) for line in peer.lines):
            problems.append("%s printed no line matching %r" % (peer.name, pattern))
    return problems


def run(args):
    lock = None  # held open, and so locked, until this process exits
    if args.domain is not None:
        domain = args.domain
    else:
        domain, lock = claim_domain()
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
        a = Peer("A", command(args.a), env)
        peers.append(a)
        b = None
        if args.b is not None:
            ready = True
            if args.b_after:
                ready = a.wait_for_line(args.b_after, deadline)
                if not ready:
                    problems.append("A printed no line matching %r before B was due" % args.b_after)
            if ready:
                time.sleep(min(args.b_delay, max(0.0, deadline - time.monotonic())))
                b = Peer("B", command(args.b), env)
                peers.append(b)
        problems += check(a, a.wait(deadline), args.a_expect, args.a_match)
        if b is not None:
            problems += check(b, b.wait(deadline), args.b_expect, args.b_match)
    except OSError as error:
        problems.append("cannot start a process: %s" % error)
    finally:
        for peer in peers:
            peer.kill()

    for peer in peers:
        print(peer.report(), flush=True)
    if problems:
        for problem in problems:
            print("%s FAIL: %s" % (PREFIX, problem), flush=True)
        return 1
    print("%s PASS" % PREFIX, flush=True)
    return 0


def main(argv):
    args = parse_args(argv)

    # SIGTERM (e.g. a ctest timeout) unwinds through run()'s cleanup.
    def on_signal(signum, _frame):
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    return run(args)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
