"""xhmap_testing.outcome: the verdict and exit status of each way a case ends."""
import contextlib
import io
import os
import sys
import unittest

from xhmap_testing.outcome import SKIP_STATUS, Failure, Skip, check, check_refused, run_case


def run(case, on_failure=None):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = run_case("name", case, on_failure)
    return status, out.getvalue()


class OutcomeTest(unittest.TestCase):
    def test_pass(self):
        self.assertEqual(run(lambda: None), (0, "PASS name\n"))

    def raise_(self, error):
        def case():
            raise error
        return case

    def test_failure_prints_why_and_the_extra_text(self):
        self.assertEqual(run(self.raise_(Failure("no grids"))), (1, "FAIL: no grids\n"))
        self.assertEqual(run(self.raise_(Failure("no grids")), lambda: "output"),
                         (1, "FAIL: no grids\noutput\n"))
        self.assertEqual(run(self.raise_(Failure("no grids")), lambda: None),
                         (1, "FAIL: no grids\n"))

    def test_skip(self):
        self.assertEqual(SKIP_STATUS, 77)
        self.assertEqual(run(self.raise_(Skip("no ip"))), (77, "SKIP: no ip\n"))

    def test_other_errors_are_not_verdicts(self):
        with self.assertRaises(ValueError):
            run(self.raise_(ValueError("bug")))

    def test_check_prints_and_raises_only_when_false(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            check(True, "held")
            with self.assertRaises(Failure):
                check(False, "broke")
        self.assertEqual(out.getvalue(), "PASS held\nFAIL broke\n")

    def refused(self, program, named):
        """check_refused on one case of 'program' (Python source that gets
        the case's argument): returns whether it held."""
        out = io.StringIO()
        try:
            with contextlib.redirect_stdout(out):
                check_refused([sys.executable, "-c", program], [(["--bad"], named)],
                              dict(os.environ), "refused")
            return True
        except Failure:
            return False

    def test_check_refused_needs_exit_2_and_the_name(self):
        says = "import sys\nprint('bad option', sys.argv[1])\nsys.exit(%d)\n"
        self.assertTrue(self.refused(says % 2, "--bad"))
        self.assertFalse(self.refused(says % 1, "--bad"))
        self.assertFalse(self.refused(says % 2, "--other"))


if __name__ == "__main__":
    unittest.main()
