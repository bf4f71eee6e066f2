"""Checks of the compose deployment's configuration and of its running
containers that compose_test.py makes besides the grids: the compose file
(no obsolete 'version:' key, a restart policy and a non-root user for each
service), the image's HEALTHCHECK, the uid the services run as, and the
host's UDP receive buffer limit.

Each check returns a list of (ok, message); judging them is the caller's.
"""
import json
import os
import re

import yaml

# Restart policies that bring a failed service back.
RESTART_POLICIES = ("always", "unless-stopped", "on-failure")
# The UDP receive buffer the DDS settings ask for (README): large samples
# over UDP need it; with host networking only the host can set it.
RMEM_MAX_WANTED = 4194304
RMEM_MAX_PATH = "/proc/sys/net/core/rmem_max"

_VARIABLE = re.compile(r"\$\{(\w+)(?::-([^}]*))?\}")


def expand(text, env):
    """'text' with ${NAME} and ${NAME:-default} replaced as compose does."""
    return _VARIABLE.sub(lambda m: env.get(m.group(1)) or (m.group(2) or ""), text)


def is_root_user(user):
    """True for a compose/Docker 'user' value that means root: empty (the
    image's default, root unless the image says otherwise is not known
    here), 'root' or uid 0."""
    name = user.split(":", 1)[0].strip()
    return name in ("", "0", "root")


def compose_file(path, env):
    """The compose file's own keys, with 'env' for its variables."""
    with open(path) as f:
        document = yaml.safe_load(f)
    results = [("version" not in document,
                "%s has no obsolete top-level 'version:' key" % os.path.basename(path))]
    services = document.get("services") or {}
    results.append((bool(services), "%s defines services" % os.path.basename(path)))
    for name, service in sorted(services.items()):
        restart = str(service.get("restart", ""))
        results.append((restart in RESTART_POLICIES,
                        "service %s has a restart policy ('%s', one of %s)"
                        % (name, restart, ", ".join(RESTART_POLICIES))))
        user = expand(str(service.get("user", "")), env)
        results.append((not is_root_user(user),
                        "service %s runs as a non-root user ('%s')" % (name, user)))
    return results


def image_healthcheck(inspect_lines):
    """The image's HEALTHCHECK, from 'docker image inspect' output (under
    Config.Healthcheck) or 'podman image inspect' output (Healthcheck)."""
    try:
        image = json.loads("\n".join(inspect_lines))[0]
    except (ValueError, IndexError, KeyError) as e:
        return [(False, "docker image inspect gives the image (%s)" % e)]
    check = (image.get("Config") or {}).get("Healthcheck") or image.get("Healthcheck") or {}
    test = check.get("Test") or []
    return [(any("xhmap-health" in part for part in test),
             "the image has a HEALTHCHECK running xhmap-health (%s)" % json.dumps(check)),
            (int(check.get("Interval") or 0) > 0 and int(check.get("Retries") or 0) > 0,
             "the HEALTHCHECK has an interval and retries")]


def process_uid(pid):
    """The real uid of process 'pid' seen from this host, or None when its
    /proc entry is not visible (an engine in a VM)."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("Uid:"):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return None


def host_rmem_max():
    """(value or None, message) for the host's net.core.rmem_max. Lower than
    RMEM_MAX_WANTED is a warning, not a failure: the grids of this test pass
    over shared memory and loopback without it."""
    try:
        with open(RMEM_MAX_PATH) as f:
            value = int(f.read().split()[0])
    except (OSError, ValueError, IndexError) as e:
        return None, "WARN cannot read %s (%s)" % (RMEM_MAX_PATH, e)
    if value >= RMEM_MAX_WANTED:
        return value, "host net.core.rmem_max = %d (at least %d)" % (value, RMEM_MAX_WANTED)
    return value, ("WARN host net.core.rmem_max = %d is below %d: large samples over UDP may "
                   "be dropped (sysctl -w net.core.rmem_max=%d on the host; with "
                   "network_mode: host a container cannot set it)"
                   % (value, RMEM_MAX_WANTED, RMEM_MAX_WANTED))
