"""What the listener tests share: paths from the environment ctest sets,
and publisher processes whose output is kept for failure messages (random
domains and processes come from xhmap_testing, tests/support). Every DDS
participant stays on this machine: ROS_LOCALHOST_ONLY=1 and the localhost
profile of qos_profiles/xhmap_profiles.xml."""
import os
import subprocess
import sys
import unittest

from xhmap_testing.process import Process


def required_path(variable):
    """The file or folder named by environment variable 'variable' (set by
    ctest); the test fails with a message when it is missing."""
    value = os.environ.get(variable)
    if not value:
        raise AssertionError("%s is not set (run the tests through ctest)" % variable)
    if not os.path.exists(value):
        raise AssertionError("%s=%s does not exist (build it first)" % (variable, value))
    return value


def keep_dds_local():
    """Makes listeners of this process use the localhost profile."""
    os.environ["ROS_LOCALHOST_ONLY"] = "1"


class LocalDdsTestCase(unittest.TestCase):
    """A test case whose listeners use the localhost profile. PATHS maps
    class attributes to the environment variables (set by ctest) that name
    the files they hold; each must exist."""

    PATHS = {}

    @classmethod
    def setUpClass(cls):
        keep_dds_local()
        for attribute, variable in cls.PATHS.items():
            setattr(cls, attribute, required_path(variable))


def publisher_env():
    env = dict(os.environ)
    env["ROS_LOCALHOST_ONLY"] = "1"
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = required_path("XHMAP_QOS_PROFILES_FILE")
    return env


def start(argv, env=None):
    """Starts a publisher (default: on publisher_env()) in its own process
    group, its output collected; stop() ends the group."""
    return Process(argv, env=env or publisher_env())


def run_cli(args, env=None, timeout_s=60):
    """Runs python3 -m xhmap_listener ARGS; returns the CompletedProcess."""
    return subprocess.run([sys.executable, "-B", "-m", "xhmap_listener"] + [str(a) for a in args],
                          env=env or dict(os.environ), capture_output=True, text=True,
                          timeout=timeout_s)
