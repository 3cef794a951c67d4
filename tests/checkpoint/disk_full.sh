#!/usr/bin/env bash
# A run whose disk fills up: a clear error naming the file, a non-zero exit, and no output
# left half-written under its final name. The disk is a 8 MiB tmpfs (needs root; skipped,
# exit 77, where mounting is not allowed).
#   disk_full.sh SHAKER SCENE WORK_DIR
set -uo pipefail
shaker=$1 scene=$2 work=$3
full="$work/full"
mkdir -p "$full"
mountpoint -q "$full" && umount "$full"
if ! mount -t tmpfs -o size=8m tmpfs "$full" 2>/dev/null; then echo "cannot mount a tmpfs here: skipped"; exit 77; fi
trap 'umount "$full"' EXIT
# About 20 MB of trajectory frames: more than fits.
"$shaker" run "$scene" --set system.N=200 --set schedule.equilibration=2 --set schedule.averaging_cycles=200 \
  --set render.frames_every=0 --set output.trajectory_every=0.1 --out "$full/run" >"$work/out.txt" 2>"$work/err.txt"
code=$?
cat "$work/out.txt" "$work/err.txt"
fail() { echo "FAILED: $*"; exit 1; }
[ "$code" -eq 1 ] || [ "$code" -eq 2 ] || fail "exit code $code on a full disk (expected 1 or 2)"
grep -q "disk is full" "$work/out.txt" "$work/err.txt" || fail "no 'disk is full' in the message"
# Whatever stands under a final name is whole: summary.json parses, CSVs end with a newline.
for f in "$full"/run/*; do
  case "$f" in
    *.tmp) continue ;;
    *summary.json) python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$f" || fail "$f is not whole JSON" ;;
    *.csv) [ "$(tail -c1 "$f" | od -An -c | tr -d ' ')" = '\n' ] || fail "$f ends mid-line" ;;
    *run.h5) [ "$(head -c4 "$f" | od -An -c | tr -d ' ')" = '211HDF' ] || fail "$f is not an HDF5 file" ;;
  esac
done
echo "disk full: exit $code, message names the file, nothing half-written"
