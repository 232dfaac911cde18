#!/usr/bin/env bash
# Formats every C++ file of the tree as .clang-format says (ctest style.clang_format checks it).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
