"""Child processes of a test: each leads its own process group, its output
is collected line by line on a thread, and stopping it leaves nothing of the
group behind, however the test ends.

    with Process(["xhmap-tilt", "--domain", 7], env=env, name="tilt") as tilt:
        assert tilt.wait_for("^READY", 10)
    # here tilt and everything it started are gone

A test that must clean up on SIGTERM (a ctest timeout) or Ctrl-C calls
exit_on_signals() first, so that 'with' and 'finally' blocks run.
"""
import os
import re
import signal
import subprocess
import threading
import time

# After the leader has gone, how long the rest of its group gets to follow
# before it is killed [s].
GROUP_GRACE_S = 2.0


def _load_prctl():
    """prctl from libc, or None where there is none."""
    try:
        import ctypes

        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


_PRCTL = _load_prctl()
_PR_SET_PDEATHSIG = 1


def _die_with_parent():
    # Runs in the child between fork and exec: it gets SIGTERM when the thread
    # that started it ends, so a test killed outright leaves no child behind.
    if _PRCTL is not None:
        _PRCTL(_PR_SET_PDEATHSIG, int(signal.SIGTERM))


def exit_on_signals():
    """SIGTERM and SIGINT raise SystemExit(128 + signal) in the main thread,
    so that the cleanup of 'with' and 'finally' runs."""

    def on_signal(signum, _frame):
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)


def _matcher(pattern):
    if callable(pattern):
        return pattern
    regex = re.compile(pattern)
    return lambda line: regex.search(line) is not None


class Process:
    """One child process in its own process group.

    With input_pipe=True its standard input is a pipe for send() and
    close_input() (else it reads nothing). stdout and stderr are collected
    as one stream of lines, or apart with
    separate_stderr=True (then stderr lines are in errors()). Every line has
    its arrival time (time.monotonic()). Start it from the thread that also
    lives longest: the child is signalled when that thread ends.
    """

    def __init__(self, argv, env=None, name=None, cwd=None, separate_stderr=False,
                 stop_timeout_s=10.0, input_pipe=False):
        self.argv = [str(a) for a in argv]
        self.name = name or os.path.basename(self.argv[0])
        self.stop_timeout_s = stop_timeout_s  # stop()'s default, and the 'with' block's
        self.signal_sent = None  # the signal stop() sent, None if it ended by itself
        self.forced = False  # it outlived stop()'s timeout and was killed
        self._changed = threading.Condition()
        self._times = []
        self._lines = []
        self._errors = []
        self._popen = subprocess.Popen(
            self.argv, env=env, cwd=cwd,
            stdin=subprocess.PIPE if input_pipe else subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE if separate_stderr else subprocess.STDOUT, text=True,
            errors="replace", start_new_session=True, preexec_fn=_die_with_parent)
        # start_new_session: the child leads a new session and process group.
        self.pgid = self._popen.pid
        self._readers = [threading.Thread(target=self._pump, args=(self._popen.stdout, True),
                                          daemon=True)]
        if separate_stderr:
            self._readers.append(threading.Thread(target=self._pump,
                                                  args=(self._popen.stderr, False), daemon=True))
        for reader in self._readers:
            reader.start()

    def send(self, text):
        """Writes 'text' to its standard input (input_pipe=True)."""
        self._popen.stdin.write(text)
        self._popen.stdin.flush()

    def close_input(self):
        """Ends its standard input (input_pipe=True)."""
        self._popen.stdin.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def _pump(self, stream, is_stdout):
        for line in stream:
            with self._changed:
                if is_stdout:
                    self._times.append(time.monotonic())
                    self._lines.append(line.rstrip("\n"))
                else:
                    self._errors.append(line.rstrip("\n"))
                self._changed.notify_all()
        with self._changed:
            self._changed.notify_all()

    @property
    def pid(self):
        return self._popen.pid

    @property
    def returncode(self):
        """The exit status (negative: the signal that ended it), None while it runs."""
        return self._popen.poll()

    def running(self):
        return self._popen.poll() is None

    def lines(self, start=0):
        """The output lines from index 'start' on."""
        with self._changed:
            return self._lines[start:]

    def line_count(self):
        with self._changed:
            return len(self._lines)

    def timed(self, start=0):
        """(arrival time, line) of the output lines from index 'start' on."""
        with self._changed:
            return list(zip(self._times[start:], self._lines[start:]))

    def errors(self):
        """stderr lines, when they are kept apart."""
        with self._changed:
            return list(self._errors)

    def wait_for(self, pattern, timeout_s, start=0):
        """The first output line from index 'start' on that matches 'pattern'
        (a regular expression searched in the line, or a predicate), or None
        once 'timeout_s' has passed or the output has ended."""
        match = _matcher(pattern)
        deadline = time.monotonic() + timeout_s
        seen = start
        with self._changed:
            while True:
                for line in self._lines[seen:]:
                    if match(line):
                        return line
                seen = max(seen, len(self._lines))
                if not self._readers[0].is_alive():
                    return None
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None
                self._changed.wait(min(remaining, 0.1))

    def wait(self, timeout_s=None):
        """The exit status once it has ended (its output read to the end), or
        None if it still runs after 'timeout_s'."""
        try:
            self._popen.wait(timeout_s)
        except subprocess.TimeoutExpired:
            return None
        self._join_readers()
        return self._popen.returncode

    def stop(self, sig=signal.SIGTERM, timeout_s=None):
        """Sends 'sig' to the group, SIGKILL if the leader still runs after
        'timeout_s' (default stop_timeout_s); then whatever is left of the
        group gets SIGTERM and, GROUP_GRACE_S later, SIGKILL. Returns the
        leader's exit status."""
        if self._popen.poll() is None:
            self.signal_sent = sig
            self._signal_group(sig)
            try:
                self._popen.wait(self.stop_timeout_s if timeout_s is None else timeout_s)
            except subprocess.TimeoutExpired:
                self.forced = True
                self._signal_group(signal.SIGKILL)
                self._popen.wait()
        self._reap_group()
        self._join_readers()
        return self._popen.returncode

    def _signal_group(self, sig):
        try:
            os.killpg(self.pgid, sig)
        except ProcessLookupError:
            pass

    def _group_alive(self):
        try:
            os.killpg(self.pgid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        return True

    def _wait_group_gone(self, timeout_s):
        deadline = time.monotonic() + timeout_s
        while self._group_alive():
            if time.monotonic() >= deadline:
                return False
            time.sleep(0.02)
        return True

    def _reap_group(self):
        """Ends what the leader left in its group (it has been waited for)."""
        if not self._group_alive():
            return
        self._signal_group(signal.SIGTERM)
        if not self._wait_group_gone(GROUP_GRACE_S):
            self._signal_group(signal.SIGKILL)
            self._wait_group_gone(GROUP_GRACE_S)

    def _join_readers(self):
        # A grandchild that escaped the group may still hold the pipe open.
        for reader in self._readers:
            reader.join(2.0)
        if not any(reader.is_alive() for reader in self._readers):
            for stream in (self._popen.stdout, self._popen.stderr):
                if stream is not None:
                    stream.close()

    def describe(self, tail=40):
        """The command, its exit status and its last 'tail' output lines
        (all with tail=None), for failure messages."""
        status = self._popen.poll()
        out = ["--- %s: %s" % (self.name, " ".join(self.argv)),
               "--- %s exit status: %s" % (self.name, "running" if status is None else status)]
        lines, errors = self.lines(), self.errors()
        if tail is not None:
            lines, errors = lines[-tail:], errors[-tail:]
        out += ["%s| %s" % (self.name, line) for line in lines]
        out += ["%s! %s" % (self.name, line) for line in errors]
        return "\n".join(out)


def run(argv, timeout_s, **options):
    """Runs a command to its end, or stops it after 'timeout_s'. Returns the
    ended Process (forced or signal_sent tell a timeout)."""
    with Process(argv, **options) as process:
        process.wait(timeout_s)
    return process
