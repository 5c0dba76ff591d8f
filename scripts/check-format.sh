#!/usr/bin/env bash
# Fails when a C++ file of the module differs from the project's .clang-format (ITK 5.2.1's style).
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.h' '*.hxx' '*.cxx' 2>/dev/null || find include src test examples -name '*.[hc]*')
clang-format --dry-run -Werror ${files}
echo "format: $(echo ${files} | wc -w) files clean"
