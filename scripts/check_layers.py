#!/usr/bin/env python3
"""Checks that every project source includes only what its layer may use.

Layers, from the bottom (docs/architecture.md draws them):
  common   services/common/<lib>: shared libraries. The pure ones (no DDS,
           no generated types, no YAML) are listed in PURE_COMMON; the
           others are the edges (DDS, configuration, service scaffolding).
  core     services/<service>/<folder>: a service's algorithms. May include
           the pure common libraries and the cores of its own service; never
           DDS, generated message types, YAML, a node or a client. Its
           option loaders (*_options.{h,cpp}) also use the configuration
           dictionary, and its programs (*_main.cpp) and their command
           lines (*_command_line.{h,cpp}) the configuration and program
           libraries: they are separate targets from the core.
  node     services/<service>/*.{h,cpp}: a service's executable and its
           conversions. May include common, its own cores, message types.
  client   clients/<name>: programs and libraries of users. May include
           common and message types; never a service's code.
  tests    *_test.cpp, services/common/testing, tests/, benchmarks/: may
           include what their folder's layer may, plus the test support;
           tests inside a service never include another service's code
           (tests/ and benchmarks/ at the top may include anything).

One service's code (core, node or test) never includes another service's.

Usage: scripts/check_layers.py [ROOT]   exit 0 clean, 1 with violations
(each printed as FILE:LINE: what it includes and the rule it breaks).
"""
import os
import re
import sys

# Shared libraries a core may use: no DDS, no generated types, no YAML.
PURE_COMMON = {"geometry", "grid", "pictures", "text", "disparity_io", "mcap"}
# Edge libraries a core's option loaders and programs may use.
OPTIONS_COMMON = {"config"}
PROGRAM_COMMON = {"config", "program"}
# Headers of outside libraries that belong to the edges only.
EDGE_SYSTEM = re.compile(r"^(fastdds|fastrtps|fastcdr|yaml-cpp)/")
# Generated message types (idl/): included by their bare file name.
GENERATED = re.compile(r"^(\w+/msg/)?\w+(PubSubTypes|TypeObject)?\.h$")
SOURCE = re.compile(r"\.(h|hpp|cpp|cc|c)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SCANNED = ("services", "clients")


def is_test(path):
    name = os.path.basename(path)
    return (name.endswith("_test.cpp") or name.endswith("_testing.h") or
            path.startswith("services/common/testing/") or "/testing/" in path or
            "/bench/" in path or name.endswith("_benchmark.cpp"))


def classify(path):
    """(layer, service or library, folder) of a project path, or None when
    the path is outside the scanned layers."""
    parts = path.split("/")
    if parts[0] == "services" and len(parts) >= 3:
        if parts[1] == "common":
            return ("common", parts[2], parts[2])
        if len(parts) == 3:
            return ("node", parts[1], "")
        return ("core", parts[1], parts[2])
    if parts[0] == "clients" and len(parts) >= 3:
        return ("client", parts[1], parts[1])
    return None


def violation(includer, included, generated, system):
    """Why 'includer' may not include 'included' (a project path, or the
    name of a generated or an outside header), or None."""
    me = classify(includer)
    if me is None:
        return None
    layer, owner, _ = me
    test = is_test(includer)
    if system:
        if layer == "core" and not test and EDGE_SYSTEM.match(included):
            return "a core uses no DDS and no YAML"
        return None
    if generated:
        if layer in ("core", "common") and not test and owner not in ("dds",):
            if layer == "core" or owner in PURE_COMMON:
                return "generated message types belong to nodes, clients and the DDS layer"
        return None
    other = classify(included)
    if other is None:
        return None
    olayer, oowner, ofolder = other
    if olayer == "common" and ofolder == "testing":
        return None if test else "only tests include the test support"
    if layer in ("core", "node") and olayer in ("core", "node") and oowner != owner:
        return "one service's code never includes another's (%s -> %s)" % (owner, oowner)
    if olayer == "client" and layer != "client":
        return "only clients include clients"
    if layer == "client" and olayer in ("core", "node"):
        return "a client uses the common libraries, not a service's code"
    if layer == "common" and olayer in ("core", "node"):
        return "a common library never includes a service's code"
    if layer == "common" and owner in PURE_COMMON and olayer == "common" and \
            oowner not in PURE_COMMON:
        return "a pure common library includes no edge library (%s)" % oowner
    if layer == "core" and not test:
        if olayer == "node":
            return "a core never includes its node"
        name = os.path.basename(includer)
        allowed = set(PURE_COMMON)
        if re.search(r"_options\.(h|cpp)$", name):
            allowed |= OPTIONS_COMMON
        if name.endswith("_main.cpp") or re.search(r"_command_line\.(h|cpp)$", name):
            allowed |= PROGRAM_COMMON
        if olayer == "common" and oowner not in allowed:
            return "a core uses only the pure common libraries (%s)" % ", ".join(
                sorted(PURE_COMMON))
    return None


def project_files(root):
    for top in SCANNED:
        for folder, _, names in os.walk(os.path.join(root, top)):
            for name in names:
                if SOURCE.search(name):
                    yield os.path.relpath(os.path.join(folder, name), root)


def check(root):
    problems = []
    for path in sorted(project_files(root)):
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                quoted, name = m.group(1) == '"', m.group(2)
                in_tree = quoted and os.path.exists(os.path.join(root, name))
                generated = quoted and not in_tree and GENERATED.match(name) is not None
                why = violation(path, name, generated, system=not quoted)
                if why:
                    problems.append("%s:%d: includes %s: %s" % (path, number, name, why))
    return problems


def main(argv):
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    root = os.path.abspath(root)
    problems = check(root)
    for p in problems:
        print(p)
    print("check_layers: %d violation(s)" % len(problems), file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
