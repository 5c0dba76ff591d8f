#!/usr/bin/env bash
# Builds the libFuzzer targets of the model readers with Clang (ASan + UBSan) and runs each from
# test/fuzz/corpus: by default FUZZ_RUNS (250000, about 50 s each on this machine) inputs from the fixed seed
# FUZZ_SEED (1), so that a CI run is reproducible and a red one can be replayed; FUZZ_SECONDS=N runs for N
# seconds from a random seed instead (longer fuzzing campaigns). A crash, sanitizer report, leak, timeout or
# out-of-memory stops the run with a non-zero status; the input is saved as BUILD_DIR/<target>-crash-*
# (copy it into test/fuzz/corpus as crash-<what>.vtk/.vtu, where the test suite reads it in every build).
# First every corpus input is replayed once (deterministic: any failure fails the script). Then the exploration;
# its failures fail the script too unless FUZZ_STRICT=0 (CI's setting: the path a fuzzer takes depends on the
# build's paths and strings, so a run that passed here can find something new on another machine; then the
# input is saved and reported, and belongs in the corpus with its fix).
# Usage: scripts/run-fuzzers.sh [BUILD_DIR]   (default build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-fuzz}
if [[ -n "${FUZZ_SECONDS:-}" ]]; then
  budget=(-max_total_time="$FUZZ_SECONDS")
  what="$FUZZ_SECONDS s"
else
  budget=(-runs="${FUZZ_RUNS:-250000}" -seed="${FUZZ_SEED:-1}")
  what="${FUZZ_RUNS:-250000} inputs from seed ${FUZZ_SEED:-1}"
fi
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
fi
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDBM_BUILD_FUZZERS=ON \
  -DBUILD_TESTING=OFF -DDBM_BUILD_EXAMPLES=OFF -DDBM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build_dir" -j"${JOBS:-2}" --target fuzz_BiomechanicalModelFileReader fuzz_VTKUnstructuredGridMeshIO
for target in fuzz_BiomechanicalModelFileReader fuzz_VTKUnstructuredGridMeshIO; do
  corpus="$build_dir/corpus-$target"
  rm -rf "$corpus"
  mkdir -p "$corpus"
  cp test/fuzz/corpus/* "$corpus/"
  echo "run-fuzzers: $target, $what"
  log="$build_dir/$target.log"
  # -detect_leaks=0: VTK 9.1's XML reader leaks its cell-types array (about 400 bytes) whenever it fails inside
  # that array (vtkXMLUnstructuredGridReader.cxx:287, e.g. a malformed InformationKey), which screening cannot
  # rule out short of re-implementing VTK's XML reader. The module's own leaks are checked by the sanitizer
  # test suite, which reads every file of test/fuzz/corpus with LeakSanitizer on.
  options=(-timeout=10 -rss_limit_mb=2048 -max_len=8192 -detect_leaks=0 -dict=test/fuzz/vtk.dict
    -artifact_prefix="$build_dir/$target-" -print_final_stats=1)
  status=0
  ASAN_OPTIONS=detect_leaks=0 "$build_dir/test/fuzz/$target" -runs=0 "${options[@]}" "$corpus" >"$log" 2>&1 || status=$?
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log"
    echo "run-fuzzers: $target fails on an input of test/fuzz/corpus (status $status)"
    exit 1
  fi
  echo "run-fuzzers: $target replayed the $(ls test/fuzz/corpus | wc -l) corpus inputs"
  ASAN_OPTIONS=detect_leaks=0 "$build_dir/test/fuzz/$target" "${budget[@]}" "${options[@]}" "$corpus" >"$log" 2>&1 ||
    status=$?
  grep -v -E "^#[0-9]+[[:space:]]+(NEW|REDUCE|pulse)" "$log" | tail -n 60
  if [ "$status" -ne 0 ]; then
    echo "run-fuzzers: $target found a defect (status $status; input in $build_dir/$target-*)"
    if [ "${FUZZ_STRICT:-1}" != 0 ]; then
      exit 1
    fi
    found=1
  fi
done
if [ "${found:-0}" = 1 ]; then
  echo "run-fuzzers: the exploration found a defect (above); FUZZ_STRICT=0, so not a failure"
else
  echo "run-fuzzers: no defect found"
fi
