#!/usr/bin/env python3
"""Runs every benchmark of the project and writes one table of figures
against their targets (benchmarks/run_all.sh is the entry point).

Each figure says which kernel set and CPU gave it. Timings of the XH
benchmark are taken from several processes: on a virtual machine one
process can run the same code 10-30 % slower than the next, so each
figure is the median over the processes of each process's fastest
repetition, and the spread is printed beside it.
"""

import argparse
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def cpu_flags():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = set(line.split(":", 1)[1].split())
                    return [x for x in ("avx2", "avx512f", "avx512bw") if x in flags]
    except OSError:
        pass
    return []


class Table:
    """Rows of figure, target, ratio (figure / target for an upper bound,
    target / figure for a lower one: at most 1 is met) and where they came from."""

    def __init__(self):
        self.rows = []

    def add(self, group, name, value, unit, target=None, bound="max", kernels="", note="",
            spread=""):
        ratio = None
        met = None
        if target is not None and value is not None and value > 0:
            ratio = value / target if bound == "max" else target / value
            met = ratio <= 1.0
        self.rows.append({
            "group": group, "name": name, "value": value, "unit": unit, "target": target,
            "bound": bound, "ratio": ratio, "met": met, "kernels": kernels, "note": note,
            "spread": spread,
        })

    def markdown(self, header):
        out = [header, "",
               "| group | figure | value | target | ratio | met | kernels | note |",
               "|---|---|---|---|---|---|---|---|"]
        for r in self.rows:
            value = "not measured" if r["value"] is None else "%.4g %s" % (r["value"], r["unit"])
            if r["spread"]:
                value += " (%s)" % r["spread"]
            target = "" if r["target"] is None else (
                ("<= " if r["bound"] == "max" else ">= ") + "%g %s" % (r["target"], r["unit"]))
            ratio = "" if r["ratio"] is None else "%.2f" % r["ratio"]
            met = "" if r["met"] is None else ("yes" if r["met"] else "**no**")
            out.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                r["group"], r["name"], value, target, ratio, met, r["kernels"], r["note"]))
        return "\n".join(out) + "\n"


def run(cmd, timeout, env=None, log=None):
    """Runs cmd; returns its stdout ('' when it failed), printing what ran."""
    print("run_all: " + " ".join(cmd), flush=True)
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=timeout, env=env, cwd=ROOT)
    except subprocess.TimeoutExpired:
        print("run_all: timed out after %d s" % timeout, flush=True)
        return ""
    if log is not None:
        log.write("$ %s\n%s\n%s\n" % (" ".join(cmd), p.stdout, p.stderr))
    if p.returncode != 0:
        print("run_all: exit %d: %s" % (p.returncode, p.stderr.strip()[-400:]), flush=True)
        return ""
    return p.stdout


def fastest_us(json_text, field="cpu_time"):
    """{benchmark name: fastest repetition's 'field' (cpu_time, or real_time
    for multi-threaded benchmarks) [us]} of one Google Benchmark JSON report."""
    best = {}
    report = json.loads(json_text)
    for b in report.get("benchmarks", []):
        if b.get("run_type") != "iteration":
            continue
        name = b["run_name"]
        for suffix in ("/min_time", "/repeats", "/real_time"):
            name = name.split(suffix)[0]
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
        us = b[field] * scale
        best[name] = min(us, best.get(name, float("inf")))
    return best


def benchmark_processes(binary, args, processes, timeout, log, field="cpu_time"):
    """Runs a Google Benchmark binary 'processes' times; returns
    {name: [fastest per process]}."""
    runs = {}
    for _ in range(processes):
        with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
            path = f.name
        try:
            if not run([binary] + args + ["--benchmark_out=" + path, "--benchmark_out_format=json"],
                       timeout, log=log):
                continue
            with open(path) as f:
                for name, us in fastest_us(f.read(), field).items():
                    runs.setdefault(name, []).append(us)
        finally:
            os.unlink(path)
    return runs


def summary(values):
    """Median and spread text of per-process figures."""
    if not values:
        return None, ""
    return statistics.median(values), "%d runs %.4g-%.4g" % (len(values), min(values), max(values))


def best_kernels(binary):
    out = run([binary, "--benchmark_filter=NONE"], 60)
    m = re.search(r"kernels the services use here \(kBest\): (\S+)", out)
    return m.group(1) if m else "?"


def xh_benchmarks(t, build, processes, log):
    binary = os.path.join(build, "benchmarks/xh/xhmap_xh_benchmark")
    best = best_kernels(binary)
    runs = benchmark_processes(binary, [], processes, 1800, log)
    if not runs:
        t.add("xh", "XH benchmark", None, "", note="did not run")
        return best
    med = {name: summary(v) for name, v in runs.items()}
    sets = sorted({n.split("/")[2] for n in runs if n.startswith("BM_XHMap/")},
                  key=lambda s: ["avx512", "avx2", "sse2", "portable"].index(s))

    def fig(name):
        return med.get(name, (None, ""))

    targets = {"F32": 100.0, "U8": 50.0, "RolledF32": 140.0, "RolledU8": None}
    for s in sets:
        label = s + (" (kBest)" if s == best else "")
        for frame, target in targets.items():
            value, spread = fig("BM_Pipeline/%s/%s" % (frame, s))
            t.add("pipeline", "BM_Pipeline/%s" % frame, value, "us", target, kernels=label,
                  spread=spread, note="640x480 synthetic, calibrated floor")
        for frame in ("F32", "U8"):
            xh, _ = fig("BM_XHMap/%s/%s" % (frame, s))
            mem, _ = fig("BM_Memcpy/%s" % frame)
            if xh and mem:
                t.add("xh stage", "BM_XHMap/%s / BM_Memcpy/%s" % (frame, frame), xh / mem, "x",
                      12.0 if frame == "U8" else None, kernels=label,
                      note="medians of the two")
            base, _ = fig("BM_CalcHistBaseline/%s" % frame)
            if xh and base:
                t.add("xh stage", "BM_CalcHistBaseline/%s / BM_XHMap/%s" % (frame, frame),
                      base / xh, "x", 3.0, bound="min", kernels=label,
                      note="the paper's OpenCV way against the fused pass")
        for frame in targets:
            prof, _ = fig("BM_PipelineProfile/%s/%s" % (frame, s))
            cal, _ = fig("BM_Pipeline/%s/%s" % (frame, s))
            if prof and cal:
                t.add("ground profile", "BM_PipelineProfile/%s / BM_Pipeline/%s" % (frame, frame),
                      prof / cal, "x", 1.15, kernels=label,
                      note="profile against calibrated floor")
    if "avx512" in sets and "avx2" in sets:
        for frame in ("F32", "U8", "RolledF32", "RolledU8"):
            a, _ = fig("BM_XHMap/%s/avx512" % frame)
            b, _ = fig("BM_XHMap/%s/avx2" % frame)
            if a and b:
                t.add("kernels", "BM_XHMap/%s avx512 / avx2" % frame, a / b, "x", None,
                      kernels="avx512, avx2",
                      note="kBest takes avx512 only below 0.97 (measured at start)")
    for frame in ("F32", "U8", "RolledF32", "RolledU8"):
        value, spread = fig("BM_GroundProfile/%s" % frame)
        t.add("ground profile", "BM_GroundProfile/%s" % frame, value, "us", kernels="scalar",
              spread=spread, note="the profile estimate alone")
    return best


def floor_roll_and_ukf(t, build, log):
    for binary, group in (("benchmarks/xh/xhmap_floor_roll_benchmark", "floor roll"),
                          ("benchmarks/ukf/xhmap_ukf_benchmark", "ukf")):
        path = os.path.join(build, binary)
        if not os.path.exists(path):
            t.add(group, os.path.basename(binary), None, "", note="not built")
            continue
        runs = benchmark_processes(path, [], 1, 900, log)
        for name, values in sorted(runs.items()):
            value, _ = summary(values)
            t.add(group, name, value, "us")


def kitti(t, build, data, best, log):
    folder = os.path.join(data, "kitti")
    lefts = sorted(f for f in os.listdir(folder) if f.endswith("_10_left.png")) if os.path.isdir(
        folder) else []
    if not lefts:
        t.add("real frames", "KITTI frame, whole pipeline", None, "us", 300.0,
              note="no KITTI frames in %s" % folder)
        return
    out = tempfile.mkdtemp(prefix="xhmap_kitti_")
    try:
        pairs = []
        for left in lefts:
            stem = left[:-len("_left.png")]
            pairs += [os.path.join(folder, left), os.path.join(folder, stem + "_right.png")]
        preset = os.path.join(ROOT, "config/kitti")
        match = os.path.join(build, "services/camera/stereo/xhmap-match")
        if run([match, "--config", os.path.join(preset, "camera.yaml"), "--output", out] + pairs,
               900, log=log) == "" and not os.listdir(out):
            t.add("real frames", "KITTI frame, whole pipeline", None, "us", 300.0,
                  note="xhmap-match failed")
            return
        disparities = sorted(os.path.join(out, f) for f in os.listdir(out) if f.endswith(".pfm"))
        binary = os.path.join(build, "benchmarks/xh/xhmap_real_frame_benchmark")
        runs = benchmark_processes(binary, ["--pipeline", os.path.join(preset, "pipeline.yaml"),
                                            "--evaluation", os.path.join(preset, "evaluation.yaml")]
                                   + disparities, 3, 1800, log)
        sets = sorted({n.split("/")[2] for n in runs},
                      key=lambda s: ["avx512", "avx2", "sse2", "portable"].index(s))
        for s in sets:
            per_frame = [summary(v)[0] for n, v in sorted(runs.items()) if n.endswith("/" + s)]
            if not per_frame:
                continue
            t.add("real frames", "KITTI frame, whole pipeline (median of %d frames)" %
                  len(per_frame), statistics.median(per_frame), "us", 300.0,
                  kernels=s + (" (kBest)" if s == best else ""),
                  spread="frames %.4g-%.4g" % (min(per_frame), max(per_frame)),
                  note="1226x370 StereoSGBM (xhmap-match), config/kitti, online floor")
    finally:
        shutil.rmtree(out, ignore_errors=True)


# The transport probe's line of the whole way, write() to taken.
# Part 5 of the service benchmarks: grids and disparity frames per second.
CAMERA_RATE = (r"^camera at full rate: ([0-9.]+) grids/s at the viewer, ([0-9.]+) "
               r"disparity frames/s")
TRANSPORT_TOTAL = r"^write\(\) began -> taken\s+median\s+([0-9.]+) ms\s+p99\s+([0-9.]+) ms"


def transport(t, build, log):
    script = os.path.join(ROOT, "benchmarks/services/run_transport_probe.sh")
    for shared, label in ((False, "transports"), (True, "data sharing")):
        out = run(["bash", script, build, "300", "30"] + (["--shared"] if shared else []), 300,
                  log=log)
        m = re.search(TRANSPORT_TOTAL, out, re.M)
        if not m:
            t.add("transport", "1.2 MB disparity write -> taken (%s), median" % label, None, "ms",
                  0.40, note="no figure")
            continue
        t.add("transport", "1.2 MB disparity write -> taken (%s), median" % label,
              float(m.group(1)), "ms", 0.40, note="other process, 300 frames at 30 Hz")
        t.add("transport", "1.2 MB disparity write -> taken (%s), p99" % label,
              float(m.group(2)), "ms", 1.0)


def services(t, build, log):
    out = run(["bash", os.path.join(ROOT, "benchmarks/services/run_service_benchmarks.sh"), build],
              1200, log=log)
    sections = re.split(r"^== ", out, flags=re.M)
    for sec in sections:
        if sec.startswith("1. latency"):
            label = "data sharing" if "data sharing" in sec.splitlines()[0] else "transports"
            raw = re.search(r"^raw disparity.*median ([0-9.]+) ms\s+p99 ([0-9.]+) ms", sec, re.M)
            grid = re.search(r"^disparity -> grid.*median ([0-9.]+) ms\s+p99 ([0-9.]+) ms", sec,
                             re.M)
            t.add("services", "raw DDS disparity, median (%s)" % label,
                  float(raw.group(1)) if raw else None, "ms", 0.40)
            t.add("services", "disparity published -> grid received, median (%s)" % label,
                  float(grid.group(1)) if grid else None, "ms", 0.60)
        elif sec.startswith("2. sustained"):
            for m in re.finditer(r"published\s+(\d+) Hz for 5 s:\s+([0-9.]+) grids/s", sec):
                rate, grids = float(m.group(1)), float(m.group(2))
                t.add("services", "grids/s with disparity published at %s Hz" % m.group(1), grids,
                      "1/s", note="%.0f %% of the frames published, 5 s" % (100 * grids / rate))
        elif sec.startswith("3. resident"):
            for m in re.finditer(r"^(\S+)\s+([0-9.]+) MB resident", sec, re.M):
                t.add("services", "resident memory, %s" % m.group(1), float(m.group(2)), "MB",
                      64.0)
        elif sec.startswith("5. the camera"):
            m = re.search(CAMERA_RATE, sec, re.M)
            t.add("camera", "xhmap-camera grids/s at the viewer on the demo scene with StereoBM",
                  float(m.group(1)) if m else None, "1/s", 60.0, bound="min",
                  note="%s disparity frames/s, no rate limit" % m.group(2) if m else "no figure")
        elif sec.startswith("4. DDS Security"):
            for m in re.finditer(r"^(raw disparity|disparity -> grid)\s+median secured / plain = "
                                 r"([0-9.]+)", sec, re.M):
                t.add("services", "DDS Security cost, %s (secured / plain)" % m.group(1),
                      float(m.group(2)), "x",
                      note="plain shares memory; secured cannot (Fast DDS)")
    if not out:
        t.add("services", "service benchmarks", None, "", note="did not run")


def stereo(t, build, log):
    """The camera's matching alone: rectification and StereoBM of a 640x480
    pair (wall time: OpenCV matches in threads)."""
    path = os.path.join(build, "services/camera/stereo/bench/xhmap_stereo_benchmark")
    if not os.path.exists(path):
        t.add("camera", "StereoBM", None, "", note="not built")
        return
    runs = benchmark_processes(path, [], 1, 900, log, field="real_time")
    for name in ("BM_RectifyAndStereoBM", "BM_StereoBM", "BM_StereoSGBM"):
        value, _ = summary(runs.get(name, []))
        fps = 1e6 / value if value else None
        t.add("camera", "%s, 640x480, frames/s" % name, fps, "1/s",
              60.0 if name == "BM_RectifyAndStereoBM" else None, bound="min",
              note="matching only, %d cores" % os.cpu_count())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out/benchmarks"))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(ROOT), "shared/data"))
    ap.add_argument("--processes", type=int, default=3,
                    help="processes the XH benchmark runs in (figures: their median)")
    ap.add_argument("--no-services", action="store_true",
                    help="skip the DDS service benchmarks (transport, latency, memory)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    started = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    t = Table()
    with open(os.path.join(a.out, "run_all.log"), "w") as log:
        best = xh_benchmarks(t, a.build, a.processes, log)
        floor_roll_and_ukf(t, a.build, log)
        kitti(t, a.build, a.data, best, log)
        if not a.no_services:
            transport(t, a.build, log)
            services(t, a.build, log)
        stereo(t, a.build, log)
    machine = {"cpu": cpu_model(), "cpu_flags": cpu_flags(), "cores": os.cpu_count(),
               "kernels_kbest": best, "started": started,
               "finished": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
               "xh_processes": a.processes}
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump({"machine": machine, "rows": t.rows}, f, indent=1)
    header = ("# Benchmarks\n\n%s, %d cores (%s); kernels the services use (kBest): %s; "
              "%s to %s. XH figures: median over %d processes of each one's fastest "
              "repetition (CPU time)." % (machine["cpu"], machine["cores"],
                                          " ".join(machine["cpu_flags"]) or "no AVX2", best,
                                          started, machine["finished"], a.processes))
    md = t.markdown(header)
    with open(os.path.join(a.out, "results.md"), "w") as f:
        f.write(md)
    print(md)
    print("run_all: wrote %s and %s" % (os.path.join(a.out, "results.json"),
                                         os.path.join(a.out, "results.md")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
