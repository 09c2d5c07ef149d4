#!/bin/sh
# docs/images/make.sh: the README's pictures, drawn by `fight render` from the
# stock attacks, and screenshots of the editor, fight mode and replay mode.
# After a build:
#
#   docs/images/make.sh [BUILD_DIR]     (default: build)
#
# With no display it runs itself under xvfb-run. The pictures are what the
# editor shows; commit them when a change to the renderer changes them.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
fight=$build/bin/fight
[ -x "$fight" ] || { echo "make.sh: no $fight; build first" >&2; exit 1; }
if [ -z "${DISPLAY:-}" ]; then
    exec xvfb-run -a -s "-screen 0 1280x720x24" "$0" "$@"
fi
attacks=$root/data/attacks
render() { # OUT ATTACK ARGS...
    out=$1 attack=$2
    shift 2
    "$fight" render --attack "$attacks/$attack" --out "$here/$out" "$@"
    echo "make.sh: $out"
}

# The five render modes on one pose: the thrust's start key, the elbow bent
# 150 degrees and the wrist 90, seen close from the right.
close="--blend 0 --size 320x180 --distance 0.9 --yaw 90 --pitch 5 --target 0.25,1.2,-0.2"
for mode in segments rigid weighted dqs weights; do
    # shellcheck disable=SC2086 # the options are words
    render "mode-$mode.png" thrust.json $close --mode "$mode"
done

# A swing with its ghosts, its trail and the dummy it lands on.
render swing.png overhead_cleave.json --blend 0.6 --size 480x270 --ghosts --trail --opponent
# SLERP against NLERP, from above: the tip at the same seven in-betweens
# under each (yellow: the attack's SLERP, cyan: NLERP).
render slerp-nlerp.png horizontal_slash.json --blend 0.5 --size 480x270 --ghosts --compare \
    --inbetweens 7 --pitch 60 --yaw 30 --distance 2.6 --target 0.2,1.3,-0.4
# The first-person view.
render first-person.png horizontal_slash.json --blend 0.5 --size 480x270 --camera first-person \
    --opponent --trail

# The editor itself, without the new player's guide (a config that says it
# was dismissed); fight mode and replay mode use the same config (no keys.conf).
config=$(mktemp -d)
mkdir -p "$config/fight"
printf 'guide_dismissed 1\n' > "$config/fight/fight.conf"
XDG_CONFIG_HOME=$config "$fight" edit --size 1280x720 --screenshot "$here/editor.png" 2>/dev/null
echo "make.sh: editor.png"

# Fight mode: a practice match of two bots (an autopilot plays the player)
# seen from the player's eyes a second in, the HUD, the frame data and the
# hitbox overlay on; and replay mode on the committed replay, from the side,
# at its first parry.
XDG_CONFIG_HOME=$config "$fight" fight --autopilot chain_heavy --seed 3 --hitboxes \
    --training --frames 60 --size 1280x720 --screenshot "$here/fight.png" 2>/dev/null
echo "make.sh: fight.png"
"$fight" replay "$root/tests/data/replays/aggressive_counter_7.replay" --tick 252 --hitboxes \
    --training --camera side --size 1280x720 --screenshot "$here/replay.png" >/dev/null
echo "make.sh: replay.png"
rm -rf "$config"
