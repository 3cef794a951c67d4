#!/usr/bin/env bash
# `shaker sweep --resume` keeps the finished points, continues the interrupted ones bit for bit,
# and runs again a point whose folder holds another scene's run.
set -euo pipefail
shaker=$1
data=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "sweep --resume: $1"; exit 1; }
# sweep.csv without its wall_seconds column, which no two runs share.
numbers() { awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "wall_seconds") w = i }
                     { line = ""; for (i = 1; i <= NF; ++i) if (i != w) line = line $i ","; print line }' "$1"; }
sweep() { "$shaker" sweep "$data/tiny_sweep.toml" -j 2 "$@"; }

sweep --out "$work/straight" > /dev/null 2>&1

# Both points stopped halfway (15 of their 30 cycles), as if interrupted, then continued.
status=0
sweep --out "$work/pieces" --stop-after 15 > /dev/null 2>&1 || status=$?
[ "$status" = 130 ] || fail "a sweep with interrupted points exits $status, not 130"
[ -f "$work/pieces/rho=0.2/checkpoint.h5" ] || fail "an interrupted point left no checkpoint"
sweep --out "$work/pieces" --resume > /dev/null 2> "$work/log"
[ "$(grep -c ': resumed, ok' "$work/log")" = 2 ] || fail "not both points resumed: $(cat "$work/log")"
diff <(numbers "$work/straight/sweep.csv") <(numbers "$work/pieces/sweep.csv") || fail "resumed points differ from a straight sweep"

# Nothing left to do: both kept, the same table.
sweep --out "$work/pieces" --resume > /dev/null 2> "$work/log"
[ "$(grep -c ': kept ok' "$work/log")" = 2 ] || fail "finished points not kept: $(cat "$work/log")"
diff <(numbers "$work/straight/sweep.csv") <(numbers "$work/pieces/sweep.csv") || fail "kept points differ"

# A point that is gone runs again; a folder of another scene (a changed key) is not kept.
rm -r "$work/pieces/rho=0.4"
sweep --out "$work/pieces" --resume > /dev/null 2> "$work/log"
grep -q '^\[./2\] rho=0.2: kept ok' "$work/log" || fail "rho=0.2 not kept: $(cat "$work/log")"
grep -q '^\[./2\] rho=0.4: ok' "$work/log" || fail "rho=0.4 not run again: $(cat "$work/log")"
diff <(numbers "$work/straight/sweep.csv") <(numbers "$work/pieces/sweep.csv") || fail "the rerun point differs"
sweep --out "$work/pieces" --resume --set system.eps=0.7 > /dev/null 2> "$work/log"
if grep -q 'kept' "$work/log"; then fail "a run of eps = 0.8 kept for eps = 0.7: $(cat "$work/log")"; fi
# A damaged checkpoint is not continued: that point runs afresh, to the same numbers.
sweep --out "$work/damaged" --stop-after 15 > /dev/null 2>&1 || true
head -c 2000 "$work/damaged/rho=0.4/checkpoint.h5" > "$work/part" && mv "$work/part" "$work/damaged/rho=0.4/checkpoint.h5"
sweep --out "$work/damaged" --resume > /dev/null 2> "$work/log"
grep -q '^\[./2\] rho=0.2: resumed, ok' "$work/log" || fail "rho=0.2 not resumed: $(cat "$work/log")"
grep -q '^\[./2\] rho=0.4: ok' "$work/log" || fail "rho=0.4 not run afresh: $(cat "$work/log")"
diff <(numbers "$work/straight/sweep.csv") <(numbers "$work/damaged/sweep.csv") || fail "the point run afresh differs"

# A point continued from its checkpoint (whose scene lists its keys in another order) is kept
# the next time.
sweep --out "$work/set" --set system.eps=0.7 --stop-after 15 > /dev/null 2>&1 || true
sweep --out "$work/set" --set system.eps=0.7 --resume > /dev/null 2>&1
sweep --out "$work/set" --set system.eps=0.7 --resume > /dev/null 2> "$work/log"
[ "$(grep -c ': kept ok' "$work/log")" = 2 ] || fail "resumed points with --set not kept: $(cat "$work/log")"
echo ok
