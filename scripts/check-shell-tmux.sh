#!/usr/bin/env bash
# An interactive `shaker shell` in a real terminal (tmux): the prompt comes up, a run completes,
# the history recalls it (Up), a long run stops on Ctrl-C back at the prompt, Ctrl-C at the prompt
# does not end the session, and quit exits with 0 and leaves the history file.
# Usage: scripts/check-shell-tmux.sh SHAKER_BINARY    (exit 77: skipped, tmux missing)
set -u
shaker=$(realpath "${1:?usage: check-shell-tmux.sh SHAKER_BINARY}")
if ! command -v tmux >/dev/null; then
  echo "skipped: tmux is not installed (scripts/setup.sh installs it)"
  exit 77
fi
work=$(mktemp -d)
socket="shaker-shell-test-$$"   # a tmux server of our own, never the user's
history="$work/history"
cleanup() { tmux -L "$socket" kill-server 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT

screen() { tmux -L "$socket" capture-pane -p -t main -S -200; }
# Waits up to $2 seconds (default 20) for the screen to match the extended regex $1.
wait_for() {
  local deadline=$((SECONDS + ${2:-20}))
  until screen | grep -Eq -- "$1"; do
    if [ $SECONDS -ge $deadline ]; then
      echo "FAIL: waited for '$1'; the screen shows:"
      screen
      exit 1
    fi
    sleep 0.2
  done
}
# The same for the last line that is not blank (the prompt, when the shell waits for input).
wait_for_last() {
  local deadline=$((SECONDS + ${2:-20}))
  until screen | sed '/^$/d' | tail -n 1 | grep -Eq -- "$1"; do
    if [ $SECONDS -ge $deadline ]; then
      echo "FAIL: waited for a last line '$1'; the screen shows:"
      screen
      exit 1
    fi
    sleep 0.2
  done
}
keys() { tmux -L "$socket" send-keys -t main "$@"; }

tmux -L "$socket" new-session -d -s main -x 150 -y 50 \
  "cd '$work' && SHAKER_HISTORY='$history' '$shaker' shell --set system.N=200; echo SHELL-EXIT=\$?; sleep 60"
wait_for '^shaker> ?$'
keys 'run 2 cycles' Enter
wait_for '^t = 2 \(cycle 2\)'
keys Up Enter                      # the history gives back "run 2 cycles"
wait_for '^t = 4 \(cycle 4\)'
keys 'run 1000000 cycles' Enter
sleep 1.5
keys C-c
wait_for 'interrupted: t = [0-9.]+ \(cycle [0-9]+\)'   # after the terminal's own ^C
wait_for_last '^shaker> ?$'        # back at the prompt
keys C-c                           # at the prompt: a fresh prompt, the session stays
wait_for '^shaker> \^C$'
keys 'status' Enter
wait_for 'running means over [0-9]+ whole cycles since t = 0'
keys 'quit' Enter
wait_for '^SHELL-EXIT=0$'
grep -Eq '^run( |\\040)2( |\\040)cycles$' "$history" || { echo "FAIL: the history file lacks 'run 2 cycles' (libedit writes a blank as \\040):"; cat "$history"; exit 1; }
echo "ok: prompt, run, history, Ctrl-C during a run and at the prompt, quit; the screen was:"
screen | sed '/^$/d'
