"""The DDS domain of a test: one random pick per test, in one range.

DOMAINS is 1..99 without 42:
  - 0 is every DDS program's default, and 42 docker/compose.yaml's;
    100..199 is what scripts/run.sh picks for a hand-run demo;
  - the ports of domain D start at 7400 + 250 D (shm.PORT_BASE), so up to
    D = 99 they stay below Linux's ephemeral ports (32768 on), where an
    outgoing connection of any program could hold one.
A claimed domain is reserved by an exclusive lock on a file in the
temporary folder, so tests run in parallel (ctest -j) never share one; the
lock goes with the claiming process, however it ends. A domain whose
Fast DDS port files exist in /dev/shm is skipped: something else is on it.

    python3 -m xhmap_testing.domains   prints one free domain (for scripts;
                                       the lock ends with that process)
"""
import fcntl
import os
import random
import sys
import tempfile

from . import shm

DOMAIN_MIN = 1
DOMAIN_MAX = 99
RESERVED = frozenset({42})
DOMAINS = tuple(d for d in range(DOMAIN_MIN, DOMAIN_MAX + 1) if d not in RESERVED)

# Where the lock files are: shared by every test on this machine.
LOCK_DIR = tempfile.gettempdir()

_held = []  # claims of random_domain(), kept until this process ends


class DomainClaim:
    """A domain id reserved for this process until release()."""

    def __init__(self, domain, lock):
        self.domain = domain
        self._lock = lock

    def release(self):
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()
        return False


def lock_path(domain):
    return os.path.join(LOCK_DIR, "xhmap_dds_domain_%d.lock" % domain)


def claim_domain(rng=random.SystemRandom()):
    """A random free domain of DOMAINS, reserved until the claim is released
    (or this process ends). Raises RuntimeError when every one is taken."""
    candidates = list(DOMAINS)
    rng.shuffle(candidates)
    busy = shm.files()
    for domain in candidates:
        if shm.domain_port_files(busy, domain):
            continue
        lock = open(lock_path(domain), "a")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        return DomainClaim(domain, lock)
    raise RuntimeError("every DDS domain in %d..%d (but %s) is in use"
                       % (DOMAIN_MIN, DOMAIN_MAX, sorted(RESERVED)))


def random_domain():
    """claim_domain()'s id, held for the rest of this process."""
    claim = claim_domain()
    _held.append(claim)
    return claim.domain


if __name__ == "__main__":
    if len(sys.argv) != 1:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    print(random_domain())
