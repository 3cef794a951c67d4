#!/usr/bin/env bash
# Points that differ only in schedule.seed are replicas of one state: a sweep over rho and three
# seeds writes replicas.csv with one block of means per rho, pooling three seeds each, and
# sweep.md's replicas table; a sweep without seeds writes neither.
set -euo pipefail
shaker=$1
data=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "replicas: $1"; cat "$work/seeds/replicas.csv" 2> /dev/null || true; exit 1; }
"$shaker" sweep "$data/tiny_sweep.toml" -j 2 --out "$work/seeds" --set "schedule.seed=[1, 2, 3]" > /dev/null 2>&1
csv=$work/seeds/replicas.csv
[ -f "$csv" ] || fail "no replicas.csv"
head -1 "$csv" | grep -q '^state,quantity,replicas,not_steady,mean,error,scatter,mean_quoted_error,ratio,ratio_low,ratio_high$' ||
  fail "header"
[ "$(grep -c '^rho=0.2,' "$csv")" = 7 ] || fail "not 7 means for rho=0.2"
[ "$(grep -c '^rho=0.4,' "$csv")" = 7 ] || fail "not 7 means for rho=0.4"
awk -F, 'NR > 1 && $3 + $4 != 3 { exit 1 }' "$csv" || fail "replicas + not steady is not 3 seeds"
# The pooled E* of rho = 0.2 is the mean of the three points' E* in sweep.csv.
pooled=$(awk -F, '$1 == "rho=0.2" && $2 == "E" { print $5 }' "$csv")
# (The labels "rho=0.2,seed=1" are quoted and hold one comma: E* is the seventh field.)
points=$(awk -F, 'NR > 1 && $1 == "\"rho=0.2" { s += $7; n++ } END { printf "%.8f", s / n }' "$work/seeds/sweep.csv")
awk -v a="$pooled" -v b="$points" 'BEGIN { exit !(a - b < 1e-5 && b - a < 1e-5) }' || fail "pooled E* $pooled, points' mean $points"
grep -q '^## Replicas' "$work/seeds/sweep.md" || fail "no replicas table in sweep.md"
"$shaker" sweep "$data/tiny_sweep.toml" -j 2 --out "$work/plain" > /dev/null 2>&1
[ ! -e "$work/plain/replicas.csv" ] || fail "a sweep without seeds wrote replicas.csv"
! grep -q '^## Replicas' "$work/plain/sweep.md" || fail "a sweep without seeds has a replicas table"
echo ok
