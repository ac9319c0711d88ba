#!/bin/sh
# Renders the stomach wall coloured by the fiber rest length lambda (the contracting ring) at
# the structure frames nearest the given times, with peristalsis_wall.gp: one fixed view, one
# box and one colour range (lambda 0.5..1) for all, so the pictures can be compared. Times later
# than the run's last structure frame are skipped.
# Usage: peristalsis_wall.sh GISIM RUN_DIR OUT_DIR [T ...]   (default T: 1.5 2.25 3.0 [s])
#   reads RUN_DIR/structure.pvd and its structure_NNNNNN.vtu (through `gisim wall-view`)
#   writes OUT_DIR/wall_lambda_t<T>.png
set -eu
if [ $# -lt 3 ]; then
  echo "usage: $0 GISIM RUN_DIR OUT_DIR [T ...]" >&2
  exit 2
fi
gisim=$1
run=$2
out=$3
shift 3
[ $# -gt 0 ] || set -- 1.5 2.25 3.0
pvd=$run/structure.pvd
if [ ! -r "$pvd" ]; then
  echo "$pvd: cannot read" >&2
  exit 1
fi
gp=$(cd "$(dirname "$0")" && pwd)/peristalsis_wall.gp
mkdir -p "$out"
last=$(sed -n 's/.*timestep="\([^"]*\)".*/\1/p' "$pvd" | sort -g | tail -n 1)
if [ -z "$last" ]; then
  echo "$pvd: lists no structure frame" >&2
  exit 1
fi

# The frames' data first, so that one box (over all of them) fixes the axes.
tmp=$(mktemp -d "$out/.wall.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
kept=""
for t in "$@"; do
  if awk -v t="$t" -v last="$last" 'BEGIN { exit !(t + 0 > last + 0) }'; then
    echo "peristalsis_wall.sh: t = $t s is after the last structure frame (t = $last s); skipped" >&2
    continue
  fi
  "$gisim" wall-view "$run" --time "$t" --out "$tmp/$t.dat" > /dev/null
  kept="$kept $t"
done
if [ -z "$kept" ]; then
  echo "$pvd: the last frame (t = $last s) is before every requested time" >&2
  exit 1
fi
box=$(cat "$tmp"/*.dat | awk '!/^#/ && NF == 4 {
    for (k = 1; k <= 3; k++) {
      if (n == 0 || $k < lo[k]) lo[k] = $k
      if (n == 0 || $k > hi[k]) hi[k] = $k
    }
    n++
  } END { printf "%.9g %.9g %.9g %.9g %.9g %.9g\n", lo[1], hi[1], lo[2], hi[2], lo[3], hi[3] }')

for t in $kept; do
  frame_t=$(sed -n 's/^# time_s //p' "$tmp/$t.dat")
  png=$out/wall_lambda_t$(printf '%.2f' "$t").png
  title=$(printf 'Stomach wall coloured by the fiber rest length, t = %.3f s' "$frame_t")
  gnuplot -e "dat='$tmp/$t.dat'; png='$png.tmp'; title='$title'; box='$box'" "$gp"
  mv "$png.tmp" "$png"
  echo "$png"
done
