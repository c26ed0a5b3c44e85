#!/usr/bin/env bash
# Every performance figure, side by side with SciPy in one run, printed and written with the
# machine it ran on to bench/RESULTS.md (the project's one current table):
#   bash bench/run.sh [BUILD_DIR]     (default build/, configured with -DCMAKE_BUILD_TYPE=Release)
# Needs python3-scipy (Debian) for /usr/bin/python3. bench_core is single-threaded but for its
# "sorted threads" line, like SciPy (lavapipe and bspline sample use every core). BILLION=1 adds a 1e9-sample float32 stream. BASELINE=DIR (another build,
# of an older commit) runs the Vulkan and batch benchmarks of both, alternating, the older's
# lines marked "baseline |".
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
results() {  # the figures of the log in $1 as bench/RESULTS.md
  {
    echo "# Performance"
    echo
    echo "Written by \`bash bench/run.sh\` on $(date -u +%Y-%m-%d); every figure is the best of alternated rounds."
    echo
    echo "Machine: $(nproc) cores of $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem:/ {print $2}') GiB, Linux $(uname -r)."
    echo
    echo '```'
    sed -n '/^== best of/,$p' "$1" | grep -v '^== round'
    echo '```'
  } > "$here/RESULTS.md"
}
if [ -z "${BSPLINE_BENCH_INNER:-}" ]; then
  BSPLINE_BENCH_INNER=1 bash "$0" "$@" | tee "$work/log"
  results "$work/log"
  echo "== written to $here/RESULTS.md"
  exit 0
fi
# Older OpenBLAS needs these on some processors; they slow a current one: unset for the
# SciPy timings only, and keep BLAS to one thread like our side.
py() { env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 /usr/bin/python3 "$@"; }
e2e_run() {  # wall seconds of one end-to-end job $1 (below), its output removed first
  local out="$work/$1.f32" start end
  local sample=("$build/host/bspline" sample "$work/pts.npy" --count 10000000 -o "$out")
  rm -f "$out"  # replacing a file would add its unlinking to the run that replaces it
  start=$(date +%s.%N)
  case $1 in
    cpu) "${sample[@]}" --device cpu ;;
    one) "${sample[@]}" --device cpu --threads 1 ;;
    auto) "${sample[@]}" --device auto ;;
    gpu32) "${sample[@]}" --device gpu --precision f32 ;;
    gpu64) "${sample[@]}" --device gpu --precision f64 ;;
    scipy) py "$here/scipy_bench.py" --job "$work/pts.npy" 10000000 "$out" ;;
  esac >/dev/null
  end=$(date +%s.%N)
  echo "$start $end" | awk '{print $2 - $1}'
}

device_bench() {  # bench/$1 with the rest as arguments; with BASELINE, both builds alternating
  local program=$1
  shift
  if [ -z "${BASELINE:-}" ]; then
    "$build/bench/$program" "$@"
    return
  fi
  for round in 1 2; do
    "$BASELINE/bench/$program" "$@" | sed 's/^/baseline | /'
    "$build/bench/$program" "$@" | sed 's/^/this     | /'
  done
}

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(uname -r)"
# The host throttles shared VMs for seconds at a time: the two sides alternate for ROUNDS rounds
# (default 3), and each figure is the side's best, so neither is timed only in a slow phase.
rounds=${ROUNDS:-3}
for round in $(seq "$rounds"); do
  echo "== round $round of $rounds: bspline core (bench_core)"
  "$build/bench/bench_core" 1000000 | tee -a "$work/ours.txt"
  echo "== round $round of $rounds: SciPy"
  py "$here/scipy_bench.py" 1000000 | tee -a "$work/theirs.txt"
done
echo "== best of $rounds rounds each, and the ratios"
awk '
  FNR == 1 { side++ }
  function keep(name, value) { if (!((side, name) in best) || value < best[side, name]) best[side, name] = value }
  side == 1 && /^thomas /      { keep("thomas", $2) }
  side == 1 && /^fit /         { keep("fit", $2) }
  side == 1 && /^fits /        { keep("linear", $4); keep("quintic", $10); keep("septic", $15); keep("periodic", $20) }
  side == 1 && /^write bound/  { keep("bound", $3) }
  side == 1 && /^sorted eval/  { keep("sorted", $3); variant = $NF; sub(/\)$/, "", variant) }
  side == 1 && /^sorted others/ { keep("spatial", $7); keep("fifth", $17) }
  side == 1 && /^sorted threads/ { keep("threads", $3); threads = $7; sub(/^\(/, "", threads) }
  side == 1 && /^calculus/     { keep("not_a_knot", $4); keep("integral", $9); keep("roots", $15) }
  /^random eval/               { count = $7; gsub(/[^0-9]/, "", count); keep("random", $3 / count) }
  side == 2 && /^make_interp/  { keep("fit", $2) }
  side == 2 && /^CubicSpline/  { keep("cubic", $2) }
  side == 2 && /^sorted eval/  { keep("sorted", $3) }
  END {
    thomas = best[1, "thomas"]
    printf "fit          %.4f s   make_interp_spline %.4f s (%.1fx)   CubicSpline %.4f s (%.1fx)\n",
      best[1, "fit"], best[2, "fit"], best[2, "fit"] / best[1, "fit"], best[2, "cubic"], best[2, "cubic"] / best[1, "fit"]
    printf "fit / Thomas Thomas algorithm %.4f s: natural cubic %.2fx (target <= 2x)   degree 1 %.2fx   degree 5 %.2fx   degree 7 %.2fx   periodic cubic %.2fx\n",
      thomas, best[1, "fit"] / thomas, best[1, "linear"] / thomas, best[1, "quintic"] / thomas,
      best[1, "septic"] / thomas, best[1, "periodic"] / thomas
    printf "sorted eval  %.4f s   BSpline %.4f s (%.1fx)   (1e7 samples, one thread, vectors: %s)\n",
      best[1, "sorted"], best[2, "sorted"], best[2, "sorted"] / best[1, "sorted"], variant
    bound = best[1, "bound"]
    printf "write bound  %.4f s to store 1e7 doubles: cubic d = 1 at %.0f%% of it (target >= 40%%)   d = 3 %.0f%% of 3x it   degree 5 %.0f%%\n",
      bound, 100 * bound / best[1, "sorted"], 300 * bound / best[1, "spatial"], 100 * bound / best[1, "fifth"]
    printf "all threads  %.4f s on %s threads: %.2fx one thread (target >= 1.8x on 2 cores), the same bits\n",
      best[1, "threads"], threads, best[1, "sorted"] / best[1, "threads"]
    printf "random eval  %.3g s a sample   BSpline %.3g s a sample (%.0fx)\n",
      best[1, "random"], best[2, "random"], best[2, "random"] / best[1, "random"]
    printf "calculus     not-a-knot fit %.4f s (%.2fx natural)   integral over the domain %.4f s (%.2fx the fit)   roots %.4f s (%.2fx the fit)\n",
      best[1, "not_a_knot"], best[1, "not_a_knot"] / best[1, "fit"], best[1, "integral"],
      best[1, "integral"] / best[1, "fit"], best[1, "roots"], best[1, "roots"] / best[1, "fit"]
  }' "$work/ours.txt" "$work/theirs.txt"

echo "== Vulkan (bench_vulkan, on the device --device auto picks; VK_DRIVER_FILES selects lavapipe)"
device_bench bench_vulkan 100000000 ${BILLION:+--billion}

echo "== batches (bench_batch: 1e4 curves x 1e3 samples in one dispatch, and the batch's CPU fit)"
device_bench bench_batch

echo "== Python: bspline_vk against SciPy in one process (bench/python_bench.py)"
if [ -d "$build/python/bspline_vk" ]; then
  PYTHONPATH="$build/python" py "$here/python_bench.py" "$rounds"
else
  echo "skipped: $build has no Python module (see the configure step's bspline_vk line)"
fi

echo "== end to end: 10,000,000 samples of an m = 1e6 natural cubic to .f32"
py "$here/scipy_bench.py" --points 1000000 "$work/pts.npy"
# The jobs alternate, round by round, each keeping its best time.
declare -A e2e_best
for round in $(seq "$rounds"); do
  for job in cpu one auto gpu32 gpu64 scipy; do
    time=$(e2e_run "$job")
    e2e_best[$job]=$(echo "$time ${e2e_best[$job]:-}" | awk '{print ($2 == "" || $1 < $2) ? $1 : $2}')
  done
done
ours=${e2e_best[cpu]} one=${e2e_best[one]} auto=${e2e_best[auto]}
gpu32=${e2e_best[gpu32]} gpu64=${e2e_best[gpu64]} theirs=${e2e_best[scipy]}
echo "bspline sample   ${ours} s (--device cpu), ${one} s (--device cpu --threads 1), ${auto} s (--device auto), ${gpu32} s (--device gpu --precision f32), ${gpu64} s (--device gpu --precision f64)"
echo "SciPy job        ${theirs} s   (python3 start-up, np.load, make_interp_spline, evaluate, tofile)"
echo "speed-up         $(echo "$ours $one $auto $gpu32 $gpu64 $theirs" | awk '{printf "%.2fx cpu (target >= 10x), %.2fx cpu on 1 thread, %.2fx auto, %.2fx gpu f32, %.2fx gpu f64", $6 / $1, $6 / $2, $6 / $3, $6 / $4, $6 / $5}')"
if cmp -s "$work/cpu.f32" "$work/scipy.f32"; then
  echo "outputs          identical, bit for bit"
else
  py -c "import numpy as np, sys; a = np.fromfile(sys.argv[1], np.float32); b = np.fromfile(sys.argv[2], np.float32); print('outputs          max |difference| =', float(np.abs(a.astype(float) - b).max()))" "$work/cpu.f32" "$work/scipy.f32"
fi
