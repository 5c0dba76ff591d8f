#!/usr/bin/env bash
# Builds and tests the module in ITK's two module modes, which CI cannot do (ITK's source is not in Debian's
# archive, and it takes about 25 minutes on 2 cores):
#   external  the module configured against an ITK build tree (-DITK_DIR), through ITK's ITKModuleExternal.cmake;
#   in-tree   the module copied into ITK's Modules/External and enabled with -DModule_DeformableBiomechanicalModels=ON.
# Each mode builds the module's library and tests with ITK's flags (C++11 default, -Wshadow, static libraries,
# ITK's bundled third parties) and runs its GoogleTest suite, the header test and the ITK consumer program.
#
# usage: scripts/check-in-itk-tree.sh ITK_SOURCE_DIR [WORK_DIR]
#   ITK_SOURCE_DIR  ITK 5.2.1's source: git clone -b v5.2.1 https://github.com/InsightSoftwareConsortium/ITK
#   WORK_DIR        where the build trees go (default ./itk-check); an ITK build tree there is reused
# Environment: JOBS (default: nproc); ITK_BUILD_DIR (default: WORK_DIR/itk-build), an ITK build tree to reuse.
# Needs the Debian packages of scripts/install-deps.sh (VTK; GoogleTest is ITK's own here).
set -euo pipefail
if [[ $# -lt 1 || ! -f "$1/CMake/ITKModuleMacros.cmake" ]]; then
  echo "usage: $0 ITK_SOURCE_DIR [WORK_DIR]   (ITK_SOURCE_DIR: ITK's source tree, with CMake/ITKModuleMacros.cmake)" >&2
  exit 2
fi
module_dir=$(cd "$(dirname "$0")/.." && pwd)
itk_src=$(cd "$1" && pwd)
mkdir -p "${2:-itk-check}"
work=$(cd "${2:-itk-check}" && pwd)
itk_build=${ITK_BUILD_DIR:-$work/itk-build}
jobs=${JOBS:-$(nproc)}
log=$work/summary.txt
: >"$log"

# ITK's modules the module needs: every module named in itk-module.cmake (DEPENDS, TEST_DEPENDS, ...).
mapfile -t modules < <(grep -oE '^[[:space:]]+ITK[A-Za-z0-9]+[[:space:]]*$' "$module_dir/itk-module.cmake" | tr -d ' ')
# The install prefix is set at configure time: ITK's internal Eigen installs itself there whatever the prefix
# given to cmake --install.
itk_args=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF -DBUILD_EXAMPLES=OFF "-DCMAKE_INSTALL_PREFIX=$work/itk-install"
  -DITK_BUILD_DEFAULT_MODULES=OFF -DITK_USE_KWSTYLE=OFF -DITK_USE_CLANG_FORMAT=OFF -DITK_FORBID_DOWNLOADS=ON)
for m in "${modules[@]}"; do
  itk_args+=("-DModule_$m=ON")
done
data_args=()
if [[ -d "$module_dir/../shared/data" ]]; then
  data_args=("-DDBM_SHARED_DATA_DIR=$(cd "$module_dir/../shared/data" && pwd)")
fi
in_tree=$itk_src/Modules/External/DeformableBiomechanicalModels

# The GoogleTest suites of the module's driver, as a ctest regular expression (ITK's tree holds other tests).
suites_regex() {
  local suites
  suites=$("$1" --gtest_list_tests | grep -E '^[A-Za-z]' | sed -E 's/\..*//; s|.*/||' | sort -u | paste -sd'|')
  echo "(^|/)(${suites}|DeformableBiomechanicalModels)\\."
}

run_tests() { # mode, build dir, ctest arguments...
  local mode=$1 dir=$2
  shift 2
  local out=$work/ctest-$mode.log
  if (cd "$dir" && ctest -j"$jobs" --output-on-failure "$@") >"$out" 2>&1; then
    echo "$mode: $(grep -E 'tests passed' "$out")" | tee -a "$log"
  else
    echo "$mode: FAILED: $(grep -E 'tests passed|tests failed' "$out") (see $out)" | tee -a "$log"
    return 1
  fi
}

warnings() { # mode, build log
  local n
  n=$(grep -E "^($module_dir|$in_tree)/.*warning:" "$2" | sort -u | wc -l || true)
  echo "$1: $n distinct compiler warnings in the module's code" | tee -a "$log"
}

fail() { # what, log
  echo "FAILED: $1 (see $2)" | tee -a "$log"
  grep -m 20 -E "error|Error" "$2" || true
  exit 1
}

status=0

# 1. External: an ITK build tree without the module (ITK's libraries only: ITK's own tests need data that is
# downloaded), and the module built against it.
rm -rf "$in_tree"
cmake -S "$itk_src" -B "$itk_build" "${itk_args[@]}" -DBUILD_TESTING=OFF -DModule_DeformableBiomechanicalModels=OFF >"$work/itk-configure.log" 2>&1 ||
  fail "configuring ITK" "$work/itk-configure.log"
cmake --build "$itk_build" -j"$jobs" >"$work/itk-build.log" || fail "building ITK" "$work/itk-build.log"
ext=$work/external-build
rm -rf "$ext"
cmake -S "$module_dir" -B "$ext" -DITK_DIR="$itk_build" -DCMAKE_BUILD_TYPE=Release -DITK_USE_KWSTYLE=OFF \
  -DITK_USE_CLANG_FORMAT=OFF -DITK_FORBID_DOWNLOADS=ON "${data_args[@]}" >"$work/external-configure.log" 2>&1 ||
  fail "configuring the module against ITK's build tree" "$work/external-configure.log"
echo "external: $(grep -c 'CMake Warning' "$work/external-configure.log" || true) CMake warnings at configure" | tee -a "$log"
cmake --build "$ext" -j"$jobs" >"$work/external-build.log" 2>&1 || fail "building the module (external)" "$work/external-build.log"
warnings external "$work/external-build.log"
run_tests external "$ext" || status=1

# 2. In ITK's tree: the module's files (not its build trees or history) in Modules/External.
mkdir -p "$in_tree"
# --touch: the copies are newer than any object of an earlier run, so every file of the module is rebuilt (with
# the sources' own times, an object compiled from an older copy after a source was edited looked up to date,
# and the linker kept its stale template instantiations).
tar -C "$module_dir" --exclude='./build*' --exclude=./.git --exclude=./itk-check -cf - . | tar -C "$in_tree" --touch -xf -
# Testing on for the module's tests; only the module's targets are built (ITK's libraries are up to date).
cmake -S "$itk_src" -B "$itk_build" "${itk_args[@]}" -DBUILD_TESTING=ON -DModule_DeformableBiomechanicalModels=ON "${data_args[@]}" \
  >"$work/in-tree-configure.log" 2>&1 || fail "configuring ITK with the module" "$work/in-tree-configure.log"
echo "in-tree: $(grep -c 'CMake Warning' "$work/in-tree-configure.log" || true) CMake warnings at configure" | tee -a "$log"
cmake --build "$itk_build" -j"$jobs" --target DeformableBiomechanicalModels DeformableBiomechanicalModelsGTestDriver \
  DeformableBiomechanicalModelsHeaderTest >"$work/in-tree-build.log" 2>&1 || fail "building in ITK's tree" "$work/in-tree-build.log"
warnings in-tree "$work/in-tree-build.log"
run_tests in-tree "$itk_build" -R "$(suites_regex "$itk_build/bin/DeformableBiomechanicalModelsGTestDriver")" || status=1

# 3. ITK installed with the module: a consumer of the installed ITK includes the module's headers as ITK's.
# Testing off again first: with it on, the test kernel enables IO modules (ITKIOXML, ...) that step 2 did not
# build, and installing them fails; off, ITK's libraries and the module are what is built and installed.
cmake -S "$itk_src" -B "$itk_build" "${itk_args[@]}" -DBUILD_TESTING=OFF -DModule_DeformableBiomechanicalModels=ON \
  >"$work/itk-install-configure.log" 2>&1 || fail "configuring ITK with the module to install" "$work/itk-install-configure.log"
cmake --build "$itk_build" -j"$jobs" >"$work/itk-install-build.log" 2>&1 ||
  fail "building ITK with the module to install" "$work/itk-install-build.log"
rm -rf "$work/itk-install"
cmake --install "$itk_build" >"$work/itk-install.log" 2>&1 ||
  fail "installing ITK" "$work/itk-install.log"
installed_include=$(ls -d "$work"/itk-install/include/ITK-*)
echo "installed: $(ls "$installed_include"/itkBiomechanicalModel*.h | wc -l) itkBiomechanicalModel*.h in $installed_include," \
  "$(ls -d "$installed_include/itk" 2>/dev/null | wc -l) nested itk/ folder" | tee -a "$log"
consumer() { # mode, ITK_DIR
  if cmake -DITK_DIR="$2" -DCLIENT_SOURCE_DIR="$module_dir/test/itk-consumer" -DCLIENT_PROGRAM=ItkConsumer \
    -DWORK_DIR="$work/consumer-$1" -P "$module_dir/test/downstream/RunDownstreamClient.cmake" >"$work/consumer-$1.log" 2>&1; then
    echo "$1 consumer: $(tail -n 1 "$work/consumer-$1.log")" | tee -a "$log"
  else
    echo "$1 consumer: FAILED (see $work/consumer-$1.log)" | tee -a "$log"
    status=1
  fi
}
consumer installed "$(ls -d "$work"/itk-install/lib/cmake/ITK-*)"

# Leave ITK's source as it was.
rm -rf "$in_tree"
echo "summary in $log"
exit $status
