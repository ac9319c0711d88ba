#!/usr/bin/env bash
# Runs every gisim fuzz target for a fixed number of executions and prints, per target, the
# executions, exec/s, libFuzzer's coverage (cov: edges, ft: features) and the findings.
#   run_fuzzers.sh BIN_DIR OUT_DIR [TARGET...]
# FUZZ_RUNS, when set, replaces every target's own execution count (the table below).
# Each target starts afresh from its committed seeds (tests/fuzz/corpus/<name>, read only), so
# runs are comparable, and grows a working corpus in OUT_DIR/corpus/<name>; a crashing input is
# saved as OUT_DIR/artifacts/<name>/crash-* (or leak-, timeout-, oom-). Exits 1 when any target
# finds something, after running them all.
set -u
bin_dir=$1 out_dir=$2
shift 2
seeds_dir=$(cd "$(dirname "$0")" && pwd)/corpus

# name:max_len:runs. max_len in bytes (the fluid checkpoint of the target's grid is 50,784);
# the .msh reader starts Gmsh only for inputs our own pre-check accepts (about 400 inputs/s on a
# loaded 2-core machine, against 10/s when every input reached Gmsh).
all_targets="case:4096:20000 geometry_params:8192:20000 planes_file:16384:20000 fiber_json:8192:20000
msh:8192:20000 fiber_mesh:8192:20000 checkpoint:65536:20000 structure_checkpoint:4096:20000"
selected=${*:-}

mkdir -p "$out_dir/tmp"
# The file readers' scratch files go here, not into the system's /tmp.
export TMPDIR=$out_dir/tmp
export LSAN_OPTIONS=suppressions=$(dirname "$seeds_dir")/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}
failed=0
printf '%-22s %10s %8s %7s %7s  %s\n' target executions exec/s cov ft findings
for entry in $all_targets; do
  IFS=: read -r name max_len runs <<<"$entry"
  runs=${FUZZ_RUNS:-$runs}
  if [ -n "$selected" ] && ! [[ " $selected " == *" $name "* ]]; then continue; fi
  corpus=$out_dir/corpus/$name artifacts=$out_dir/artifacts/$name/ log=$out_dir/$name.log
  rm -rf "$corpus" "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  # Gmsh and VTK are built without frame pointers: only the slow unwinder reaches their frames,
  # which the leak suppressions name.
  asan=${ASAN_OPTIONS:-}
  case $name in msh | fiber_mesh) asan=fast_unwind_on_malloc=0${asan:+:$asan} ;; esac
  ASAN_OPTIONS=$asan "$bin_dir/fuzz_$name" -runs="$runs" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" "$seeds_dir/$name" >"$log" 2>&1
  rc=$?
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  findings=$(cd "$artifacts" && ls 2>/dev/null | tr '\n' ' ')
  if [ $rc -ne 0 ]; then
    failed=1
    findings="${findings:-none saved} (exit $rc; see $log)"
  fi
  printf '%-22s %10s %8s %7s %7s  %s\n' "$name" "${executions:-?}" "${speed:-?}" "${cov:-?}" "${ft:-?}" \
    "${findings:-none}"
done
exit $failed
