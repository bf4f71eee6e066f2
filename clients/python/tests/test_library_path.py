"""Finding and trusting libxhmap_listener.so: a bad XHMAP_LISTENER_LIB, a
file that is not the library, a package without a library beside it, and
the checks the library itself makes on its arguments."""
import ctypes
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import support
import xhmap_listener
from xhmap_listener import (ENV_LIBRARY, LibraryError, LibraryNotFoundError, Listener,
                            ListenerError, find_library, load_library)
from xhmap_listener import _native
from xhmap_testing.domains import random_domain


class EnvironmentVariable:
    """Sets (or with None removes) an environment variable for a block."""

    def __init__(self, name, value):
        self.name, self.value = name, value

    def __enter__(self):
        self.saved = os.environ.get(self.name)
        if self.value is None:
            os.environ.pop(self.name, None)
        else:
            os.environ[self.name] = self.value

    def __exit__(self, *exc):
        if self.saved is None:
            os.environ.pop(self.name, None)
        else:
            os.environ[self.name] = self.saved


def loaded_library_path(fragment):
    """Path of a shared library of this process whose name has 'fragment'."""
    with open("/proc/self/maps") as maps:
        for line in maps:
            path = line.split()[-1]
            if fragment in os.path.basename(path) and os.path.isfile(path):
                return path
    return None


class LibraryPathTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        support.keep_dds_local()

    def test_missing_file_in_the_variable_is_a_clear_error(self):
        bad = "/nonexistent/folder/libxhmap_listener.so"
        with EnvironmentVariable(ENV_LIBRARY, bad):
            with self.assertRaises(LibraryNotFoundError) as caught:
                find_library()
            message = str(caught.exception)
            self.assertIn("XHMAP_LISTENER_LIB=" + bad, message)
            self.assertIn("no such file", message)
            # The same error from the constructor, not a ctypes traceback.
            with self.assertRaisesRegex(LibraryNotFoundError, "XHMAP_LISTENER_LIB"):
                Listener("grid", domain_id=1)

    def test_a_file_that_is_no_library_is_refused(self):
        with tempfile.NamedTemporaryFile(suffix=".so") as f:
            f.write(b"not an ELF file\n")
            f.flush()
            with EnvironmentVariable(ENV_LIBRARY, f.name):
                with self.assertRaisesRegex(LibraryError, "cannot load " + f.name):
                    load_library()

    def test_another_shared_library_is_refused(self):
        libm = loaded_library_path("libm.so")
        if libm is None:
            self.skipTest("no libm.so mapped in this process")
        with self.assertRaisesRegex(LibraryError, "is not libxhmap_listener"):
            load_library(libm)

    def test_the_build_tree_library_is_found_beside_the_package(self):
        with EnvironmentVariable(ENV_LIBRARY, None):
            path = find_library()
        package = Path(xhmap_listener.__file__).resolve().parent
        self.assertEqual(path, package.parent / "libxhmap_listener.so")
        native = load_library(path)  # checks the API version and every struct size
        self.assertEqual(native.lib.xhmap_listener_api_version(), _native.API_VERSION)
        self.assertEqual(native.lib.xhmap_listener_struct_size(b"no_such_struct"), 0)

    def test_a_package_without_library_says_where_it_looked(self):
        package = Path(xhmap_listener.__file__).resolve().parent
        with tempfile.TemporaryDirectory() as folder:
            copy = Path(folder) / "xhmap_listener"
            shutil.copytree(package, copy, ignore=shutil.ignore_patterns("*.so", "__pycache__"))
            env = dict(os.environ, PYTHONPATH=folder)
            env.pop(ENV_LIBRARY, None)
            result = subprocess.run(
                [sys.executable, "-B", "-c",
                 "import xhmap_listener\nxhmap_listener.Listener('grid', domain_id=1)"],
                env=env, capture_output=True, text=True, timeout=60)
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("LibraryNotFoundError: libxhmap_listener.so not found", result.stderr)
            self.assertIn(str(copy / "libxhmap_listener.so"), result.stderr)
            self.assertIn("XHMAP_LISTENER_LIB", result.stderr)

    def test_cli_reports_a_bad_library_with_status_4(self):
        env = dict(os.environ, XHMAP_LISTENER_LIB="/nonexistent/libxhmap_listener.so")
        result = support.run_cli(["grid", "--count", "1", "--domain", "1"], env=env)
        self.assertEqual(result.returncode, 4, result.stderr)
        self.assertIn("xhmap_listener: XHMAP_LISTENER_LIB=/nonexistent/libxhmap_listener.so: "
                      "no such file", result.stderr)
        self.assertNotIn("Traceback", result.stderr)


class NativeArgumentTest(unittest.TestCase):
    """What the C API refuses, seen through the binding."""

    @classmethod
    def setUpClass(cls):
        support.keep_dds_local()
        cls.native = load_library()

    def test_unknown_kind_and_domain_are_refused_with_a_message(self):
        with self.assertRaisesRegex(ListenerError, "unknown listener kind 9"):
            self.native.create(9, 1, "", "", "")
        with self.assertRaisesRegex(ListenerError, "domain id 233 out of range"):
            self.native.create(_native.GRID, 233, "", "", "")

    def test_an_unknown_transport_profile_is_named(self):
        with EnvironmentVariable("ROS_LOCALHOST_ONLY", None):
            with self.assertRaisesRegex(ListenerError, "no participant profile 'no_such'"):
                Listener("grid", domain_id=1, transport="no_such")

    def test_cli_without_a_publisher_times_out_with_status_3(self):
        result = support.run_cli(["tracks", "--count", "1", "--domain",
                                  str(random_domain()), "--timeout", "1"])
        self.assertEqual(result.returncode, 3, result.stderr)
        self.assertEqual(result.stdout, "")
        self.assertIn("xhmap_listener: 0 of 1 messages on tracks within 1 s", result.stderr)

    def test_a_take_of_the_wrong_kind_is_refused(self):
        with Listener("grid", domain_id=random_domain()) as grid:
            sample = ctypes.POINTER(_native.CTracks)()
            result = self.native.lib.xhmap_listener_take_tracks(grid._handle, 0,
                                                                ctypes.byref(sample))
            self.assertEqual(result, _native.WRONG_KIND)
            self.assertFalse(sample)
            self.assertEqual(self.native.lib.xhmap_listener_take_grid(grid._handle, 0, None),
                             _native.INVALID_ARGUMENT)
            self.assertIsNone(grid.take(timeout_s=0))
        self.assertTrue(grid.closed)
        with self.assertRaisesRegex(ListenerError, "closed"):
            grid.take(timeout_s=0)


if __name__ == "__main__":
    unittest.main()
