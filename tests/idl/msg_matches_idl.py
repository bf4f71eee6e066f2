#!/usr/bin/env python3
"""Checks that the ROS 2 .msg files of the project declare the same fields,
in the same order and with the same types, as the IDL of the same type:
clients/ros2/xhmap_msgs/msg/T.msg against idl/xhmap_msgs/msg/T.idl (one .msg
for every .idl), and the standard definitions xhmap-record stores,
clients/record/msg/PKG/T.msg, against idl/PKG/msg/T.idl.

usage: msg_matches_idl.py PROJECT_ROOT
"""
import pathlib
import re
import sys

PRIMITIVES = {
    "bool": "boolean", "byte": "octet", "uint8": "octet", "int8": "octet",
    "int16": "short", "uint16": "unsigned short", "int32": "long",
    "uint32": "unsigned long", "int64": "long long", "uint64": "unsigned long long",
    "float32": "float", "float64": "double", "string": "string",
}


def msg_fields(path, package):
    """(name, IDL type) of each field; constants are not fields, and a type
    without a package is of 'package', as rosidl reads it."""
    fields = []
    for line in path.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or "=" in line:
            continue
        type_, name = line.split()[:2]
        array = re.fullmatch(r"(.+)\[(\d*)\]", type_)
        base = array.group(1) if array else type_
        if base in PRIMITIVES:
            idl = PRIMITIVES[base]
        else:
            pkg, msg = base.split("/") if "/" in base else (package, base)
            idl = "%s::msg::dds_::%s_" % (pkg, msg)
        if array and array.group(2):
            idl = "%s[%s]" % (idl, array.group(2))
        elif array:
            idl = "sequence<%s>" % idl
        fields.append((name, idl))
    return fields


def idl_fields(path):
    text = re.sub(r"//[^\n]*", "", path.read_text())
    typedefs = dict((m.group(2), "%s[%s]" % (m.group(1), m.group(3)))
                    for m in re.finditer(r"typedef\s+(\w+)\s+(\w+)\[(\d+)\];", text))
    body = re.search(r"struct\s+\w+_\s*\{(.*?)\};", text, re.S).group(1)
    fields = []
    for decl in body.split(";"):
        decl = re.sub(r"@\w+\([^)]*\)", "", decl).strip()
        if not decl:
            continue
        type_, name = decl.rsplit(None, 1)
        type_ = " ".join(type_.split())
        fields.append((name, typedefs.get(type_, type_)))
    return fields


def check(root, package, msg):
    """True when 'msg' of 'package' matches its IDL; prints the outcome."""
    idl = root / "idl" / package / "msg" / (msg.stem + ".idl")
    if not idl.exists():
        print("FAIL %s/%s: no %s" % (package, msg.name, idl))
        return False
    a, b = msg_fields(msg, package), idl_fields(idl)
    if a != b:
        print("FAIL %s/%s:\n  msg: %s\n  idl: %s" % (package, msg.stem, a, b))
        return False
    print("ok %s/%s: %d fields" % (package, msg.stem, len(a)))
    return True


def main(root):
    root = pathlib.Path(root)
    pairs = [("xhmap_msgs", m) for m in sorted((root / "clients/ros2/xhmap_msgs/msg").glob("*.msg"))]
    idls = sorted((root / "idl/xhmap_msgs/msg").glob("*.idl"))
    pairs += [(m.parent.name, m) for m in sorted((root / "clients/record/msg").glob("*/*.msg"))]
    failures = sum(0 if check(root, package, msg) else 1 for package, msg in pairs)
    xhmap_msgs = [m for p, m in pairs if p == "xhmap_msgs"]
    if len(idls) != len(xhmap_msgs):
        print("FAIL: %d idl files but %d msg files in xhmap_msgs" % (len(idls), len(xhmap_msgs)))
        failures += 1
    print("%d passed, %d failed" % (len(pairs) - failures, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
