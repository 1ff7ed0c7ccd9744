#!/usr/bin/env bash
# Checks that the C++ and CUDA lines a change touches follow .clang-format (git clang-format
# formats only changed lines, so the rest of a file stays as it is):
#   bash ci/format_check.sh [BASE]     BASE: the revision to compare with (default HEAD~1, the
#                                      last commit's changes); uncommitted changes count too
# Prints the formatting it wants and exits 1 where a changed line differs from it. clang-format
# 14 breaks an OpenMP clause `reduction(+ : x)` at its colon, so a hunk that only rewrites
# `#pragma omp` lines is not held against the change.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:-HEAD~1}
if ! git rev-parse --verify -q "$base^{commit}" > /dev/null; then
    echo "ci/format_check.sh: no revision $base to compare with (a shallow clone?); nothing checked"
    exit 0
fi
git clang-format --binary "$(command -v clang-format)" --style file --extensions cpp,hpp,cu,cuh \
    --diff "$base" -- src cuda tests mpi 2>&1 | python3 -c '
import re, sys
text = sys.stdin.read()
files = re.split(r"(?m)^(?=diff --git )", text)
kept = []
for f in files:
    if not f.startswith("diff --git "):
        continue
    head, *hunks = re.split(r"(?m)^(?=@@ )", f)
    def pragma_only(h):
        old = [l[1:].strip() for l in h.splitlines()[1:] if l.startswith("-")]
        return bool(old) and all(l.startswith("#pragma omp") for l in old)
    hunks = [h for h in hunks if not pragma_only(h)]
    if hunks:
        kept.append(head + "".join(hunks))
if kept:
    sys.stdout.write("".join(kept))
    sys.exit(1)
' || { echo "ci/format_check.sh: lines changed since $base differ from .clang-format (above); git clang-format $base fixes them"; exit 1; }
echo "ci/format_check.sh: the lines changed since $base follow .clang-format"
