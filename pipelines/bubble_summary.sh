#!/bin/sh
# Prints one line per rising-bubble run folder (gisim run of data/cases/rising_bubble*.json):
# wall time, steps, cell-steps/s and peak memory from run_summary.json; the bubble's centroid
# height and rise velocity at t = 0.5 and 1 s and its volume change from diagnostics.csv; at
# 64^3 and 128^3, whether the centroid and rise velocity at t = 0.5 agree with Basilisk's on
# the same grid (the runs on this machine: 0.0284 m and 0.395 m/s at 64^3, 0.0303 m and
# 0.400 m/s at 128^3) within 2% of the rise from y = -0.1 (0.0026 m) and 3% of the velocity.
# Usage: bubble_summary.sh RUN_DIR...
set -eu
for run in "$@"; do
  summary="$run/run_summary.json"
  csv="$run/diagnostics.csv"
  if [ ! -f "$summary" ] || [ ! -f "$csv" ]; then
    echo "bubble_summary: $run: no run_summary.json or diagnostics.csv (did the run finish?)" >&2
    exit 1
  fi
  value() { sed -n "s/^ *\"$1\": *\([-0-9.eE+]*\),*$/\1/p" "$summary" | head -n 1; }
  wall=$(value wall_s)
  steps=$(value steps)
  rate=$(value cell_steps_per_s)
  rss=$(value peak_rss_bytes)
  threads=$(value threads)
  cells=$(value cells)
  awk -F, -v run="$run" -v wall="$wall" -v steps="$steps" -v rate="$rate" -v rss="$rss" -v threads="$threads" \
      -v cells="$cells" '
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    {
      t[NR] = $col["t_s"]; y[NR] = $col["inside_centroid_y_m"]; v[NR] = $col["inside_volume_m3"]; last = NR
    }
    # Centroid at time T by linear interpolation, rise velocity by the slope over the rows
    # within 0.02 s of T (a few steps either side).
    function at(T,   i) { for (i = 3; i <= last; ++i) if (t[i] >= T) return y[i-1] + (y[i] - y[i-1]) * (T - t[i-1]) / (t[i] - t[i-1]); return y[last] }
    function rise(T,   i, lo, hi) {
      lo = 2; hi = last
      for (i = 2; i <= last; ++i) { if (t[i] <= T - 0.02) lo = i; if (t[i] >= T + 0.02 && hi == last) hi = i }
      if (T >= t[last]) { hi = last }
      return (y[hi] - y[lo]) / (t[hi] - t[lo])
    }
    END {
      printf "%s: %d^3, %d thread(s): %d steps to t = %.3g s, wall %.1f s, %.3g cell-steps/s, peak RSS %.0f MiB; ", \
        run, cells ^ (1 / 3) + 0.5, threads, steps, t[last], wall, rate, rss / 1048576
      if (t[last] >= 1 - 1e-9)
        printf "centroid y %.4f m at t = 0.5, %.4f m at t = 1; rise velocity %.3f and %.3f m/s; ", at(0.5), at(1.0), rise(0.5), rise(1.0)
      else if (t[last] >= 0.5 - 1e-9)
        printf "centroid y %.4f m at t = 0.5; rise velocity %.3f m/s; ", at(0.5), rise(0.5)
      printf "gas volume change %+.4f%%\n", 100 * (v[last] / v[2] - 1)
      n = int(cells ^ (1 / 3) + 0.5)
      if (n == 64) { y_ref = 0.0284; u_ref = 0.395 } else if (n == 128) { y_ref = 0.0303; u_ref = 0.400 } else exit
      if (t[last] < 0.5) { print "  against Basilisk: NOT JUDGED (the run ends before t = 0.5)"; exit }
      dy = at(0.5) - y_ref; du = rise(0.5) / u_ref - 1
      ok = (dy < 0.0026 && dy > -0.0026 && du < 0.03 && du > -0.03)
      printf "  against Basilisk at %d^3, t = 0.5: centroid %+.4f m (2%% of the rise: 0.0026), rise velocity %+.1f%% (3%%): %s\n", \
        n, dy, 100 * du, ok ? "PASS" : "FAIL"
    }' "$csv"
done
