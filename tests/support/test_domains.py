"""xhmap_testing.domains: every pick is in the one range, a claimed domain
is nobody else's, and a domain something runs on is left alone."""
import os
import random
import subprocess
import sys
import tempfile
import unittest
from unittest import mock

from xhmap_testing import domains, shm


class DomainTest(unittest.TestCase):
    def setUp(self):
        # Locks of their own, and no other DDS program's files in view, so
        # that what runs on this machine meanwhile does not matter.
        folder = tempfile.TemporaryDirectory(prefix="xhmap_domain_test_")
        self.addCleanup(folder.cleanup)
        patches = [mock.patch.object(domains, "LOCK_DIR", folder.name),
                   mock.patch.object(domains.shm, "files", return_value=set())]
        for p in patches:
            p.start()
            self.addCleanup(p.stop)

    def test_the_range_leaves_out_the_defaults_and_the_ephemeral_ports(self):
        self.assertEqual(domains.DOMAINS, tuple(d for d in range(1, 100) if d != 42))
        highest_port = shm.PORT_BASE + shm.DOMAIN_GAIN * (max(domains.DOMAINS) + 1)
        self.assertLessEqual(highest_port, 32768, "below Linux's ephemeral ports")

    def test_every_pick_is_in_range(self):
        rng = random.Random(1)
        picks = set()
        for _ in range(500):
            with domains.claim_domain(rng) as claim:
                picks.add(claim.domain)
        self.assertTrue(picks <= set(domains.DOMAINS), sorted(picks - set(domains.DOMAINS)))
        self.assertNotIn(0, picks)
        self.assertNotIn(42, picks)
        self.assertGreater(len(picks), len(domains.DOMAINS) // 2, "the picks are spread")

    def test_claimed_domains_are_exclusive_until_released(self):
        claims = []
        self.addCleanup(lambda: [c.release() for c in claims])
        for _ in domains.DOMAINS:
            claims.append(domains.claim_domain())
        self.assertEqual(sorted(c.domain for c in claims), list(domains.DOMAINS))
        with self.assertRaisesRegex(RuntimeError, r"every DDS domain in 1\.\.99 \(but \[42\]\)"):
            domains.claim_domain()
        claims[5].release()
        again = domains.claim_domain()
        claims.append(again)
        self.assertEqual(again.domain, claims[5].domain)

    def test_a_domain_another_process_holds_is_skipped(self):
        holder = subprocess.Popen(
            [sys.executable, "-B", "-c",
             "import sys\nfrom xhmap_testing import domains\ndomains.LOCK_DIR = sys.argv[1]\n"
             "print(domains.random_domain(), flush=True)\nsys.stdin.read()\n",
             domains.LOCK_DIR], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.addCleanup(holder.wait, 10)
        self.addCleanup(holder.stdin.close)
        self.addCleanup(holder.stdout.close)
        held = int(holder.stdout.readline())
        claims = []
        self.addCleanup(lambda: [c.release() for c in claims])
        with self.assertRaises(RuntimeError):
            while True:
                claims.append(domains.claim_domain())
        self.assertEqual(sorted(c.domain for c in claims + [mock.Mock(domain=held)]),
                         list(domains.DOMAINS))

    def test_a_domain_with_fast_dds_port_files_is_skipped(self):
        # Port files of every domain but 17: the first port of each, or the
        # last port's mutex.
        files = set()
        for d in domains.DOMAINS:
            first = shm.PORT_BASE + shm.DOMAIN_GAIN * d
            if d != 17:
                files.add("fastrtps_port%d" % first if d % 2 else
                          "sem.fastrtps_port%d_mutex" % (first + shm.DOMAIN_GAIN - 1))
        with mock.patch.object(domains.shm, "files", return_value=files):
            for _ in range(5):
                with domains.claim_domain() as claim:
                    self.assertEqual(claim.domain, 17)

    def test_the_command_line_prints_a_domain(self):
        out = subprocess.run([sys.executable, "-B", "-m", "xhmap_testing.domains"],
                             capture_output=True, text=True, timeout=30, env=dict(os.environ))
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertIn(int(out.stdout), domains.DOMAINS)


if __name__ == "__main__":
    unittest.main()
