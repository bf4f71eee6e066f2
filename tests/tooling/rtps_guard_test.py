#!/usr/bin/env python3
"""Tests of scripts/rtps_guard.py: the frame parser on built frames, and the
guard itself watching the loopback while this test sends to 127.0.0.1."""

import os
import socket
import struct
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GUARD = os.path.join(ROOT, "scripts", "rtps_guard.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))

import rtps_guard  # noqa: E402


def ethernet(ethertype, payload, vlan=False):
    head = b"\x00" * 12
    if vlan:
        head += struct.pack("!HH", 0x8100, 7)
    return head + struct.pack("!H", ethertype) + payload


def ipv4_udp(payload, port=7400, protocol=17, ihl=5):
    udp = struct.pack("!HHHH", 40000, port, 8 + len(payload), 0) + payload
    options = b"\x00" * (ihl * 4 - 20)
    header = struct.pack("!BBHHHBBH4s4s", 0x40 | ihl, 0, ihl * 4 + len(udp), 0, 0, 64,
                         protocol, 0, socket.inet_aton("10.0.0.1"),
                         socket.inet_aton("239.255.0.1"))
    return header + options + udp


def ipv6_udp(payload, port=7410):
    udp = struct.pack("!HHHH", 40000, port, 8 + len(payload), 0) + payload
    header = struct.pack("!IHBB16s16s", 6 << 28, len(udp), 17, 64,
                         socket.inet_pton(socket.AF_INET6, "fe80::1"),
                         socket.inet_pton(socket.AF_INET6, "ff02::1"))
    return header + udp


RTPS = b"RTPS\x02\x03\x01\x0f" + b"\x00" * 12


class ParserTest(unittest.TestCase):
    def test_rtps_over_ipv4(self):
        self.assertEqual(rtps_guard.rtps_flow(ethernet(0x0800, ipv4_udp(RTPS))),
                         ("10.0.0.1", "239.255.0.1", 7400))

    def test_ip_options_and_vlan_tags_are_skipped(self):
        frame = ethernet(0x0800, ipv4_udp(RTPS, ihl=6), vlan=True)
        self.assertEqual(rtps_guard.rtps_flow(frame), ("10.0.0.1", "239.255.0.1", 7400))

    def test_rtps_over_ipv6(self):
        self.assertEqual(rtps_guard.rtps_flow(ethernet(0x86DD, ipv6_udp(RTPS))),
                         ("fe80::1", "ff02::1", 7410))

    def test_other_traffic_is_not_counted(self):
        for frame in (ethernet(0x0800, ipv4_udp(b"RTPX" + RTPS[4:])),
                      ethernet(0x0800, ipv4_udp(b"RTP")),
                      ethernet(0x0800, ipv4_udp(RTPS, protocol=6)),
                      ethernet(0x0806, ipv4_udp(RTPS)),
                      ethernet(0x0800, b"\x45"),
                      b"\x00" * 13):
            self.assertIsNone(rtps_guard.rtps_flow(frame), frame)


class GuardTest(unittest.TestCase):
    """Watches 'lo' explicitly (by default the guard leaves it out), counting
    only the port of a socket this test owns: other tests' DDS traffic runs
    on the loopback at the same time."""

    def run_guard(self, payload):
        with tempfile.TemporaryDirectory() as folder, \
                socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sink:
            sink.bind(("127.0.0.1", 0))
            port = sink.getsockname()[1]
            ready = os.path.join(folder, "ready")
            guard = subprocess.Popen([sys.executable, GUARD, "--ready", ready, "--interface", "lo",
                                      "--port", str(port)], stdout=subprocess.PIPE, text=True)
            try:
                deadline = time.monotonic() + 10
                while not os.path.exists(ready) and guard.poll() is None:
                    if time.monotonic() > deadline:
                        self.fail("the guard never got ready")
                    time.sleep(0.05)
                if guard.poll() == rtps_guard.EXIT_SKIP:
                    self.skipTest(guard.stdout.read().strip())
                with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
                    s.sendto(payload, ("127.0.0.1", port))
                time.sleep(0.5)
                guard.terminate()
                out, _ = guard.communicate(timeout=10)
            finally:
                if guard.poll() is None:
                    guard.kill()
                    guard.wait()
        return guard.returncode, out.replace(" port %d" % port, " port P")

    def test_an_rtps_packet_fails_the_guard(self):
        status, out = self.run_guard(RTPS)
        self.assertEqual(status, 1, out)
        self.assertIn("on lo: 127.0.0.1 -> 127.0.0.1 port P", out)

    def test_other_udp_passes(self):
        status, out = self.run_guard(b"RTPX" + RTPS[4:])
        self.assertEqual(status, 0, out)
        self.assertIn("no RTPS packet on lo", out)


if __name__ == "__main__":
    unittest.main()
