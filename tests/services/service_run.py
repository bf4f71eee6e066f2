"""What every scenario of run_services.py runs on: the services of the
build folder on one random domain, the checks it prints, and at the end a
clean stop of every process with no Fast DDS shared-memory file left."""
import os
import re
import signal
import threading
import time

from xhmap_testing import probe, shm
from xhmap_testing.domains import random_domain
from xhmap_testing.process import Process
from xhmap_testing.services import PROGRAMS, Services, dds_env

# The obstacle service's tilt on its diagnostics.
LIVE_TILT = r"DIAG name=xhmap_obstacles .*tilt=live"
STALE_TILT = r"DIAG name=xhmap_obstacles level=1 tilt=stale"
# Fast DDS's default participant lease [s]: a SIGKILLed participant is
# dropped by its peers when it runs out.
LEASE_DURATION_S = 20.0
SERVICE_STOP_TIMEOUT_S = 10.0


class ServiceProcess(Process):
    """A Process that notes the shared-memory files it held when stopped."""

    def __init__(self, *args, **kwargs):
        self.shm = set()
        Process.__init__(self, *args, **kwargs)

    def stop(self, sig=signal.SIGTERM, timeout_s=SERVICE_STOP_TIMEOUT_S):
        if self.running():
            self.shm = shm.files_of(self.pid)
        return Process.stop(self, sig, timeout_s)


class Run(Services):
    def __init__(self, args):
        domain = args.domain or random_domain()
        Services.__init__(self, args.bin, args.config, domain,
                          dds_env(args.profiles, args.cyclone_config), ServiceProcess)
        self.args = args
        self.failed = False
        # Shared-memory files a SIGKILLed service held: it cannot remove
        # them, so the clean-stop check accounts for them (see finish).
        self.killed_shm = set()
        self.shm_before = shm.files()
        # Files this run's processes have held, sampled while they run.
        self.seen_shm = set()
        self._sampling = threading.Event()
        self._sampler = threading.Thread(target=self._sample_shm, daemon=True)
        self._sampler.start()
        print("run_services: scenario %s on domain %d" % (args.scenario, self.domain), flush=True)

    def _sample_shm(self):
        while not self._sampling.is_set():
            for p in list(self.procs):
                if p.running():
                    self.seen_shm |= shm.files_of(p.pid)
            time.sleep(0.2)

    def check(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what, flush=True)
        if not ok:
            self.failed = True
        return ok

    def wait_for(self, proc, pattern, timeout_s, start=0):
        """First line of 'proc' from index 'start' on matching 'pattern', or None."""
        return proc.wait_for(pattern, timeout_s, start)

    def wait_good_grids(self, probe_proc, count, timeout_s, start=0):
        """True once 'count' grids in a row from line 'start' on mark every
        obstacle occupied and every floor point free."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            good = [g.good for g in probe.grids(probe_proc.lines(start))]
            if len(good) >= count and all(good[-count:]):
                return True
            time.sleep(0.2)
        return False

    def note_killed(self, proc):
        """Before a SIGKILL of 'proc': what it has open or mapped, with its
        ports' mutexes, may stay behind (see finish)."""
        held = shm.files_of(proc.pid)
        self.killed_shm |= held | shm.port_mutexes(held)
        return held

    def finish(self):
        """Stops every process (services must end with status 0 on SIGTERM),
        checks what is left in /dev/shm, prints the output on failure;
        returns the exit status."""
        for p in reversed(self.procs):
            rc = p.stop()
            if p.name not in PROGRAMS or p.signal_sent == signal.SIGKILL:
                continue
            if p.forced:
                self.check(False, "%s did not stop within %.0f s of SIGTERM"
                           % (p.name, SERVICE_STOP_TIMEOUT_S))
            elif rc != 0:
                self.check(False, "%s exited with status %s on SIGTERM" % (p.name, rc))
        self._sampling.set()
        self._sampler.join(2)
        time.sleep(0.5)
        self._check_shm_left()
        if self.failed:
            for p in self.procs:
                print("--- %s: %s" % (p.name, " ".join(p.argv)))
                for line in p.lines()[-60:]:
                    print("%s| %s" % (p.name, line))
        return 1 if self.failed else 0

    def _check_shm_left(self):
        # Only files of this run count: others may run DDS on this machine.
        ours = set().union(self.seen_shm, self.killed_shm, *(p.shm for p in self.procs))
        new = shm.files() - self.shm_before
        leftovers = (new & ours) | shm.domain_port_files(new, self.domain)
        if not self.killed_shm:
            self.check(not leftovers, "no shared-memory files left after a clean stop %s"
                       % (sorted(leftovers) or ""))
            return
        # A SIGKILLed participant never releases its segment and its ports,
        # so those files may stay; every other file must go. Those no live
        # process still uses are removed here.
        others = sorted(leftovers - self.killed_shm)
        self.check(not others, "no shared-memory files left but the killed process's %s"
                   % (others or ""))
        left = leftovers & self.killed_shm
        unused = sorted(left - shm.files_in_use())
        for f in unused:
            try:
                os.remove(os.path.join(shm.SHM_DIR, f))
            except OSError:
                pass
        print("run_services: the killed process held %s; left behind %s; removed (no process "
              "uses them) %s" % (" ".join(sorted(self.killed_shm)) or "none",
                                 " ".join(sorted(left)) or "none", " ".join(unused) or "none"))


def median(values):
    v = sorted(values)
    return v[len(v) // 2] if v else float("nan")


def last_matching(lines, pattern):
    """The last of 'lines' that 'pattern' is found in, or None."""
    found = [line for line in lines if re.search(pattern, line)]
    return found[-1] if found else None


def check_grids_flow(run, grids, seconds, what):
    """Grids kept coming during the last 'seconds': at least one per second,
    stamps increasing, no gap over 2 s."""
    stamps = [g.stamp_s for g in grids]
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    run.check(len(stamps) >= seconds and all(g > 0 for g in gaps) and max(gaps or [0]) < 2.0,
              "%s: %d grids in %.0f s, stamps increasing, largest gap %.2f s"
              % (what, len(stamps), seconds, max(gaps or [0])))


def check_all_diagnostics(run, lines):
    """Every service published diagnostics in 'lines'."""
    senders = {d.name for d in probe.diags(lines)}
    run.check({"xhmap_obstacles", "xhmap_camera", "xhmap_tilt"} <= senders,
              "and diagnostics of all three services: %s" % sorted(senders))


def check_flow_past_lease(run, watch, killed_at, what):
    """Waits until the lease of a participant SIGKILLed at 'killed_at'
    (time.monotonic()) has run out and its peers have dropped it, then
    checks that 4 s of 'watch' still hold grids (check_grids_flow, 'what')
    and diagnostics of every service; returns those lines."""
    time.sleep(max(0.0, killed_at + LEASE_DURATION_S + 3 - time.monotonic()))
    mark = watch.line_count()
    time.sleep(4)
    tail = watch.lines(mark)
    check_grids_flow(run, probe.grids(tail), 4, what)
    check_all_diagnostics(run, tail)
    return tail
