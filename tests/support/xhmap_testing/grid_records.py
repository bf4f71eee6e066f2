"""Grids as summary records, to compare what a client received with what
xhmap_service_probe received: the probe's GRID and CELLS lines, and the
GRID lines of the npm readers (tests/record/ros_summary.mjs), all
"KEY=VALUE" words.

    GRID stamp=S.N size=WxH resolution=R unknown=A free=B occupied=C
"""
import re

GRID_KEYS = ("size", "resolution", "unknown", "free", "occupied")


def fields(line):
    """KEY=VALUE pairs of one output line."""
    return dict(re.findall(r"(\w+)=(\S+)", line))


def probe_grids(lines):
    """The probe's grids (its GRID lines with the CELLS line printed after
    each with --cells) as records with the keys of a client's GRID line."""
    out = []
    for grid, cells in zip(lines, lines[1:]):
        if grid.startswith("GRID ") and cells.startswith("CELLS "):
            g, c = fields(grid), fields(cells)
            out.append({"stamp": c["stamp"], "size": g["size"], "resolution": c["resolution"],
                        "unknown": c["unknown"], "free": c["free"], "occupied": c["occupied"]})
    return out


def compare_by_stamp(received, probed, keys=GRID_KEYS, minimum=3):
    """(ok, what): the records of a client and of the probe with the same
    stamp agree on 'keys', and at least 'minimum' stamps are in both."""
    probe = {r["stamp"]: r for r in probed}
    both = [r for r in received if r["stamp"] in probe]
    differ = [(r, probe[r["stamp"]]) for r in both
              if any(r[k] != probe[r["stamp"]][k] for k in keys)]
    ok = len(both) >= minimum and not differ
    return ok, ("%d equal to what the probe received (%s), of %d here, %d received by the probe%s"
                % (len(both), ", ".join(keys), len(received), len(probed),
                   "; differ: %s" % differ[:2] if differ else ""))
