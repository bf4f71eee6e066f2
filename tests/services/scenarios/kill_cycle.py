"""SIGKILL of camera, tilt and obstacles in turn, each restarted a second
later (kill_cycle)."""
import signal
import time

from xhmap_testing import probe, shm

from service_run import LIVE_TILT, STALE_TILT, check_flow_past_lease, median

# The services killed in turn, and how many kills a run makes.
KILL_ORDER = ("camera", "tilt", "obstacles")
KILL_COUNT = 10
# How long a killed service stays dead before its restart [s]: as long as
# the peers' shared-memory watchdog period, so they have mostly noticed the
# death (healthy_check_timeout_ms 250 in the profiles).
DEAD_TIME_S = 1.0
# Restarted process start -> grids served again [s]: the target, reported
# as how many kills met it, and the limit each kill is checked against.
# Here, on 2 busy cores, recoveries took 0.2 to 3.3 s with Fast DDS's 3 s
# participant announcements, the slow ones waiting on the restarted
# participant learning of its peers; with the profiles' 250 ms, 0.15 to
# 0.55 s (see the RECOVERY line).
GRID_RECOVERY_TARGET_S = 1.0
GRID_RECOVERY_LIMIT_S = 5.0


def grid_stamps(lines):
    return [g.stamp_s for g in probe.grids(lines)]


def first_after(timed_lines, match, after_s=None):
    """(time, line) of the first of 'timed_lines' whose record satisfies
    'match' (and that arrived after 'after_s'), or None."""
    for t, line in timed_lines:
        if match(probe.parse_line(line)) and (after_s is None or t > after_s):
            return t, line
    return None


def is_grid(record):
    return isinstance(record, probe.Grid)


def is_live_tilt(record):
    return (isinstance(record, probe.Diag) and record.name == "xhmap_obstacles" and
            record.tilt.startswith("live"))


def wait_recovery(watch, name, mark, started_s, last_stamp, timeout_s):
    """Seconds from 'started_s' (the restarted service's start) to what shows
    it serves again, or None: the obstacle service's first grid; for the
    camera the first grid newer than 'last_stamp'; for the tilt service the
    obstacle service's diagnostics reporting live tilt again (published as
    soon as a grid is made with live tilt, not on the next 1 s report)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        lines = watch.timed(mark)
        if name == "tilt":
            grid = first_after(lines, is_live_tilt)
        elif name == "camera":
            grid = first_after(lines, lambda r: is_grid(r) and r.stamp_s > last_stamp)
        else:
            grid = first_after(lines, is_grid)
        if grid:
            return grid[0] - started_s
        time.sleep(0.02)
    return None


def kill_and_restart(run, watch, services, name, owned):
    """SIGKILLs service 'name', starts it again DEAD_TIME_S later, checks that
    it recovers in time and that the killed process's own shared-memory
    files are gone. Returns the recovery time [s] or None."""
    victim = services[name]
    held = shm.owned_files(victim.pid)
    owned.update(held)
    # Everything it had open or mapped, with its ports' mutexes: what the
    # clean-stop check at the end may find left (see Run.finish).
    run.killed_shm |= set(held)
    run.note_killed(victim)
    stamps = grid_stamps(watch.lines())
    victim.stop(signal.SIGKILL)
    run.check(victim.returncode == -signal.SIGKILL,
              "%s is SIGKILLed (status %s)" % (name, victim.returncode))
    mark = watch.line_count()
    if name == "tilt":
        run.check(run.wait_for(watch, STALE_TILT, 6, mark) is not None,
                  "after the kill diagnostics warn of stale tilt")
    time.sleep(DEAD_TIME_S)
    mark = watch.line_count()
    started = time.monotonic()
    services[name] = run.start(name)
    recovery = wait_recovery(watch, name, mark, started, max(stamps or [0.0]), 10)
    run.check(recovery is not None and recovery <= GRID_RECOVERY_LIMIT_S,
              "restarted %s: served again %s s after its start (target %.1f s, limit %.1f s)"
              % (name, "%.3f" % recovery if recovery is not None else "never",
                 GRID_RECOVERY_TARGET_S, GRID_RECOVERY_LIMIT_S))
    run.check(run.wait_good_grids(watch, 3, 10, mark),
              "then 3 grids in a row mark the obstacles and the floor")
    # The restart removed, before creating its participant, what the killed
    # process owned (unless its peers did first); files a live process owns
    # again (a shared port) stay.
    live = {}
    for p in run.procs:
        if p.running():
            live.update(shm.owned_files(p.pid))
    left = [f for f in shm.still_there(held) if live.get(f) != held[f]]
    said = run.wait_for(services[name], r"^removed stale Fast DDS shared-memory files", 1)
    run.check(held and not left, "the killed %s's %d own files are gone %s(restart: %s)"
              % (name, len(held), left or "", said.split(": ", 1)[1] if said else "nothing"))
    return recovery


def recovery_summary(recoveries):
    """'kills=N median=M worst=W s' over (service, recovery [s] or None)
    pairs, then the same per service."""
    def stats(values):
        got = sorted(v for v in values if v is not None)
        return "kills=%d median=%.3f worst=%s s" % (
            len(values), median(got), "%.3f" % got[-1] if len(got) == len(values) else "never")
    parts = [stats([r for _, r in recoveries])]
    for name in KILL_ORDER:
        mine = [r for n, r in recoveries if n == name]
        if mine:
            parts.append("%s %s (%s)" % (name, stats(mine),
                                          " ".join("%.3f" % r if r is not None else "-"
                                                   for r in mine)))
    return "; ".join(parts)


def scenario_kill_cycle(run):
    """KILL_COUNT SIGKILLs, cycling through camera, tilt and obstacles, each
    service restarted DEAD_TIME_S later: grids resume in time (tilt: grids
    with live tilt again), recovery times are printed against the target
    (RECOVERY line), the killed participants' leases run out without a
    reader going silent, a probe that joins late gets the last grid, and
    after a clean stop no shared-memory file of any killed process is left."""
    services = {name: run.start(name) for name in ("tilt", "obstacles", "camera")}
    watch = run.probe(170)
    run.check(run.wait_good_grids(watch, 5, 30), "grids arrive and mark the obstacles and the "
              "floor")
    run.check(run.wait_for(watch, LIVE_TILT, 10) is not None, "diagnostics report live tilt")
    owned = {}
    recoveries = []
    killed_at = time.monotonic()
    for k in range(KILL_COUNT):
        name = KILL_ORDER[k % len(KILL_ORDER)]
        recovery = kill_and_restart(run, watch, services, name, owned)
        killed_at = time.monotonic()
        recoveries.append((name, recovery))
        time.sleep(1.0)
    met = sum(1 for _, r in recoveries if r is not None and r <= GRID_RECOVERY_TARGET_S)
    print("RECOVERY %s; %d of %d within the %.1f s target" % (
        recovery_summary(recoveries), met, len(recoveries), GRID_RECOVERY_TARGET_S), flush=True)

    # Past the last killed participant's lease every reader still receives.
    check_flow_past_lease(run, watch, killed_at, "past the killed participants' leases, grids")

    # Transient local: with the camera stopped, a probe that joins gets the
    # last grid the restarted obstacle service published.
    services["camera"].stop()
    time.sleep(1.5)
    stamps = grid_stamps(watch.lines())
    late = run.probe(10, ["--max-grids", "1"])
    line = run.wait_for(late, r"^GRID", 10)
    grid = probe.parse_line(line) if line else None
    run.check(grid is not None and bool(stamps) and grid.stamp_s == stamps[-1] and grid.good,
              "a probe that joins afterwards receives the last grid (stamp %s): %s"
              % (stamps[-1] if stamps else "?", line))

    # A clean stop of everything: nothing the killed processes held remains.
    # The probes stop first. A port stays counted as used by every writer
    # that was SIGKILLed with it open, so Fast DDS leaves it when its last
    # live user closes it; a service removes such ports as it stops, once
    # no one else has them open, and a probe does not.
    for p in sorted(reversed(run.procs), key=lambda p: p.name != "probe"):
        p.stop()
    time.sleep(0.5)
    left = shm.still_there(owned)
    run.check(bool(owned) and not left,
              "after the restarts and a clean stop no file of the %d killed processes remains "
              "(%d files, left: %s)" % (KILL_COUNT, len(owned), " ".join(left) or "none"))
