#!/usr/bin/env python3
"""How busy the cores were during a bench run, and what ran beside an idle core.

The idle-core share of docs/OPENCL.md "Measured":

    perf record -a -e cpu-clock -F 2000 -o run.data build/bench/thinobs_bench \
        --benchmark_filter='Detector/opencl/w:640/h:480/mono:0' --benchmark_min_time=3
    perf script -i run.data -F cpu,time,tid,ip,sym,dso > run.txt
    tools/scripts/cpu_idle.py run.txt

Only the last seconds before the bench ends are counted (its timed loop, not
the frames' rendering before it). Samples are paired by time in buckets of
one sampling period, so that each pair says what every core ran at once.
"""
import argparse
import collections
import re

SAMPLE = re.compile(r"\s*(-?\d+)\s+\[(\d+)\]\s+([\d.]+):\s+\S+\s+(.*)$")


def what_ran(tid, rest, main_tid):
    """'idle', 'host' (the bench's main thread) or the kernel or function a worker ran."""
    if tid == "0":
        return "idle"
    if tid == main_tid:
        return "host"
    dso = rest.rsplit("(", 1)[-1].rstrip(")").split("/")[-1] if "(" in rest else ""
    if dso.endswith(".so") and not dso.startswith(("lib", "ld-")):
        return dso[: -len(".so")]  # a PoCL kernel, one .so each
    return "other: " + rest.rsplit(" (", 1)[0][:30]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("script", help="output of perf script -F cpu,time,tid,ip,sym,dso")
    ap.add_argument("--seconds", type=float, default=2.8, help="the span before the bench's end counted")
    ap.add_argument("--bucket-ms", type=float, default=0.5, help="the sampling period (1000 / -F)")
    args = ap.parse_args()

    samples = []  # (time, cpu, tid, rest)
    threads = collections.Counter()
    for line in open(args.script):
        m = SAMPLE.match(line)
        if not m:
            continue
        tid, cpu, t, rest = m.groups()
        samples.append((float(t), int(cpu), tid, rest))
        if "thinobs_bench" in rest or "bench" in rest:
            threads[tid] += 1
    if not samples:
        raise SystemExit(f"{args.script}: no samples in perf script's cpu,time,tid,ip,sym,dso format")
    main_tid = threads.most_common(1)[0][0]  # the bench's own thread has the most samples in its binary
    end = max(t for t, _, tid, _ in samples if tid == main_tid)
    window = [s for s in samples if end - args.seconds < s[0] <= end]

    buckets = collections.defaultdict(dict)
    for t, cpu, tid, rest in window:
        buckets[round(t * 1000 / args.bucket_ms)][cpu] = what_ran(tid, rest, main_tid)
    cpus = sorted({cpu for _, cpu, _, _ in window})
    total = idle = 0
    beside_idle = collections.Counter()
    for ran in buckets.values():
        if len(ran) < len(cpus):
            continue
        total += len(cpus)
        idle += sum(r == "idle" for r in ran.values())
        for r in ran.values():
            if r != "idle" and "idle" in ran.values():
                beside_idle[r] += 1
    if not total:
        raise SystemExit("no time at which every core has a sample")
    print(f"{len(cpus)} cores, {args.seconds} s: idle {100.0 * idle / total:.1f} % of the core time")
    print("running while another core idled (share of the time):")
    slots = total // len(cpus)
    for r, n in beside_idle.most_common(12):
        print(f"  {100.0 * n / slots:5.1f} %  {r}")


if __name__ == "__main__":
    main()
