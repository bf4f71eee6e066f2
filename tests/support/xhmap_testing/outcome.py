"""How the stand-alone test programs end: a case raises Failure or Skip,
and run_case turns that into the printed verdict and the exit status ctest
reads (0 pass, 1 fail, SKIP_STATUS skipped)."""

SKIP_STATUS = 77


class Failure(Exception):
    """The case's check did not hold; the message says which."""


class Skip(Exception):
    """The case cannot run on this machine; the message says why."""


def run_case(name, case, on_failure=None):
    """Runs case(); prints PASS name, FAIL: why (and on_failure()'s text,
    when given) or SKIP: why, and returns the exit status."""
    try:
        case()
    except Skip as e:
        print("SKIP: %s" % e)
        return SKIP_STATUS
    except Failure as e:
        print("FAIL: %s" % e)
        extra = on_failure() if on_failure is not None else None
        if extra:
            print(extra)
        return 1
    print("PASS %s" % name)
    return 0


def check(ok, what):
    """Prints PASS or FAIL 'what'; raises Failure(what) when not 'ok'."""
    print(("PASS " if ok else "FAIL ") + what, flush=True)
    if not ok:
        raise Failure(what)


def check_refused(command, cases, env, name):
    """Runs command + extra for each (extra, named) of 'cases': each must
    exit 2 with a message that contains 'named'."""
    from .process import Process

    for extra, named in cases:
        with Process(command + extra, env=env, name=name) as p:
            status = p.wait(20)
            said = " / ".join(p.lines())
        check(status == 2 and named in said,
              "%s: exit %s, message names %s: %s" % (" ".join(extra), status, named, said[:200]))
