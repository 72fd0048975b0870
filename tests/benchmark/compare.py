#!/usr/bin/python3
"""Ratio of a fresh Google Benchmark run to a stored baseline (docs/performance.md).

  build/tests/runout_benchmarks --benchmark_out=fresh.json --benchmark_out_format=json \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
  /usr/bin/python3 tests/benchmark/compare.py fresh.json [tests/benchmark/baseline.json]

Prints, for every benchmark in both files (the median of the repetitions when there are several),
baseline time / fresh time (above 1: faster than the
baseline) on real and CPU time, and the load each was measured under. The machine is shared:
compare runs made in similar conditions, and prefer CPU time when the load differs.
"""
import json
import os
import sys


def load(path):
    with open(path) as file:
        data = json.load(file)
    runs = data["benchmarks"]
    # With --benchmark_repetitions, the medians; otherwise each benchmark's single run.
    medians = {b["run_name"]: b for b in runs if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"}
    if medians:
        return data.get("context", {}), medians
    return data.get("context", {}), {b["name"]: b for b in runs if b.get("run_type", "iteration") == "iteration"}


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    fresh_path = sys.argv[1]
    baseline_path = sys.argv[2] if len(sys.argv) == 3 else os.path.join(os.path.dirname(__file__), "baseline.json")
    fresh_context, fresh = load(fresh_path)
    base_context, base = load(baseline_path)
    for label, context in (("baseline", base_context), ("fresh", fresh_context)):
        print(f"{label}: {context.get('date', '?')}, load {context.get('load_avg', '?')}")
    print(f"{'benchmark':<48} {'real: base/fresh':>16} {'cpu: base/fresh':>16}")
    slower = 0
    for name in sorted(set(fresh) & set(base)):
        real = base[name]["real_time"] / fresh[name]["real_time"]
        cpu = base[name]["cpu_time"] / fresh[name]["cpu_time"]
        flag = "  slower" if cpu < 0.9 else ""
        slower += cpu < 0.9
        print(f"{name:<48} {real:>16.2f} {cpu:>16.2f}{flag}")
    missing = sorted(set(base) - set(fresh))
    if missing:
        print("not in the fresh run:", ", ".join(missing))
    print(f"{slower} benchmark(s) more than 10 % slower than the baseline in CPU time")


if __name__ == "__main__":
    main()
