"""What goes over the loopback interface to one DDS domain's UDP ports,
captured with a raw AF_PACKET socket on 'lo' (root or CAP_NET_RAW), for
tests that must see what a listener on the wire would.

    with LoopbackCapture(domain, [b"secret"]) as capture:
        ...  # run DDS processes on 'domain'
    capture.counts[b"secret"], capture.packets, capture.payload_bytes

Only UDP datagrams to the domain's port range (shm.PORT_BASE + DOMAIN_GAIN
* domain, DOMAIN_GAIN ports) count, so other tests' traffic on the machine
does not. LoopbackCapture raises CaptureUnavailable when the socket cannot
be opened.
"""
import socket
import struct
import threading

from . import shm

ETH_P_ALL = 0x0003
ETH_HEADER = 14  # what the loopback device's frames start with
IPPROTO_UDP = 17
# Asked of the kernel for the socket's buffer: a 1.2 MB disparity arrives
# as one burst of datagrams [bytes].
RECEIVE_BUFFER = 32 * 1024 * 1024
SO_RCVBUFFORCE = 33


class CaptureUnavailable(Exception):
    """No raw socket on the loopback here; the message says why."""


class LoopbackCapture:
    def __init__(self, domain, patterns):
        self.low = shm.PORT_BASE + shm.DOMAIN_GAIN * domain
        self.high = self.low + shm.DOMAIN_GAIN - 1
        self.patterns = list(patterns)
        self.counts = {p: 0 for p in self.patterns}
        self.packets = 0
        self.payload_bytes = 0
        self._stop = threading.Event()
        try:
            self._sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
            self._sock.bind(("lo", 0))
        except (OSError, AttributeError) as e:
            raise CaptureUnavailable("no raw AF_PACKET socket on lo: %s" % e)
        try:
            self._sock.setsockopt(socket.SOL_SOCKET, SO_RCVBUFFORCE, RECEIVE_BUFFER)
        except OSError:
            self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER)
        self._sock.settimeout(0.2)
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def stop(self):
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(2)
        self._sock.close()

    def _run(self):
        while not self._stop.is_set():
            try:
                frame = self._sock.recv(65536 + ETH_HEADER)
            except socket.timeout:
                continue
            except OSError:
                return
            self._take(frame)

    def _take(self, frame):
        ip = frame[ETH_HEADER:]
        if len(ip) < 20 or ip[0] >> 4 != 4 or ip[9] != IPPROTO_UDP:
            return
        udp = ip[(ip[0] & 0x0F) * 4:]
        if len(udp) < 8:
            return
        port = struct.unpack("!H", udp[2:4])[0]
        if not self.low <= port <= self.high:
            return
        payload = udp[8:]
        self.packets += 1
        self.payload_bytes += len(payload)
        for p in self.patterns:
            if p in payload:
                self.counts[p] += 1
