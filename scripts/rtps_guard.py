#!/usr/bin/env python3
"""Watches every network interface but the loopback for DDS (RTPS) packets.

The test suite keeps all DDS traffic on this machine: the loopback and shared
memory. scripts/test.sh runs this guard around the suite so that a test or a
shipped default which would send discovery or data onto a real network fails
the run instead of going unnoticed.

  rtps_guard.py --ready FILE [--interface NAME]... [--port N]
      watch until SIGTERM or SIGINT, then print what was seen; exit 1 when
      any RTPS packet crossed a watched interface, 0 otherwise, 77 when
      packets cannot be captured (no CAP_NET_RAW). Watched: the interfaces
      named, else every interface that is up but the loopback; with
      --port only packets to that UDP port count.

FILE is written once the capture sockets are open. A packet counts when it
is UDP over IPv4 or IPv6 and its payload starts with the RTPS magic "RTPS",
whichever direction it goes.
"""

import argparse
import select
import signal
import socket
import struct
import sys

ETH_P_ALL = 0x0003
ETH_P_IP = 0x0800
ETH_P_IPV6 = 0x86DD
ETH_P_8021Q = 0x8100
IPPROTO_UDP = 17
RTPS_MAGIC = b"RTPS"
EXIT_SKIP = 77


def rtps_flow(frame):
    """(source, destination, destination port) when 'frame', an Ethernet frame,
    carries an RTPS message over UDP; None otherwise."""
    if len(frame) < 14:
        return None
    ethertype, offset = struct.unpack_from("!H", frame, 12)[0], 14
    if ethertype == ETH_P_8021Q and len(frame) >= 18:
        ethertype, offset = struct.unpack_from("!H", frame, 16)[0], 18
    if ethertype == ETH_P_IP:
        if len(frame) < offset + 20 or frame[offset] >> 4 != 4:
            return None
        header = (frame[offset] & 0x0F) * 4
        if frame[offset + 9] != IPPROTO_UDP or header < 20:
            return None
        source = socket.inet_ntop(socket.AF_INET, frame[offset + 12:offset + 16])
        destination = socket.inet_ntop(socket.AF_INET, frame[offset + 16:offset + 20])
        udp = offset + header
    elif ethertype == ETH_P_IPV6:
        if len(frame) < offset + 40 or frame[offset + 6] != IPPROTO_UDP:
            return None
        source = socket.inet_ntop(socket.AF_INET6, frame[offset + 8:offset + 24])
        destination = socket.inet_ntop(socket.AF_INET6, frame[offset + 24:offset + 40])
        udp = offset + 40
    else:
        return None
    if frame[udp + 8:udp + 12] != RTPS_MAGIC:
        return None
    return source, destination, struct.unpack_from("!H", frame, udp + 2)[0]


def watched_interfaces():
    """Names of the interfaces that are up, the loopback left out."""
    names = []
    for _, name in socket.if_nameindex():
        try:
            with open("/sys/class/net/%s/flags" % name) as f:
                flags = int(f.read(), 16)
        except OSError:
            continue
        if flags & 0x1 and not flags & 0x8:  # IFF_UP, not IFF_LOOPBACK
            names.append(name)
    return names


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ready", required=True)
    parser.add_argument("--interface", action="append", default=[])
    parser.add_argument("--port", type=int)
    args = parser.parse_args()
    sockets = {}
    try:
        for name in args.interface or watched_interfaces():
            s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
            s.bind((name, 0))
            sockets[s] = name
    except PermissionError as e:
        print("rtps_guard: cannot capture packets (%s); not watching" % e)
        return EXIT_SKIP
    stopping = []
    for signum in (signal.SIGTERM, signal.SIGINT):
        signal.signal(signum, lambda *_: stopping.append(True))
    with open(args.ready, "w") as f:
        f.write(" ".join(sockets.values()) + "\n")
    seen = {}
    while not stopping:
        try:
            readable, _, _ = select.select(list(sockets), [], [], 0.5)
        except InterruptedError:
            continue
        for s in readable:
            flow = rtps_flow(s.recv(65535))
            if flow is not None and args.port in (None, flow[2]):
                key = (sockets[s],) + flow
                seen[key] = seen.get(key, 0) + 1
    for s in sockets:
        s.close()
    names = ", ".join(sockets.values()) or "none"
    if not seen:
        print("rtps_guard: no RTPS packet on %s" % names)
        return 0
    for (name, source, destination, port), count in sorted(seen.items()):
        print("rtps_guard: %d RTPS packet(s) on %s: %s -> %s port %d"
              % (count, name, source, destination, port))
    return 1


if __name__ == "__main__":
    sys.exit(main())
