#!/usr/bin/python3
"""CPU samples of each phase of the step, per thread, on 1 and on 2 threads (docs/performance.md).

Runs `runout run` on the peer's problem (20,000 points, 4 mm cells) under `perf record` with
DWARF call graphs, once on 1 thread and once on 2, and prints for each phase of the step the
samples spent working and spinning (in libgomp, waiting for the other thread) by each thread.
The sum of the working samples over the threads, against the 1-thread run, is the phase's cost
of threading: 1.00 when a second thread adds no work, above 1 when the threads make each other's
work dearer (cache lines moving between the cores, false sharing). Spinning samples are load
imbalance or serial work of the other thread. Timings are not the point; sample counts at a
fixed rate are CPU time.

  /usr/bin/python3 tests/benchmark/phase_samples.py --runout build/src/runout [--shape bspline2]

Needs `perf` (Debian package linux-perf) and permission to record (root, or
kernel.perf_event_paranoid <= 1). Standard library only. Nothing here is asserted.
"""
import argparse
import collections
import os
import subprocess
import sys
import tempfile

# Functions of the step (core::Simulation and the transfer kernels), innermost first: a sample is
# counted to the first of these found in its call chain (the outlined OpenMP regions carry the
# name of the function they came from).
PHASES = ["points_to_grid", "momentum_to_grid", "grid_to_points", "velocity_gradient", "update_stress",
          "commit_new_state", "PointBins::build", "reorder_points", "Boundaries::fold",
          "compute_grid_velocities", "point_kinetic_energy", "transfer_to_grid", "transfer_to_points",
          "check_new_state"]
PEER_PROBLEM = ["--set", "step.height_m=0.4", "--set", "step.aspect_ratio=2", "--set", "step.domain_length_m=1.0",
                "--set", "grid.seeding=lattice", "--set", "grid.cell_size_m=0.004"]


def record(runout, shape, threads, end_time, folder):
    data = os.path.join(folder, f"perf_{threads}.data")
    out = os.path.join(folder, f"run_{threads}")
    subprocess.run(["perf", "record", "-q", "--call-graph", "dwarf,16384", "-F", "1500", "-o", data,
                    runout, "run", "sites/step_collapse", "-o", out, "-q", *PEER_PROBLEM,
                    "--set", f"grid.shape_function={shape}", "--set", f"solver.threads={threads}",
                    "--set", "output.vtk=false", "--set", "output.summary_png=false",
                    "--set", "output.checkpoint_interval_s=0", "--set", f"solver.end_time_s={end_time}"],
                   check=True, stdout=subprocess.DEVNULL)
    script = subprocess.run(["perf", "script", "-i", data, "-F", "tid,ip,sym"], check=True,
                            capture_output=True, text=True).stdout
    os.remove(data)
    return script


def samples_of(script):
    """(thread id, call chain innermost first) of every sample."""
    samples, current = [], None
    for line in script.splitlines():
        if not line.strip():
            continue
        if not line.startswith("\t"):
            current = (int(line.split()[0]), [])
            samples.append(current)
        else:
            parts = line.strip().split(None, 1)
            current[1].append(parts[1] if len(parts) > 1 else "?")
    return samples


def account(samples):
    """{thread: Counter{(phase, 'work' or 'spin'): samples}}, threads numbered 0, 1, ... by id."""
    by_thread = collections.defaultdict(collections.Counter)
    for tid, chain in samples:
        phase = next((p for frame in chain for p in PHASES if p in frame), None)
        if phase is None and not any("Simulation::step" in frame for frame in chain):
            phase = "outside the step" if chain and "[unknown]" not in chain[0] else "waiting for a region"
        phase = phase or "other"
        kind = "spin" if chain and "[unknown]" in chain[0] else "work"  # libgomp has no symbols here
        by_thread[tid][(phase, kind)] += 1
    return [by_thread[t] for t in sorted(by_thread) if sum(by_thread[t].values()) > 100]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runout", default="build/src/runout")
    parser.add_argument("--shape", default="bspline2", choices=["linear", "bspline2"])
    parser.add_argument("--end-time", type=float, default=0.04, help="s of the collapse after release")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        one = account(samples_of(record(args.runout, args.shape, 1, args.end_time, folder)))
        two = account(samples_of(record(args.runout, args.shape, 2, args.end_time, folder)))
    rows = PHASES + ["other"]
    print(f"shape {args.shape}; CPU samples at 1500 Hz over the same steps")
    print(f"{'phase':26s} {'1 thread':>9s} {'2: first':>9s} {'2: second':>10s} {'2: spin':>8s} {'work 2/1':>9s}")
    for phase in rows:
        w1 = sum(t[(phase, "work")] for t in one)
        w2 = [t[(phase, "work")] for t in two] + [0, 0]
        spin = sum(t[(phase, "spin")] for t in two)
        if w1 + sum(w2) < 50:
            continue
        print(f"{phase:26s} {w1:9d} {w2[0]:9d} {w2[1]:10d} {spin:8d} {sum(w2[:2]) / max(w1, 1):9.2f}")
    waiting = sum(t[("waiting for a region", "spin")] + t[("waiting for a region", "work")] for t in two)
    print(f"{'second thread idle':26s} {'':9s} {'':9s} {waiting:10d}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
