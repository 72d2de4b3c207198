#!/usr/bin/env bash
# Instructions per period of the core's per-step paths, counted by callgrind: repeatable on a
# loaded machine, where wall-clock benches are not (docs/benchmarks.md). Each path runs N1 and
# N2 periods; (count(N2) - count(N1)) / (N2 - N1) removes the set-up.
#   scripts/instructions.sh [path ...]   (default: every path of examples/step_count.rs)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -q --release -p adrc-core --example step_count
bin="${CARGO_TARGET_DIR:-target}/release/examples/step_count"
n1=10000
n2=60000
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" 2>&1 \
        | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
paths=("$@")
[ ${#paths[@]} -gt 0 ] || paths=(ctrl_implicit ctrl_explicit closed_rk4 closed_euler paper_rk4)
printf '%-16s %s\n' path instructions/period
for p in "${paths[@]}"; do
    a=$(count "$p" "$n1")
    b=$(count "$p" "$n2")
    printf '%-16s %s\n' "$p" "$(( (b - a) / (n2 - n1) ))"
done
