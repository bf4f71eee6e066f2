"""What the listener tests share: paths from the environment ctest sets,
random domains, and publisher processes whose output is kept for failure
messages. Every DDS participant stays on this machine: ROS_LOCALHOST_ONLY=1
and the localhost profile of qos_profiles/xhmap_profiles.xml."""
import os
import random
import signal
import subprocess
import sys
import threading
import time


def required_path(variable):
    """The file or folder named by environment variable 'variable' (set by
    ctest); the test fails with a message when it is missing."""
    value = os.environ.get(variable)
    if not value:
        raise AssertionError("%s is not set (run the tests through ctest)" % variable)
    if not os.path.exists(value):
        raise AssertionError("%s=%s does not exist (build it first)" % (variable, value))
    return value


def random_domain():
    return random.SystemRandom().randint(1, 200)


def keep_dds_local():
    """Makes listeners of this process use the localhost profile."""
    os.environ["ROS_LOCALHOST_ONLY"] = "1"


def publisher_env():
    env = dict(os.environ)
    env["ROS_LOCALHOST_ONLY"] = "1"
    env["FASTRTPS_DEFAULT_PROFILES_FILE"] = required_path("XHMAP_QOS_PROFILES_FILE")
    return env


class Process:
    """A child process with its output lines collected on a thread."""

    def __init__(self, argv, env=None):
        self.argv = [str(a) for a in argv]
        self.lines = []
        self._lock = threading.Lock()
        self.p = subprocess.Popen(self.argv, env=env or publisher_env(), stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, start_new_session=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.p.stdout:
            with self._lock:
                self.lines.append(line.rstrip("\n"))

    def output(self):
        with self._lock:
            return list(self.lines)

    def wait_for_line(self, prefix, timeout_s):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if any(line.startswith(prefix) for line in self.output()):
                return True
            if self.p.poll() is not None:
                break
            time.sleep(0.05)
        return any(line.startswith(prefix) for line in self.output())

    def wait(self, timeout_s):
        try:
            return self.p.wait(timeout_s)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, timeout_s=10):
        """SIGTERM, then SIGKILL after timeout_s; returns the exit status."""
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGTERM)
            if self.wait(timeout_s) is None:
                self.p.kill()
                self.p.wait()
        self._reader.join(2)
        if not self._reader.is_alive():
            self.p.stdout.close()
        return self.p.returncode

    def describe(self):
        return "%s\n%s" % (" ".join(self.argv), "\n".join("| " + l for l in self.output()[-40:]))


def run_cli(args, env=None, timeout_s=60):
    """Runs python3 -m xhmap_listener ARGS; returns the CompletedProcess."""
    return subprocess.run([sys.executable, "-B", "-m", "xhmap_listener"] + [str(a) for a in args],
                          env=env or dict(os.environ), capture_output=True, text=True,
                          timeout=timeout_s)
