"""xhmap_testing.process: output is collected, and stopping a process
leaves nothing of its group, whatever the children do and however the
test ends."""
import os
import signal
import subprocess
import sys
import textwrap
import time
import unittest

from xhmap_testing import process
from xhmap_testing.process import Process

# Prints "CHILD <pid>" and "GRANDCHILD <pid>", both ignoring SIGTERM when
# asked to, then sleeps. The grandchild is started by the child, so it is
# in the child's process group.
FAMILY = textwrap.dedent("""
    import os, signal, subprocess, sys, time
    ignore_child, ignore_grandchild = sys.argv[1] == "1", sys.argv[2] == "1"
    grandchild = "import signal, os, time\\n"
    if ignore_grandchild:
        grandchild += "signal.signal(signal.SIGTERM, signal.SIG_IGN)\\n"
    grandchild += "print('GRANDCHILD %d' % os.getpid(), flush=True)\\ntime.sleep(600)\\n"
    if ignore_child:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    subprocess.Popen([sys.executable, "-c", grandchild])
    print("CHILD %d" % os.getpid(), flush=True)
    time.sleep(600)
""")


def gone(pid):
    """True once 'pid' has ended (no process, or a zombie nobody reaped yet)."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def wait_gone(pid, timeout_s=5.0):
    deadline = time.monotonic() + timeout_s
    while not gone(pid) and time.monotonic() < deadline:
        time.sleep(0.02)
    return gone(pid)


def pid_of(proc, word, timeout_s=10.0):
    line = proc.wait_for("^%s " % word, timeout_s)
    if line is None:
        raise AssertionError("no %s line\n%s" % (word, proc.describe()))
    return int(line.split()[1])


def family(ignore_child, ignore_grandchild, stop_timeout_s=10.0):
    return Process([sys.executable, "-c", FAMILY, int(ignore_child), int(ignore_grandchild)],
                   name="family", stop_timeout_s=stop_timeout_s)


class StopTest(unittest.TestCase):
    def test_a_child_and_grandchild_that_ignore_sigterm_are_killed(self):
        proc = family(True, True)
        self.addCleanup(proc.stop)
        child, grandchild = pid_of(proc, "CHILD"), pid_of(proc, "GRANDCHILD")
        started = time.monotonic()
        status = proc.stop(timeout_s=0.5)
        self.assertTrue(proc.forced, "SIGTERM was ignored, so it had to be killed")
        self.assertEqual(status, -signal.SIGKILL)
        self.assertEqual(proc.signal_sent, signal.SIGTERM)
        self.assertTrue(wait_gone(child), "child %d still runs" % child)
        self.assertTrue(wait_gone(grandchild), "grandchild %d still runs" % grandchild)
        self.assertLess(time.monotonic() - started, 5.0)

    def test_a_grandchild_that_outlives_its_parent_is_killed(self):
        proc = family(False, True)
        self.addCleanup(proc.stop)
        grandchild = pid_of(proc, "GRANDCHILD")
        pid_of(proc, "CHILD")
        self.assertEqual(proc.stop(timeout_s=5.0), -signal.SIGTERM)
        self.assertFalse(proc.forced)
        self.assertTrue(wait_gone(grandchild), "grandchild %d still runs" % grandchild)

    def test_what_a_finished_process_left_running_is_stopped(self):
        proc = Process([sys.executable, "-c",
                        "import subprocess, sys\n"
                        "p = subprocess.Popen(['sleep', '600'])\n"
                        "print('GRANDCHILD %d' % p.pid, flush=True)\n"])
        grandchild = pid_of(proc, "GRANDCHILD")
        self.assertEqual(proc.wait(10), 0)
        self.assertFalse(gone(grandchild), "the sleep outlives its parent until stop()")
        self.assertEqual(proc.stop(), 0)
        self.assertIsNone(proc.signal_sent, "the leader had ended by itself")
        self.assertTrue(wait_gone(grandchild))

    def test_leaving_the_with_block_by_an_exception_stops_the_group(self):
        with self.assertRaises(RuntimeError):
            with family(True, True, stop_timeout_s=0.5) as proc:
                child, grandchild = pid_of(proc, "CHILD"), pid_of(proc, "GRANDCHILD")
                raise RuntimeError("a failing test")
        self.assertTrue(proc.forced)
        self.assertTrue(wait_gone(child))
        self.assertTrue(wait_gone(grandchild))


# A test script that starts FAMILY (both ignoring SIGTERM) in a 'with'
# block, prints the pids and waits to be signalled.
SCRIPT = textwrap.dedent("""
    import sys, time
    from xhmap_testing.process import Process, exit_on_signals
    exit_on_signals()
    with Process([sys.executable, "-c", sys.argv[1], "1", "1"], stop_timeout_s=0.5) as p:
        child = p.wait_for("^CHILD ", 10)
        grandchild = p.wait_for("^GRANDCHILD ", 10)
        print(child, flush=True)
        print(grandchild, flush=True)
        time.sleep(600)
""")


class SignalledScriptTest(unittest.TestCase):
    def run_script(self):
        script = subprocess.Popen([sys.executable, "-B", "-c", SCRIPT, FAMILY],
                                  stdout=subprocess.PIPE, text=True, env=os.environ)
        self.addCleanup(script.stdout.close)
        self.addCleanup(script.wait)
        self.addCleanup(script.kill)
        pids = [int(script.stdout.readline().split()[1]) for _ in range(2)]
        self.assertTrue(all(pid > 0 for pid in pids))
        return script, pids

    def test_sigterm_to_the_script_reaps_its_children(self):
        script, pids = self.run_script()
        script.send_signal(signal.SIGTERM)
        self.assertEqual(script.wait(30), 128 + signal.SIGTERM)
        for pid in pids:
            self.assertTrue(wait_gone(pid), "process %d outlived the signalled script" % pid)

    def test_a_child_is_signalled_when_its_parent_is_killed(self):
        script = subprocess.Popen(
            [sys.executable, "-B", "-c",
             "import sys, time\nfrom xhmap_testing.process import Process\n"
             "p = Process(['sleep', '600'])\nprint(p.pid, flush=True)\ntime.sleep(600)\n"],
            stdout=subprocess.PIPE, text=True)
        self.addCleanup(script.stdout.close)
        self.addCleanup(script.wait)
        self.addCleanup(script.kill)
        child = int(script.stdout.readline())
        script.kill()
        self.assertTrue(wait_gone(child), "the child of a SIGKILLed script still runs")


class OutputTest(unittest.TestCase):
    def test_lines_are_collected_in_order_with_their_times(self):
        with Process([sys.executable, "-c",
                      "import sys\nprint('one')\nprint('two', file=sys.stderr)\nprint('three')"],
                     name="talker", separate_stderr=True) as proc:
            self.assertEqual(proc.wait(10), 0)
            self.assertEqual(proc.lines(), ["one", "three"])
            self.assertEqual(proc.errors(), ["two"])
            self.assertEqual(proc.lines(1), ["three"])
            times = [t for t, _ in proc.timed()]
            self.assertEqual(times, sorted(times))
            self.assertIn("talker| one\ntalker| three\ntalker! two", proc.describe())

    def test_wait_for_finds_a_line_and_gives_up_in_time(self):
        with Process([sys.executable, "-c", "import time\nprint('READY x', flush=True)\n"
                      "time.sleep(600)"]) as proc:
            self.assertEqual(proc.wait_for(r"^READY", 10), "READY x")
            self.assertEqual(proc.wait_for(lambda l: l.endswith("x"), 1), "READY x")
            started = time.monotonic()
            self.assertIsNone(proc.wait_for("^NEVER", 0.3))
            self.assertLess(time.monotonic() - started, 2.0)
            self.assertIsNone(proc.wait_for("^READY", 1, start=1))

    def test_wait_for_returns_when_the_output_ends(self):
        with Process([sys.executable, "-c", "print('bye')"]) as proc:
            started = time.monotonic()
            self.assertIsNone(proc.wait_for("^NEVER", 30))
            self.assertLess(time.monotonic() - started, 10.0)

    def test_run_stops_a_command_over_its_time(self):
        proc = process.run(["sleep", "600"], 0.3)
        self.assertEqual(proc.returncode, -signal.SIGTERM)
        self.assertEqual(proc.signal_sent, signal.SIGTERM)


if __name__ == "__main__":
    unittest.main()
