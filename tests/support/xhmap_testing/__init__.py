"""Support for xhmap's Python tests (standard library only).

  process   child processes in their own group, reaped however a test ends
  domains   the random per-test DDS domain
  shm       Fast DDS's shared-memory files
  probe     parsing of xhmap_service_probe's output
  scene     ground truth of the synthetic test scenes
  services  the xhmap services and the probe of a build folder, on one domain
  outcome   how a stand-alone test program ends (pass, fail, skip)
  arguments the command lines of the stand-alone test programs

Tests find it with PYTHONPATH=tests/support (set by their ctest entries).
"""
