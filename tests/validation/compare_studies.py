"""What a change of the code moved: the cases two study outputs share, side by side.

    /usr/bin/python3 tests/validation/compare_studies.py BEFORE AFTER [--group NAME] [--other-settings]

BEFORE and AFTER are `runout study` output folders (each with cases/CASE/metrics.json). For every
case that finished in both, prints a Markdown table of dL, H_fin, the 99 %-mass front, t_fin (as
metrics.json holds them), the volume change and the steps, before and after, with the relative
differences; then the largest and the median |difference| of each. Cases whose configuration hash
differs are named and left out: they are different inputs, not the same case run by other code;
with --other-settings they are compared too (a study run again with a `--set`, to measure what
the setting moves).
"""
import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_frames import metrics_of  # noqa: E402

QUANTITIES = [("delta_L_m", "dL (m)"), ("H_fin_m", "H_fin (m)"), ("front_mass99_m", "99 %-mass front (m)"),
              ("t_fin_s", "t_fin (s)")]


def finished_cases(study, group):
    folder = os.path.join(study, "cases")
    cases = {}
    for name in sorted(os.listdir(folder)):
        if group and not name.startswith(group + "_"):
            continue
        path = os.path.join(folder, name, "metrics.json")
        if os.path.exists(path):
            cases[name] = metrics_of(os.path.join(folder, name))
    return cases


def shown(value):
    return "-" if value is None else f"{value:.4g}"


def relative(after, before):
    return (after - before) / abs(before) if before else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--group", help="only the cases of this study group")
    parser.add_argument("--other-settings", action="store_true",
                        help="compare cases of the same name whose settings (configuration hash) differ")
    args = parser.parse_args()
    before, after = finished_cases(args.before, args.group), finished_cases(args.after, args.group)
    shared = [name for name in before if name in after]
    if not shared:
        raise SystemExit(f"no finished case is in both {args.before} and {args.after}")
    header = ["case"]
    for _, label in QUANTITIES:
        header += [label + " before", "after", "diff"]
    header += ["volume change before", "after", "steps before", "after"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    differences = {key: [] for key, _ in QUANTITIES}
    for name in shared:
        b, a = before[name], after[name]
        if b["provenance"]["config_hash"] != a["provenance"]["config_hash"] and not args.other_settings:
            print(f"(left out: {name}, its configuration hash differs)", file=sys.stderr)
            continue
        row = [name]
        for key, _ in QUANTITIES:
            if b[key] is None or a[key] is None:  # t_fin of a front that never stopped: null
                row += [shown(b[key]), shown(a[key]), "-"]
                continue
            d = relative(a[key], b[key])
            differences[key].append(abs(d))
            row += [shown(b[key]), shown(a[key]), f"{100 * d:+.2f} %"]
        row += [f"{100 * b['volume_relative_change']:+.2f} %", f"{100 * a['volume_relative_change']:+.2f} %",
                str(b["n_steps"]), str(a["n_steps"])]
        print("| " + " | ".join(row) + " |")
    print()
    for key, label in QUANTITIES:
        values = differences[key]
        if values:
            print(f"- {label}: median |difference| {100 * statistics.median(values):.2f} %, "
                  f"largest {100 * max(values):.2f} % over {len(values)} cases")


if __name__ == "__main__":
    main()
