"""xhmap_testing.probe: lines in the form service_probe.cpp prints parse to
their values, and a line that starts like a record but is not one is
refused with a message that shows it."""
import math
import os
import re
import subprocess
import unittest

from xhmap_testing import domains, probe
from xhmap_testing.probe import Cells, Diag, Disparity, Grid, ProbeFormatError, Ready, Tracks

PROBE_SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "services",
                            "service_probe.cpp")


def printf_formats():
    """The printf format strings of service_probe.cpp without their newline,
    by their first word; the one of a track item ("ID:X:Y") as "ITEM"."""
    with open(PROBE_SOURCE) as f:
        source = f.read()
    formats = {}
    for text in re.findall(r'std::printf\(\s*"((?:[^"\\]|\\.)*)"', source):
        text = text.replace("\\n", "")
        if text:
            formats["ITEM" if text.startswith(" ") else text.split(" ", 1)[0]] = text
    return formats


def c_format(fmt, *values):
    """printf's %d %u %zu %09u %s %.3f with Python's % operator."""
    return re.sub(r"%(0?\d*)(?:z)?u", r"%\1d", fmt) % values


class PrintedFormTest(unittest.TestCase):
    """Lines made from the probe's own format strings."""

    @classmethod
    def setUpClass(cls):
        cls.formats = printf_formats()

    def test_the_probe_prints_the_forms_this_parser_reads(self):
        self.assertEqual(set(self.formats),
                         {"GRID", "TRACKS", "ITEM", "DIAG", "CELLS", "DISPARITY"})

    def test_a_cells_line(self):
        line = c_format(self.formats["CELLS"], 1765432100, 5000000, 0.1, 6000, 300, 100)
        self.assertEqual(line, "CELLS stamp=1765432100.005000000 resolution=0.1000 unknown=6000 "
                               "free=300 occupied=100")
        self.assertEqual(probe.parse_line(line),
                         Cells("1765432100.005000000", 0.1, 6000, 300, 100))
        with self.assertRaises(ProbeFormatError):
            probe.parse_line(line.replace("free=300", "free=x"))

    def test_a_disparity_line(self):
        line = c_format(self.formats["DISPARITY"], 7, 123, 1228944, 640, 480, 486.0, 0.12)
        self.assertEqual(line, "DISPARITY stamp=7.000000123 bytes=1228944 size=640x480 f=486.000 "
                               "t=0.1200")
        self.assertEqual(probe.parse_line(line),
                         Disparity("7.000000123", 1228944, 640, 480, 486.0, 0.12))
        with self.assertRaises(ProbeFormatError):
            probe.parse_line(line.replace("f=486.000", "f=nan?"))

    def test_a_grid_line(self):
        line = c_format(self.formats["GRID"], 17, 1765432100, 5000000, 3, 4, 3, 3, 80, 80, 12)
        self.assertEqual(line, "GRID n=17 stamp=1765432100.005000000 occupied=3/4 free=3/3 "
                               "size=80x80 outside=12")
        grid = probe.parse_line(line)
        self.assertEqual(grid, Grid(17, 1765432100.005, 3, 4, 3, 3, 80, 80, 12))
        self.assertFalse(grid.good, "one disc of four is not occupied")
        self.assertTrue(probe.parse_line(line.replace("occupied=3/4", "occupied=4/4")).good)

    def test_a_tracks_line(self):
        line = c_format(self.formats["TRACKS"], 4)
        for item in ((3, 2.05, 0.5), (12, 3.1004, -1.5)):
            line += c_format(self.formats["ITEM"], *item)
        record = probe.parse_line(line)
        self.assertEqual(record, Tracks(4, {3: (2.05, 0.5), 12: (3.1, -1.5)}))
        self.assertEqual(probe.parse_line(c_format(self.formats["TRACKS"], 5)), Tracks(5, {}))

    def test_a_diag_line(self):
        line = c_format(self.formats["DIAG"], "xhmap_obstacles", 1,
                        "stale:_using_calibrated_tilt", "3", "9.8",
                        " tilt=stale:_using_calibrated_tilt bad_samples=3 roll_deg=0.0 "
                        "bad_samples.malformed=2 rate_hz=9.8 empty=")
        diag = probe.parse_line(line)
        self.assertIsInstance(diag, Diag)
        self.assertEqual((diag.name, diag.level, diag.tilt, diag.bad, diag.rate),
                         ("xhmap_obstacles", 1, "stale:_using_calibrated_tilt", "3", "9.8"))
        self.assertEqual(diag.values["bad_samples.malformed"], "2")
        self.assertEqual(diag.values["empty"], "")
        self.assertEqual(diag.bad_count, 3)
        self.assertEqual(diag.number("rate_hz"), 9.8)
        self.assertTrue(math.isnan(diag.number("missing")))
        self.assertTrue(math.isnan(diag.number("tilt")))
        bare = probe.parse_line(c_format(self.formats["DIAG"], "xhmap_camera", 0, "-", "-", "-",
                                         ""))
        self.assertEqual((bare.values, bare.bad_count), ({}, None))


class ParseTest(unittest.TestCase):
    def test_other_lines_are_not_records(self):
        for line in ("", "[RTPS_TRANSPORT_SHM Error] port 7411 busy",
                     "xhmap_service_probe: bad option --x 1", "GRIDS n=1", "grid n=1"):
            self.assertIsNone(probe.parse_line(line), line)

    def test_a_malformed_record_is_refused_with_the_line_and_the_form(self):
        cases = {
            "GRID n=3 stamp=1.5 occupied=4/4 free=3/3 size=80x80 outside=0": "GRID n=K stamp=",
            "GRID n=3 stamp=12.000000001 occupied=4/4 free=3/3 size=80x80": "outside=E",
            "TRACKS n=2 1:2.0": "ID:X:Y",
            "TRACKS n=2 1:two:0.5": "track '1:two:0.5'",
            "DIAG name=xhmap_tilt level=0 tilt=- bad=- rate=5": "|[ KEY=VALUE]",
            "DIAG name=xhmap_tilt level=warn tilt=- bad=- rate=5 |": "level=L",
            "READY": "READY WHAT",
        }
        for line, hint in cases.items():
            with self.assertRaises(ProbeFormatError, msg=line) as caught:
                probe.parse_line(line)
            message = str(caught.exception)
            self.assertIn(repr(line), message)
            self.assertIn(hint, message)
            self.assertRegex(message, r"^not a probe (GRID|TRACKS|DIAG|READY) line")

    def test_records_of_a_log(self):
        log = ["READY probe", "GRID n=1 stamp=10.000000000 occupied=4/4 free=3/3 size=80x80 "
               "outside=0", "noise", "TRACKS n=1 1:2.000:0.500",
               "DIAG name=xhmap_tilt level=0 tilt=- bad=- rate=50 | rate_hz=50",
               "DIAG name=xhmap_obstacles level=0 tilt=live bad=0 rate=10 | tilt=live"]
        self.assertEqual(len(probe.records(log)), 5)
        self.assertEqual([g.n for g in probe.grids(log)], [1])
        self.assertEqual(len(probe.tracks(log)), 1)
        self.assertEqual([d.name for d in probe.diags(log, "xhmap_obstacles")],
                         ["xhmap_obstacles"])
        self.assertEqual(probe.records(log, Ready), [Ready("probe")])

    def test_expectation_args(self):
        self.assertEqual(probe.expectation_args([(2.2, 0.5, 0.45)], [(1.8, 0.0)]),
                         ["--occupied", "2.2,0.5,0.45", "--free", "1.8,0"])


@unittest.skipUnless(os.environ.get("XHMAP_SERVICE_PROBE"), "XHMAP_SERVICE_PROBE is not set")
class RealProbeTest(unittest.TestCase):
    def test_the_probe_output_parses(self):
        with domains.claim_domain() as claim:
            env = dict(os.environ, ROS_LOCALHOST_ONLY="1")
            out = subprocess.run([os.environ["XHMAP_SERVICE_PROBE"], "--domain",
                                  str(claim.domain), "--duration", "0.5"],
                                 capture_output=True, text=True, timeout=30, env=env)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertEqual(probe.records(out.stdout.splitlines()), [Ready("probe")])


if __name__ == "__main__":
    unittest.main()
