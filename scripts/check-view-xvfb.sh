#!/usr/bin/env bash
# `shaker view` on a virtual X display (Xvfb): the window comes up, key s saves a screenshot,
# key + raises the amplitude (the engine confirms the live change), a second screenshot shows
# the new amplitude, space pauses and q closes the window with exit code 0; SIGINT closes it
# with exit code 130.
# Usage: scripts/check-view-xvfb.sh SHAKER_BINARY [WORK_DIR]   (exit 77: skipped, tools missing)
# The screenshots stay in WORK_DIR (view_000.png before, view_001.png after the key press).
set -u
shaker=$(realpath "${1:?usage: check-view-xvfb.sh SHAKER_BINARY [WORK_DIR]}")
work=${2:-$(mktemp -d)}
for tool in xvfb-run xdotool xauth; do
  if ! command -v $tool >/dev/null; then
    echo "skipped: $tool is not installed (scripts/setup.sh installs xvfb, xauth and xdotool)"
    exit 77
  fi
done
rm -rf "$work" && mkdir -p "$work"
export SHAKER=$shaker work

# Inside the virtual display: drive the window through real X key events (XTEST).
cat > "$work/drive.sh" <<'INNER'
set -u
log="$work/view.log"
"$SHAKER" view --set system.N=200 --width 1280 --height 720 --screenshot "$work/view" --quit-after 50 \
  >"$log" 2>&1 &
view=$!
wait_log() {  # waits up to 20 s for the view's output to match $1
  local deadline=$((SECONDS + 20))
  until grep -Eq -- "$1" "$log"; do
    if [ $SECONDS -ge $deadline ] || ! kill -0 $view 2>/dev/null; then
      echo "FAIL: waited for '$1'; the view printed:"; cat "$log"; exit 1
    fi
    sleep 0.2
  done
}
window=$(timeout 20 xdotool search --sync --onlyvisible --name 'shaker view' | head -n 1)
[ -n "$window" ] || { echo "FAIL: no window named 'shaker view'"; cat "$log"; exit 1; }
xdotool windowfocus --sync "$window"
sleep 1
xdotool key s
wait_log 'screenshot .*view_000\.png at t = [0-9.]+, lambda = 1 sigma'
xdotool key plus
wait_log 'shaker\.lambda = 1\.25 from t = '
sleep 1
xdotool key s
wait_log 'screenshot .*view_001\.png at t = [0-9.]+, lambda = 1\.25 sigma'
xdotool key space
wait_log '^paused at t = '
xdotool key q
wait $view
code=$?
[ $code -eq 0 ] || { echo "FAIL: the view exited with $code"; cat "$log"; exit 1; }

# Ctrl-C (SIGINT) closes the window too, at once, with exit code 130 (not after --quit-after).
"$SHAKER" view --set system.N=200 --quit-after 50 >"$work/view-int.log" 2>&1 &
view=$!
timeout 20 xdotool search --sync --onlyvisible --name 'shaker view' >/dev/null || { echo "FAIL: no second window"; exit 1; }
sleep 1
kill -INT $view
started=$SECONDS
wait $view
code=$?
[ $code -eq 130 ] || { echo "FAIL: after SIGINT the view exited with $code"; cat "$work/view-int.log"; exit 1; }
[ $((SECONDS - started)) -le 5 ] || { echo "FAIL: the view took $((SECONDS - started)) s to close after SIGINT"; exit 1; }
INNER
xvfb-run -a -s "-screen 0 1400x900x24" bash "$work/drive.sh" || exit 1

for png in view_000.png view_001.png; do
  [ "$(head -c 4 "$work/$png" | tail -c 3)" = "PNG" ] || { echo "FAIL: $work/$png is not a PNG"; exit 1; }
done
if cmp -s "$work/view_000.png" "$work/view_001.png"; then
  echo "FAIL: the screenshots before and after the key press are the same"; exit 1
fi
echo "ok: the view ran, + raised lambda to 1.25 live; screenshots in $work:"
cat "$work/view.log"
