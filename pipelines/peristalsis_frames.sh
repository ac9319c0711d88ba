#!/bin/sh
# Renders the mid-plane frames nearest the six stages of the paper's Figure 7 (Example 1) with
# peristalsis_frame.gp, all with one colour range (the largest speed over the chosen frames) so
# the stages can be compared. Stages later than the run's last frame are skipped.
# Usage: peristalsis_frames.sh RUN_DIR OUT_DIR
#   reads RUN_DIR/midplane_frames.csv ("step,t_s,file"; file relative to RUN_DIR unless absolute)
#   writes OUT_DIR/stage_<k>_<name>.png
set -eu
if [ $# -ne 2 ]; then
  echo "usage: $0 RUN_DIR OUT_DIR" >&2
  exit 2
fi
run=$1
out=$2
list=$run/midplane_frames.csv
if [ ! -r "$list" ]; then
  echo "$list: cannot read" >&2
  exit 1
fi
gp=$(cd "$(dirname "$0")" && pwd)/peristalsis_frame.gp
mkdir -p "$out"

# Figure 7's stages: k|t [s]|file name|caption. The times follow the window reading of Table 2
# (data/activation_table2.json): each plane's contraction peaks at the middle of its window,
# t_avg = (t_a + t_b) / 2 = 0.25 (p + 1) s for plane p; the pylorus (plane 12) is closed from 1 s.
stages='1|1.0|pylorus_closed|Pylorus closed
2|1.5|body_begins|Contraction begins in the body (plane 5 at its peak)
3|2.0|continues|Contraction continues (plane 7)
4|2.4|midsection|Contraction at the mid-section (planes 8-9)
5|3.0|near_pylorus|Contraction near the pylorus (plane 11)
6|3.75|ended|Contraction ended'

# One line per stage kept: k, name, caption, t of the nearest frame, its file (tab-separated).
picks=$(printf '%s\n' "$stages" | awk -F'|' -v list="$list" -v run="$run" '
  function abs(x) { return x < 0 ? -x : x }
  BEGIN {
    if ((getline header < list) <= 0) { print list ": empty" > "/dev/stderr"; exit 1 }
    sub(/\r$/, "", header)
    nh = split(header, h, ",")
    for (i = 1; i <= nh; i++) col[h[i]] = i
    if (!("t_s" in col) || !("file" in col)) { print list ": needs columns t_s and file" > "/dev/stderr"; exit 1 }
    while ((getline line < list) > 0) {
      sub(/\r$/, "", line)
      if (line == "") continue
      split(line, f, ",")
      n++
      t[n] = f[col["t_s"]] + 0
      file[n] = f[col["file"]] ~ /^\// ? f[col["file"]] : run "/" f[col["file"]]
      if (n == 1 || t[n] > last) last = t[n]
    }
    if (n == 0) { print list ": lists no frames" > "/dev/stderr"; exit 1 }
  }
  $2 + 0 <= last {
    best = 1
    for (i = 2; i <= n; i++) if (abs(t[i] - $2) < abs(t[best] - $2)) best = i
    printf "%s\t%s\t%s\t%s\t%s\n", $1, $3, $4, t[best], file[best]
  }')
if [ -z "$picks" ]; then
  echo "$list: the last frame is before t = 1.0 s, the first stage" >&2
  exit 1
fi

# The largest speed (column 5 of the fluid samples; wall lines have 2 columns) [m/s].
vmax=$(printf '%s\n' "$picks" | awk -F'\t' '{ print $5 }' | while IFS= read -r f; do cat "$f"; done |
  awk '!/^#/ && NF >= 5 && $5 + 0 > m { m = $5 + 0 } END { printf "%.9g\n", m }')

tab=$(printf '\t')
printf '%s\n' "$picks" | while IFS=$tab read -r k name caption t file; do
  png=$out/stage_${k}_${name}.png
  gnuplot -e "dat='$file'; png='$png.tmp'; title='Stage $k: $caption, t = $t s'; vmax=$vmax" "$gp"
  mv "$png.tmp" "$png"
  echo "$png"
done
