#!/usr/bin/env bash
# viewer_window_test.sh TESSERA X11_DRIVE PNG_DIFF WORKDIR GLTF_ASSETS: `tessera view` in
# a real window on a virtual X server (xvfb-run -a). Starts the viewer on
# the built-in scene, takes a screenshot, then orbits with the arrow keys
# and a mouse drag, zooms with a key and the wheel, switches the filter and
# the wireframe on, hides the overlay and takes another. Checks that each
# screenshot's `tessera render` line names the camera and settings the
# input made, that `tessera render` with that line draws the screenshot's
# very bytes (the overlay aside in the first), that the window shows that
# picture (captured through X, within one step of 8-bit rounding on 0.1 %
# of pixels), that a resized window gets frames of its size and that MSAA,
# shading and affine texturing switch live, and that Q
# closes the viewer with status 0. Then an animated file: it plays, space
# pauses it, and the paused frame's screenshot line draws it again; closing
# the window ends the viewer with status 0. Skips (77) where
# xvfb-run is missing. Every wait is bounded; the run ends within 4 minutes.
set -uo pipefail
tessera=$1 drive=$2 png_diff=$3 work=$4 assets=$5

if [[ -z "${TESSERA_IN_XVFB:-}" ]]; then
  if ! command -v xvfb-run >/dev/null || ! command -v xauth >/dev/null; then
    echo "SKIPPED: xvfb-run or xauth is not installed (scripts/install-deps.sh installs them)"
    exit 77
  fi
  TESSERA_IN_XVFB=1 exec timeout -k 10 240 xvfb-run -a -s "-screen 0 1024x768x24 -nolisten tcp" \
    bash "$0" "$@"
fi

rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
title="tessera view"
viewer_pid=
fail() {
  echo "FAIL: $*" >&2
  echo "--- viewer stdout:" >&2; cat view.log >&2 2>/dev/null
  echo "--- viewer stderr:" >&2; cat view.err >&2 2>/dev/null
  [[ -n "$viewer_pid" ]] && kill "$viewer_pid" 2>/dev/null
  exit 1
}
# wait_for_line N: until the viewer has printed N screenshot lines (60 s).
wait_for_line() {
  for _ in $(seq 600); do
    (( $(grep -c '^wrote ' view.log 2>/dev/null || true) >= $1 )) && return 0
    kill -0 "$viewer_pid" 2>/dev/null || fail "the viewer exited early"
    sleep 0.1
  done
  fail "no screenshot line $1 within 60 s"
}
# The options after "tessera render" on screenshot line N.
render_args() { grep '^wrote ' view.log | sed -n "${1}p" | sed 's/.*the same frame: tessera render //'; }
# field OPTION ARGS: the value after OPTION.
field() { sed -n "s/.*$1 \([^ ]*\).*/\1/p" <<<"$2"; }
# wait_showing: until the viewer says it shows its first frame (60 s):
# only then is it reading its events.
wait_showing() {
  for _ in $(seq 600); do
    grep -q '^showing ' view.log 2>/dev/null && return 0
    kill -0 "$viewer_pid" 2>/dev/null || fail "the viewer exited early"
    sleep 0.1
  done
  fail "no frame shown within 60 s"
}
# wait_exit HOW: until the viewer has exited (20 s), with status 0.
wait_exit() {
  for _ in $(seq 200); do
    kill -0 "$viewer_pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$viewer_pid" 2>/dev/null && fail "$1 did not end the viewer within 20 s"
  wait "$viewer_pid"
  local status=$?
  viewer_pid=
  [[ $status -eq 0 ]] || fail "the viewer exited with status $status after $1"
}

"$tessera" view --size 320x240 --threads 2 --screenshot "$work/shot_#.png" >view.log 2>view.err &
viewer_pid=$!
"$drive" wait "$title" 60 || fail "no window appeared"
wait_showing

# 1: as it opened, overlay on.
"$drive" key "$title" p || fail "could not send keys"
wait_for_line 1
first=$(render_args 1)
echo "screenshot 1: tessera render $first"
[[ "$(field --size "$first")" == 320x240 ]] || fail "screenshot 1 is not 320x240: $first"
# near YAW,PITCH ORBIT: the orbit's yaw and pitch are those, to 0.001 degree.
near() {
  awk -v want="$1" -v got="$2" 'BEGIN { split(want, w, ","); split(got, g, ",");
    exit !((w[1] - g[1])^2 < 1e-6 && (w[2] - g[2])^2 < 1e-6) }'
}
orbit1=$(field --orbit "$first")
near 0,12 "$orbit1" || fail "the built-in scene should open at yaw 0, pitch 12: $orbit1"

# 2: Right, Right, Up (yaw +20, pitch +10); a 25-pixel drag right (the
# scene turns right: yaw -10); = and one wheel click (two zoom steps in);
# F twice (file, nearest, bilinear); W (wireframe); H (overlay off).
"$drive" key "$title" Right Right Up equal f f w h || fail "could not send keys"
"$drive" drag "$title" 1 100 100 125 100 5 || fail "could not drag"
"$drive" scroll "$title" up 1 || fail "could not scroll"
"$drive" key "$title" p || fail "could not send keys"
wait_for_line 2
second=$(render_args 2)
echo "screenshot 2: tessera render $second"
orbit2=$(field --orbit "$second")
near 10,22 "$orbit2" || fail "keys and drag should leave yaw 10, pitch 22: $orbit2"
d1=${orbit1##*,} d2=${orbit2##*,}
awk -v a="$d1" -v b="$d2" 'BEGIN { r = b / a; exit !(r > 0.8099 && r < 0.8101) }' ||
  fail "two zoom steps should leave 0.81 of the distance: $d1 -> $d2"
[[ "$(field --filter "$second")" == bilinear ]] || fail "F twice should select bilinear: $second"
[[ " $second " == *" --wireframe "* ]] || fail "W should turn the wireframe on: $second"

# The same frames through `tessera render`: the same bytes, except the
# overlay's corner in the first screenshot.
# shellcheck disable=SC2086
"$tessera" render $first --threads 2 -o render_1.png >/dev/null || fail "tessera render $first failed"
# shellcheck disable=SC2086
"$tessera" render $second --threads 2 -o render_2.png >/dev/null || fail "tessera render $second failed"
"$png_diff" render_2.png shot_2.png --diff diff_2.png || fail "screenshot 2 is not what tessera render draws"
out=$("$png_diff" render_1.png shot_1.png --max-share 0.6) || fail "screenshot 1 differs beyond its overlay: $out"
[[ "$out" != *" 0 of "* ]] || fail "screenshot 1 shows no overlay"

# The window shows the frame (it keeps presenting the same one now).
shown=
for _ in $(seq 60); do
  "$drive" capture "$title" window.png >/dev/null || fail "could not capture the window"
  if "$png_diff" window.png render_2.png --max-diff 1 --max-share 0.001 --diff diff_window.png >/dev/null; then
    shown=1
    break
  fi
  sleep 0.5
done
[[ -n "$shown" ]] || fail "the window never showed what tessera render draws: $("$png_diff" window.png render_2.png)"
echo "window: $("$png_diff" window.png render_2.png)"

# 3: the window resized, as by its corner: the frame follows it; M (2x
# MSAA), S (flat shading) and A (affine texturing) switch live.
"$drive" resize "$title" 400x300 >/dev/null || fail "could not resize the window"
"$drive" key "$title" m s a p || fail "could not send keys"
wait_for_line 3
third=$(render_args 3)
echo "screenshot 3: tessera render $third"
[[ "$(field --size "$third")" == 400x300 ]] || fail "after the resize the frame should be 400x300: $third"
[[ "$(field --msaa "$third")" == 2 && "$(field --shading "$third")" == flat && " $third " == *" --affine "* ]] ||
  fail "M, S and A should give 2x MSAA, flat shading and affine texturing: $third"
# shellcheck disable=SC2086
"$tessera" render $third --threads 2 -o render_3.png >/dev/null || fail "tessera render $third failed"
"$png_diff" render_3.png shot_3.png || fail "screenshot 3 is not what tessera render draws"

"$drive" key "$title" q || fail "could not send q"
wait_exit Q

# An animated file plays: the window changes from one moment to the next,
# until space pauses it; a screenshot of the paused frame names its time.
: >view.log
"$tessera" view "$assets/AnimatedCube/glTF/AnimatedCube.gltf" --size 160x120 --threads 2 --no-overlay \
  --screenshot "$work/anim_#.png" >view.log 2>view.err &
viewer_pid=$!
title="AnimatedCube"
"$drive" wait "$title" 60 >/dev/null || fail "no window appeared for the animation"
wait_showing
# changes A B: whether two captures 0.7 s apart differ.
moving() {
  "$drive" capture "$title" "$1.png" >/dev/null || fail "could not capture the window"
  sleep 0.7
  "$drive" capture "$title" "$2.png" >/dev/null || fail "could not capture the window"
  ! "$png_diff" "$1.png" "$2.png" >/dev/null
}
moving playing_a playing_b || fail "the animation does not play"
"$drive" key "$title" space || fail "could not send space"
sleep 0.5  # the frame in flight when space arrived
moving paused_a paused_b && fail "space did not pause the animation"
"$drive" key "$title" p || fail "could not send keys"
wait_for_line 1
anim=$(render_args 1)
echo "animation: tessera render $anim"
[[ " $anim " == *" --animation 0 --time "* ]] || fail "the screenshot line should name the animation's time: $anim"
# A file without cameras opens where `tessera render` frames it: yaw 0,
# 15 degrees above.
near 0,15 "$(field --orbit "$anim")" || fail "a file should open at yaw 0, pitch 15: $anim"
# shellcheck disable=SC2086
"$tessera" render $anim --threads 2 -o render_anim.png >/dev/null || fail "tessera render $anim failed"
"$png_diff" render_anim.png anim_1.png || fail "the paused frame is not what tessera render draws at its time"
"$png_diff" render_anim.png paused_b.png --max-diff 1 --max-share 0.001 >/dev/null ||
  fail "the window does not show the paused frame"
"$drive" close "$title" >/dev/null || fail "could not close the window"
wait_exit "closing the window"
echo "viewer window test: all checks passed"
