"""Fast DDS's files in /dev/shm, as the tests account for them: segments
and ports ("fastrtps_..."), and the named semaphores guarding the ports
("sem.fastrtps_port<N>_mutex"). A participant that stops cleanly removes its
own; one that is SIGKILLed cannot."""
import os
import re

SHM_DIR = "/dev/shm"
PREFIXES = ("fastrtps_", "sem.fastrtps_")
# Fast DDS numbers the ports of domain D from PORT_BASE + DOMAIN_GAIN * D,
# DOMAIN_GAIN of them (the RTPS default port mapping).
PORT_BASE = 7400
DOMAIN_GAIN = 250

_PORT_FILE = re.compile(r"(?:sem\.)?fastrtps_port(\d+)")
_SEGMENT_LOCK = re.compile(r"(fastrtps_[0-9a-f]{16})_el$")
_PORT_LOCK = re.compile(r"(fastrtps_port\d+)_(?:el|sl)$")


def files():
    """Fast DDS shared-memory files present now."""
    if not os.path.isdir(SHM_DIR):
        return set()
    return {f for f in os.listdir(SHM_DIR) if f.startswith(PREFIXES)}


def files_of(pid):
    """Fast DDS shared-memory files process 'pid' has open or mapped."""
    paths = set()
    try:
        for fd in os.listdir("/proc/%d/fd" % pid):
            try:
                paths.add(os.readlink("/proc/%d/fd/%s" % (pid, fd)))
            except OSError:
                pass
        with open("/proc/%d/maps" % pid) as maps:
            for line in maps:
                fields = line.split(None, 5)
                if len(fields) == 6:
                    paths.add(fields[5].strip())
    except OSError:
        return set()
    return {os.path.basename(p) for p in paths
            if p.startswith(SHM_DIR + "/") and os.path.basename(p).startswith(PREFIXES)}


def files_in_use():
    """Fast DDS shared-memory files any readable process has open or mapped."""
    used = set()
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            used |= files_of(int(entry))
    return used


def port_mutexes(names):
    """The semaphore guarding each port of 'names' (a SIGKILLed owner leaves it)."""
    return {"sem.%s_mutex" % n for n in names if re.fullmatch(r"fastrtps_port\d+", n)}


def domain_port_files(names, domain):
    """The port files (and their semaphores) of 'domain' among 'names'."""
    base = PORT_BASE + DOMAIN_GAIN * domain
    out = set()
    for name in names:
        m = _PORT_FILE.match(name)
        if m and base <= int(m.group(1)) < base + DOMAIN_GAIN:
            out.add(name)
    return out


def inode(name):
    """The inode of /dev/shm/'name', or None when there is none."""
    try:
        return os.stat(os.path.join(SHM_DIR, name)).st_ino
    except OSError:
        return None


def owned_files(pid):
    """The files process 'pid' owns, as name -> inode: those its open lock
    files stand for (a segment and its _el lock; a port, its lock and its
    mutex). The ports it only writes to are their readers'. Inodes tell a
    file from a later one of the same name (a restarted process may get the
    same port number)."""
    locks = {}
    try:
        fds = os.listdir("/proc/%d/fd" % pid)
    except OSError:
        return {}
    for fd in fds:
        try:
            target = os.readlink("/proc/%d/fd/%s" % (pid, fd))
            number = os.stat("/proc/%d/fd/%s" % (pid, fd)).st_ino
        except OSError:
            continue
        if target.startswith(SHM_DIR + "/"):
            locks[os.path.basename(target)] = number
    owned = {}
    for name, number in locks.items():
        segment, port = _SEGMENT_LOCK.match(name), _PORT_LOCK.match(name)
        if segment:
            owned[name] = number
            owned[segment.group(1)] = inode(segment.group(1))
        elif port:
            owned[name] = number
            owned[port.group(1)] = inode(port.group(1))
            mutex = "sem.%s_mutex" % port.group(1)
            owned[mutex] = inode(mutex)
    return {n: i for n, i in owned.items() if i is not None}


def still_there(owned):
    """The files of 'owned' (name -> inode) that exist now, as the same file."""
    return sorted(n for n, i in owned.items() if inode(n) == i)
