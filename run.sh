#!/bin/sh
# run.sh: the two commands of the README.
#   ./run.sh play   install what is missing, build, start a local fightd and open
#                   the game's attack editor logged in to it (fight play)
#   ./run.sh test   install what is missing, build, run the whole test suite:
#                   the normal build (gcc, warnings as errors), then the ASan + UBSan
#                   build (clang) with short libFuzzer runs of every harness.
# Options after the command: --jobs N (default: all cores), --quick (test: the
# normal build only). Works as root or through sudo on Debian 12, from any
# folder, with or without git.
#
# Each step prints one line ("run.sh: [2/3] build build/ ... ok, 41 s"); its
# whole output goes to build/logs/COMMAND-STEP.log (test-build.log, ...), and
# when a step fails the end of that log is shown and run.sh exits 1.
set -eu

cd "$(dirname "$0")"
ROOT=$(pwd)
LOGS=$ROOT/build/logs

PACKAGES="build-essential cmake pkg-config git clang libclang-rt-14-dev
libcjson-dev libglfw3-dev libenet-dev libsqlite3-dev libepoxy-dev libstb-dev
libsodium-dev libicu-dev libcmocka-dev libcglm-dev libassimp-dev assimp-testmodels
libgl1-mesa-dri xvfb xauth sqlite3 libimgui-dev fonts-dejavu-core"
# The test command's alone: the golden hashes checked on another CPU
# (tests/cross/: aarch64 through a cross compiler and qemu-user).
TEST_PACKAGES="gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user"

say() { printf '%s\n' "run.sh: $*" >&2; }

STEP=0
STEPS=1

# step SLUG NAME COMMAND...: runs COMMAND with its output in
# build/logs/COMMAND-SLUG.log, on one line.
step() {
    slug=$1
    name=$2
    shift 2
    STEP=$((STEP + 1))
    log="$LOGS/$COMMAND-$slug.log"
    printf 'run.sh: [%d/%d] %s ... ' "$STEP" "$STEPS" "$name" >&2
    start=$(date +%s)
    if "$@" >"$log" 2>&1; then
        printf 'ok, %d s%s\n' "$(($(date +%s) - start))" "$(step_summary "$log")" >&2
        return 0
    fi
    printf 'FAILED after %d s\n' "$(($(date +%s) - start))" >&2
    say "the last 200 lines of $log:"
    tail -n 200 "$log" >&2
    say "$name failed (the whole output: $log)"
    exit 1
}

# What a finished step's log says in a few words: ctest's count of tests.
step_summary() {
    line=$(grep -E '^[0-9]+% tests passed' "$1" 2>/dev/null | tail -n 1) || true
    [ -n "$line" ] && printf ' (%s)' "$line"
    return 0
}

missing_packages() {
    missing=""
    for p in $PACKAGES; do
        if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
            missing="$missing $p"
        fi
    done
    printf '%s' "$missing"
}

apt_install() { # apt_install PACKAGES...
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q &&
        $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "$@"
}

install_missing() {
    missing=$(missing_packages)
    [ -z "$missing" ] && return 0
    if [ "$(id -u)" -eq 0 ]; then
        SUDO=""
    elif command -v sudo >/dev/null 2>&1; then
        SUDO="sudo"
        # sudo may ask for a password: ask before the output goes to a log.
        say "installing with sudo:$missing"
        sudo -v
    else
        say "missing packages and neither root nor sudo: install them by hand:$missing"
        exit 1
    fi
    # shellcheck disable=SC2086
    step install "install$missing" apt_install $missing
}

JOBS=$(nproc 2>/dev/null || echo 2)
QUICK=0

configure() { # configure DIR [cmake options...]
    dir=$1
    shift
    cmake -S "$ROOT" -B "$dir" "$@"
}

cmd_play() {
    STEPS=2
    [ -n "$(missing_packages)" ] && STEPS=3
    install_missing
    step configure "configure build/ (gcc, strict warnings)" configure build -DFIGHT_WERROR=ON
    step build "build build/" cmake --build build -j "$JOBS"
    if [ -x build/bin/fight ]; then
        # fight play: a local fightd (the one already running on port 7777, or
        # one it starts on the default database and stops when you quit), the
        # attack editor logged in to it, "Fight a server bot" (F6) one click
        # away. Without a display it says so in one line and exits 1.
        exec build/bin/fight play
    fi
    say "the game client (fight) was not built (FIGHT_BUILD_CLIENT is off); the"
    say "server is build/bin/fightd, the account and attack tool is build/bin/fight-bot"
    say "(README, 'fight-bot'), and here are the stock attacks:"
    for f in data/attacks/*.json; do
        printf '%-24s ' "$(basename "$f")"
        build/bin/fight-anim attack "$f"
    done
}

# run_ctest DIR TIMEOUT: ctest under an Xvfb of its own for the render tests.
# Xvfb chooses a free display itself (-displayfd) and tells us which, so two
# test runs on one machine never race for one display as `xvfb-run -a` can
# (both pick :99, one loses its server mid-run). The server goes with the run.
run_ctest() (
    dfile=$(mktemp)
    Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp 3>"$dfile" 2>"$LOGS/xvfb.log" &
    xpid=$!
    trap 'kill "$xpid" 2>/dev/null; wait "$xpid" 2>/dev/null; rm -f "$dfile"' EXIT
    tries=0
    while [ ! -s "$dfile" ]; do
        kill -0 "$xpid" 2>/dev/null || { echo "run.sh: Xvfb did not start:"; cat "$LOGS/xvfb.log"; exit 1; }
        tries=$((tries + 1))
        [ "$tries" -le 100 ] || { echo "run.sh: Xvfb named no display in 10 s"; exit 1; }
        sleep 0.1
    done
    DISPLAY=:$(head -n 1 "$dfile")
    export DISPLAY
    echo "run.sh: the render tests draw on Xvfb at $DISPLAY"
    ctest --test-dir "$1" --output-on-failure -j "$JOBS" --timeout "$2"
)

run_ctest_sanitized() {
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        run_ctest build-asan 900
}

cmd_test() {
    PACKAGES="$PACKAGES $TEST_PACKAGES"
    STEPS=3
    [ "$QUICK" -eq 1 ] || STEPS=6
    [ -n "$(missing_packages)" ] && STEPS=$((STEPS + 1))
    install_missing
    step configure "configure build/ (gcc, strict warnings)" configure build -DFIGHT_WERROR=ON
    step build "build build/" cmake --build build -j "$JOBS"
    step test "test build/" run_ctest build 600
    [ "$QUICK" -eq 1 ] && { say "all tests passed (--quick: the sanitizer build was not run)"; return 0; }
    step asan-configure "configure build-asan/ (clang, ASan + UBSan, fuzz harnesses)" \
        configure build-asan \
        -DCMAKE_C_COMPILER=clang -DFIGHT_WERROR=ON -DFIGHT_SANITIZE=ON -DFIGHT_FUZZ=ON \
        -DFIGHT_BUILD_BENCH=OFF
    step asan-build "build build-asan/" cmake --build build-asan -j "$JOBS"
    step asan-test "test build-asan/ (with short fuzz runs)" run_ctest_sanitized
    say "all tests passed"
}

[ $# -ge 1 ] || { say "usage: ./run.sh play|test [--jobs N] [--quick]"; exit 2; }
COMMAND=$1
shift
while [ $# -gt 0 ]; do
    case $1 in
    --jobs)
        [ $# -ge 2 ] || { say "--jobs needs a number"; exit 2; }
        JOBS=$2
        shift 2
        ;;
    --quick) QUICK=1; shift ;;
    *) say "unknown option $1"; exit 2 ;;
    esac
done
case $JOBS in
'' | *[!0-9]* | 0) say "--jobs takes a whole number of at least 1, not \"$JOBS\""; exit 2 ;;
esac

case $COMMAND in
play | test) ;;
*) say "unknown command $COMMAND (play or test)"; exit 2 ;;
esac
mkdir -p "$LOGS"
case $COMMAND in
play) cmd_play ;;
test) cmd_test ;;
esac
