"""Tests of xhmap_testing.arguments."""
import contextlib
import io
import unittest

from xhmap_testing.arguments import program_parser, services_parser


class ArgumentsTest(unittest.TestCase):
    def test_help_keeps_the_docstring_lines(self):
        out = io.StringIO()
        with contextlib.redirect_stdout(out), self.assertRaises(SystemExit) as exit_:
            program_parser("first line\n  indented second line").parse_args(["--help"])
        self.assertEqual(exit_.exception.code, 0)
        self.assertIn("first line\n  indented second line", out.getvalue())

    def test_services_parser_reads_the_build_options(self):
        args = services_parser("doc").parse_args(
            ["--bin", "b", "--config", "c", "--profiles", "p.xml"])
        self.assertEqual((args.bin, args.config, args.profiles), ("b", "c", "p.xml"))

    def test_services_parser_requires_each_build_option(self):
        full = ["--bin", "b", "--config", "c", "--profiles", "p.xml"]
        for i in range(0, len(full), 2):
            with self.subTest(missing=full[i]), contextlib.redirect_stderr(io.StringIO()):
                with self.assertRaises(SystemExit) as exit_:
                    services_parser("doc").parse_args(full[:i] + full[i + 2:])
                self.assertEqual(exit_.exception.code, 2)


if __name__ == "__main__":
    unittest.main()
