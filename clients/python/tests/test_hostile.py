"""Bytes that are not a valid sample, sent by xhmap_raw_publisher to an IMU
listener: they are dropped and counted, never raised, and the next valid
sample is taken; samples above max_sample_bytes are counted as oversized."""
import time
import unittest

import support
from xhmap_listener import Listener
from xhmap_testing.domains import random_domain


class HostileInputTest(support.LocalDdsTestCase):
    PATHS = {"publisher": "XHMAP_RAW_PUBLISHER", "profiles": "XHMAP_QOS_PROFILES_FILE"}

    def send(self, domain, case, count):
        peer = support.start([self.publisher, "--domain", domain, "--type", "imu", "--case",
                                case, "--count", count, "--rate", 20, "--profile", "default",
                                "--linger", 0.5])
        self.addCleanup(peer.stop)
        self.assertEqual(peer.wait(30), 0, peer.describe())

    def wait_dropped(self, listener, expected, timeout_s=10.0):
        deadline = time.monotonic() + timeout_s
        while listener.dropped() != expected and time.monotonic() < deadline:
            listener.take(timeout_s=0.1)
        return listener.dropped()

    def test_truncated_samples_are_counted_and_the_next_one_taken(self):
        domain = random_domain()
        with Listener("imu", domain_id=domain, profiles_file=self.profiles) as imu:
            self.send(domain, "truncated", 3)
            self.assertEqual(self.wait_dropped(imu, (3, 0)), (3, 0))
            self.send(domain, "good", 1)
            sample = imu.take(timeout_s=10.0)
            self.assertIsNotNone(sample)
            self.assertEqual(sample.header.frame_id, "imu")
            self.assertEqual(imu.dropped(), (3, 0))

    def test_samples_above_the_limit_are_oversized(self):
        domain = random_domain()
        # An IMU sample is over 300 bytes on the wire (its covariances alone 216).
        with Listener("imu", domain_id=domain, profiles_file=self.profiles,
                      max_sample_bytes=64) as imu:
            self.send(domain, "good", 2)
            self.assertEqual(self.wait_dropped(imu, (0, 2)), (0, 2))
            self.assertIsNone(imu.take(timeout_s=0.2))

    def test_the_limit_is_checked(self):
        with self.assertRaises(ValueError):
            Listener("imu", max_sample_bytes=-1)


if __name__ == "__main__":
    unittest.main()
