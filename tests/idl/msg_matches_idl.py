#!/usr/bin/env python3
"""Checks that the ROS 2 .msg files of clients/ros2/xhmap_msgs declare the
same fields, in the same order and with the same types, as idl/xhmap_msgs.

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


def msg_fields(path):
    fields = []
    for line in path.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        type_, name = line.split()[:2]
        array = re.fullmatch(r"(.+)\[(\d*)\]", type_)
        base = array.group(1) if array else type_
        if base in PRIMITIVES:
            idl = PRIMITIVES[base]
        else:
            pkg, msg = base.split("/")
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


def main(root):
    root = pathlib.Path(root)
    msg_dir = root / "clients/ros2/xhmap_msgs/msg"
    failures = 0
    msgs = sorted(msg_dir.glob("*.msg"))
    for msg in msgs:
        idl = root / "idl/xhmap_msgs/msg" / (msg.stem + ".idl")
        if not idl.exists():
            print("FAIL %s: no %s" % (msg.name, idl))
            failures += 1
            continue
        a, b = msg_fields(msg), idl_fields(idl)
        if a != b:
            print("FAIL %s:\n  msg: %s\n  idl: %s" % (msg.stem, a, b))
            failures += 1
        else:
            print("ok %s: %d fields" % (msg.stem, len(a)))
    idls = sorted((root / "idl/xhmap_msgs/msg").glob("*.idl"))
    if len(idls) != len(msgs):
        print("FAIL: %d idl files but %d msg files" % (len(idls), len(msgs)))
        failures += 1
    print("%d passed, %d failed" % (len(msgs) - failures, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
