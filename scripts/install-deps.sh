#!/usr/bin/env bash
# Installs everything the module needs on Debian 12 (run as root): compiler, CMake, ITK 5.2, VTK 9, Eigen,
# GoogleTest, Google Benchmark, clang-format (the CI format check) and matplotlib (the figures of
# CardiacMotionAnalysis). libgdcm-tools: the programs that Debian's GDCM CMake targets name; without them
# every configure prints a warning per missing program.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends \
  g++ make cmake clang-format \
  libinsighttoolkit5-dev libvtk9-dev libeigen3-dev libgtest-dev libbenchmark-dev \
  libgdcm-tools \
  python3 python3-matplotlib python3-numpy >/dev/null
