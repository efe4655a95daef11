#!/usr/bin/env bash
# Checks x11_drive against its own self-test window under a private Xvfb:
# waits for it, types keys, drags, scrolls, captures it (compared pixel for
# pixel with its pattern on depth-24 and -32 TrueColor and depth-24
# DirectColor visuals), closes it, and checks the events the window logged.
# Exits 77 (skipped) without xvfb-run or xauth. Run by ctest (label window):
# x11_drive_selftest.sh X11_DRIVE WORK_DIR
set -euo pipefail

drive=$1
work=$2

if [[ -z "${X11_DRIVE_INNER:-}" ]]; then
  for tool in xvfb-run xauth; do
    if ! command -v "$tool" >/dev/null; then
      echo "x11_drive_selftest: $tool not installed (scripts/install-deps.sh installs it); skipped"
      exit 77
    fi
  done
  mkdir -p "$work"
  X11_DRIVE_INNER=1 exec xvfb-run -a -s "-screen 0 1024x768x24" bash "$0" "$@"
fi

failures=0
passes=0
check() {  # check DESCRIPTION COMMAND...: runs COMMAND, counts its outcome
  local what=$1
  shift
  if "$@"; then
    passes=$((passes + 1))
  else
    echo "FAILED: $what"
    failures=$((failures + 1))
  fi
}

# Waits until FILE has a line matching REGEX (the window logs as events come).
wait_log() {
  local file=$1 regex=$2
  for _ in $(seq 100); do
    grep -Eq -- "$regex" "$file" && return 0
    sleep 0.05
  done
  echo "no line matching '$regex' in $file:" >&2
  cat "$file" >&2
  return 1
}

# The key names the window logged for its key presses, modifiers left out.
pressed_keys() {
  grep '^key press ' "$1" | awk '$3 != "Shift_L" && $3 != "Control_L" {print $3}' | paste -sd' '
}

run_window() {  # run_window DEPTH VISUAL: every command against one self-test window
  local depth="$1 $2" title="x11_drive selftest $1 $2" log="$work/events_$1_$2.log" png="$work/capture_$1_$2.png"
  "$drive" selftest --title "$title" --size 256x160 --depth "$1" --visual "$2" --timeout 20 >"$log" &
  local pid=$! found rc=0

  check "depth $depth: the window drew its pattern" wait_log "$log" "^drawn "
  found=$("$drive" wait "$title" 5) || true
  check "depth $depth: wait prints the id and size, not '$found'" grep -Eq '^0x[0-9a-f]+ 256x160$' <<<"$found"

  check "depth $depth: capture writes a PNG" "$drive" capture "$title" "$png"
  check "depth $depth: the capture is the pattern, pixel for pixel" "$drive" check-pattern "$png" 256x160

  "$drive" key --delay 20 "$title" h shift+plus ctrl+q Right F12 Escape space H + Home
  wait_log "$log" "^key release Home " || true
  check "depth $depth: the window got the input focus" grep -q '^focus in$' "$log"
  check "depth $depth: keys arrive in the order sent" \
    test "$(pressed_keys "$log")" = "h plus q Right F12 Escape space H plus Home"
  check "depth $depth: every key is released" test "$(grep -c '^key release ' "$log")" -eq \
    "$(grep -c '^key press ' "$log")"
  check "depth $depth: keys come from XTEST, not XSendEvent" test "$(grep -c 'synthetic=1' "$log")" -eq 0
  check "depth $depth: a plain key has no modifier" grep -q '^key press Right keycode=.* state=none ' "$log"
  check "depth $depth: shift+plus is pressed with Shift" grep -q '^key press plus keycode=.* state=shift ' "$log"
  check "depth $depth: ctrl+q is pressed with Control" grep -q '^key press q keycode=.* state=ctrl ' "$log"
  check "depth $depth: 'H' gets the Shift it needs" grep -q '^key press H keycode=.* state=shift ' "$log"

  "$drive" drag --delay 5 "$title" 1 20 30 120 80 5
  wait_log "$log" "^button release 1 " || true
  check "depth $depth: drag presses button 1 at the start" grep -q '^button press 1 at 20,30 state=none ' "$log"
  check "depth $depth: drag moves in 5 steps with the button down" \
    test "$(grep '^motion ' "$log" | paste -sd' ')" = \
    "motion 40,40 state=button1 motion 60,50 state=button1 motion 80,60 state=button1 motion 100,70 state=button1 motion 120,80 state=button1"
  check "depth $depth: drag releases at the end" grep -q '^button release 1 at 120,80 state=button1 ' "$log"

  "$drive" scroll --delay 5 "$title" UP 3
  "$drive" scroll "$title" down 2
  wait_log "$log" "^button release 5 .*" || true
  sleep 0.1
  check "depth $depth: scroll UP 3 is three button 4 clicks at the centre" \
    test "$(grep -c '^button press 4 at 128,80 ' "$log")" -eq 3
  check "depth $depth: scroll down 2 is two button 5 clicks at the centre" \
    test "$(grep -c '^button press 5 at 128,80 ' "$log")" -eq 2

  found=$("$drive" close "$title") || true
  check "depth $depth: close sends WM_DELETE_WINDOW" grep -q ' sent WM_DELETE_WINDOW$' <<<"$found"
  wait "$pid" || rc=$?
  check "depth $depth: the window got it and exited 0" test "$rc" -eq 0
  check "depth $depth: the window logged the close" test "$(tail -n 1 "$log")" = close
}

run_window 24 truecolor
run_window 32 truecolor
# SDL2 picks a DirectColor visual where there is one, as Xvfb has at depth 24.
run_window 24 directcolor

# A window without WM_DELETE_WINDOW in WM_PROTOCOLS is destroyed instead.
"$drive" selftest --title "x11_drive selftest rude" --wm-delete no --timeout 20 >"$work/events_rude.log" &
pid=$!
rc=0
wait_log "$work/events_rude.log" "^drawn " || true
check "close destroys a window that cannot be asked" grep -q ' destroyed$' \
  <<<"$("$drive" close "x11_drive selftest rude" || true)"
wait "$pid" || rc=$?
check "the destroyed window saw DestroyNotify" test "$(tail -n 1 "$work/events_rude.log")" = destroyed

# Failures are one line and exit 1.
expect_fail() {  # expect_fail REGEX ARGS...
  local regex=$1 out rc=0
  shift
  out=$("$drive" "$@" 2>&1) || rc=$?
  check "x11_drive $* fails with '$regex'" test "$rc" -eq 1
  check "x11_drive $* fails with '$regex'" grep -Eq -- "^x11_drive: .*$regex" <<<"$out"
  check "x11_drive $* fails with '$regex'" test "$(wc -l <<<"$out")" -eq 1
}
expect_fail "no viewable window titled 'no such window'.* after 0.2 s" wait "no such window" 0.2
expect_fail "no viewable window" key "no such window" Right
expect_fail "unknown key 'NotAKey'" key "no such window" NotAKey
expect_fail "BUTTON takes 1" drag "no such window" 7 0 0 1 1
expect_fail "UP or DOWN" scroll "no such window" sideways 1
expect_fail "no viewable window" capture "no such window" "$work/none.png"
expect_fail "unknown command" frobnicate

echo "x11_drive_selftest: $passes passed, $failures failed"
[[ $failures -eq 0 ]]
