#!/bin/bash
# Rerun the CB-Geo MPM peer benchmark (2-D sand column, 20,000 points, 250 x 110 quad4 cells,
# dt = 1.3e-5 s) on 1 and 2 OpenMP threads and print ms/step and peak RSS.
# Usage: measure_peer.sh [REPS=3] [THREADS="1 2"]
# Per step is given two ways: (a) CB-Geo's own "Explicit USF solver duration" for the 1,000-step
# run / 1000 (main loop only, set-up excluded; includes the step-0 HDF5 write), and
# (b) the difference of those solver durations, (T1000 - T100) / 900, which also cancels the
# step-0 write. Peak RSS ("Maximum resident set size" of /usr/bin/time -v) is from the 1,000-step run.
set -euo pipefail
PEER=${PEER:-/work/peer}   # where CB-Geo is built (PEER/build/mpm) and cases go
MPM=$PEER/build/mpm
REPS=${1:-3}
THREADS=${2:-"1 2"}
OUT=$PEER/runs/$(date +%Y%m%d-%H%M%S)
mkdir -p "$OUT"
for n in 100 1000; do
  [ -f "$PEER/cases/steps$n/mpm.json" ] || /usr/bin/python3 "$(dirname "$0")/cbgeo_input.py" "$PEER/cases/steps$n" "$n" 1.3e-5 >/dev/null
done
export OMP_SCHEDULE="static,4"   # CB-Geo's README setting; its loops use schedule(runtime)
echo "uptime before: $(uptime)" | tee "$OUT/uptime.txt"
for t in $THREADS; do
  for r in $(seq 1 "$REPS"); do
    for n in 1000 100; do
      tag="t${t}_n${n}_r${r}"
      ( cd "$PEER/cases/steps$n" && OMP_NUM_THREADS=$t /usr/bin/time -v "$MPM" -f "$PEER/cases/steps$n/" -i mpm.json -p "$t" \
          > "$OUT/$tag.log" 2> "$OUT/$tag.time" )
      solver_ms=$(grep -o "solver duration: [0-9]*" "$OUT/$tag.log" | awk '{print $3}')
      rss_kb=$(grep "Maximum resident set size" "$OUT/$tag.time" | awk '{print $NF}')
      wall=$(grep "Elapsed (wall clock)" "$OUT/$tag.time" | awk '{print $NF}')
      user=$(grep "User time" "$OUT/$tag.time" | awk '{print $NF}')
      sys=$(grep "System time" "$OUT/$tag.time" | awk '{print $NF}')
      echo "$t $n $r $solver_ms $rss_kb $wall $user $sys $(cut -d, -f3- /proc/loadavg 2>/dev/null | awk '{print $1}' || true)" >> "$OUT/raw.txt"
      echo "threads=$t steps=$n rep=$r solver_ms=$solver_ms rss_kB=$rss_kb wall=$wall user=$user sys=$sys load1=$(awk '{print $1}' /proc/loadavg)"
    done
  done
done
echo "uptime after: $(uptime)" | tee -a "$OUT/uptime.txt"
/usr/bin/python3 - "$OUT/raw.txt" <<'PY'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1])]
by = {}
for r in rows:
    t, n, rep, ms, rss = int(r[0]), int(r[1]), int(r[2]), float(r[3]), int(r[4])
    by.setdefault(t, {}).setdefault(rep, {})[n] = (ms, rss)
print("\nthreads | ms/step (a) T1000/1000 median [min-max] | ms/step (b) (T1000-T100)/900 median [min-max] | point-updates/s (b) | peak RSS MiB (1000 steps) median [min-max]")
for t in sorted(by):
    a = [by[t][k][1000][0] / 1000 for k in by[t] if 1000 in by[t][k]]
    b = [(by[t][k][1000][0] - by[t][k][100][0]) / 900 for k in by[t] if 1000 in by[t][k] and 100 in by[t][k]]
    m = [by[t][k][1000][1] / 1024 for k in by[t] if 1000 in by[t][k]]
    print(f"{t} | {st.median(a):.2f} [{min(a):.2f}-{max(a):.2f}] | {st.median(b):.2f} [{min(b):.2f}-{max(b):.2f}] | "
          f"{20000 / (st.median(b) / 1000):.3g} | {st.median(m):.0f} [{min(m):.0f}-{max(m):.0f}]")
PY
echo "raw: $OUT/raw.txt"
