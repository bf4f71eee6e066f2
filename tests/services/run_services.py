#!/usr/bin/env python3
"""Multi-process tests of the xhmap services.

Starts xhmap-camera, xhmap-tilt and xhmap-obstacles as separate processes on
a random DDS domain (localhost-only transport), watches them with
xhmap_service_probe and checks one scenario:

  frames      a reader joining late gets the camera's static transforms on
              rt/tf_static (configured frame ids, the scene's mounting) and
              the Imu carries the configured frame id
  grid        the grid marks each obstacle occupied and the floor free; a
              track sits at each obstacle and keeps its id
  tilt        stop the tilt service: grids go on and diagnostics report stale
              tilt; restart it: diagnostics report live tilt again
  tilt_kill   the same with SIGKILL, then past the killed participant's lease:
              grids and diagnostics keep flowing; only the killed process's
              shared-memory files may remain, and they are removed
  tilt_kill_rolled
              tilt_kill with the camera rolled 4 degrees: the IMU's roll stops
              with the tilt, the floor's roll keeps the floor off the grid
  restart     restart the obstacle service, stop the camera, and a probe that
              joins afterwards still receives the last grid (transient local)
  cyclone     a Cyclone DDS reader receives the live grid
  cyclone_rate
              a Cyclone DDS writer sends 640x480 32FC1 disparity at 30 Hz over
              UDP: at least 95 % of the frames become grids (DELIVERY line)
  hostile     malformed disparity samples are counted on diagnostics and
              good frames keep being served
  hostile_bytes
              malformed disparity and IMU bytes of every kind are counted
              under their own keys, within the service's memory limits
  kill_cycle  SIGKILL camera, tilt and obstacles in turn, 10 kills, each restarted
              1 s later: grids resume (tilt: grids with live tilt again),
              recovery times are printed against the 1 s target (RECOVERY
              line), past the leases grids keep flowing, a late probe gets
              the last grid, and no shared-memory file a killed process
              owned remains
  paper       the services on config/paper/*.yaml (scripts/run.sh --paper)
              publish rt/obstacles/disc_map: the grid viewer writes it as
              disc_map.png
  calibrate   xhmap-obstacles --calibrate on an empty floor writes a floor band
              that matches the exact line of the scene, with the tilt recorded
              as level without a tilt stream and as measured with one

usage: PYTHONPATH=tests/support run_services.py --bin BUILD_DIR --config DIR
           --profiles FILE --scenario NAME
The scenarios are in scenarios/, what they run on in service_run.py. Every
process started is stopped at the end, also on failure, SIGTERM or Ctrl-C.
Prints the processes' output on failure. Exit 0 pass, 1 fail.
"""
import sys

from xhmap_testing.arguments import services_parser
from xhmap_testing.process import exit_on_signals

from scenarios import basic, calibrate, frames, hostile, kill_cycle, paper, tilt_kill
from service_run import Run

SCENARIOS = {
    "frames": frames.scenario_frames,
    "grid": basic.scenario_grid,
    "tilt": basic.scenario_tilt,
    "tilt_kill": lambda run: tilt_kill.scenario_tilt_kill(run, rolled=False),
    "tilt_kill_rolled": lambda run: tilt_kill.scenario_tilt_kill(run, rolled=True),
    "restart": basic.scenario_restart,
    "cyclone": basic.scenario_cyclone,
    "cyclone_rate": basic.scenario_cyclone_rate,
    "hostile": hostile.scenario_hostile,
    "hostile_bytes": hostile.scenario_hostile_bytes,
    "kill_cycle": kill_cycle.scenario_kill_cycle,
    "calibrate": calibrate.scenario_calibrate,
    "paper": paper.scenario_paper,
}


def main():
    parser = services_parser(__doc__)
    parser.add_argument("--cyclone-config", help="Cyclone DDS XML for the cyclone scenario")
    parser.add_argument("--scenario", required=True, choices=sorted(SCENARIOS))
    parser.add_argument("--domain", type=int)
    parser.add_argument("--sanitized", action="store_true",
                        help="the services are built with AddressSanitizer: resident memory "
                        "says nothing (freed memory is held in quarantine) and they run "
                        "several times slower")
    args = parser.parse_args()
    exit_on_signals()
    run = Run(args)
    try:
        SCENARIOS[args.scenario](run)
    finally:
        status = run.finish()
    print("run_services: %s" % ("FAIL" if status else "PASS"))
    return status


if __name__ == "__main__":
    sys.exit(main())
