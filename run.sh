#!/bin/sh
# run.sh: the two commands of the README.
#   ./run.sh play   install what is missing, build, open the game's attack editor
#   ./run.sh test   install what is missing, build, run the whole test suite:
#                   the normal build (gcc, warnings as errors), then the ASan + UBSan
#                   build (clang) with short libFuzzer runs of every harness.
# Options after the command: --jobs N (default: all cores), --quick (test: the
# normal build only). Works as root or through sudo on Debian 12.
set -eu

cd "$(dirname "$0")"
ROOT=$(pwd)

PACKAGES="build-essential cmake pkg-config git clang libclang-rt-14-dev
libcjson-dev libglfw3-dev libenet-dev libsqlite3-dev libepoxy-dev libstb-dev
libsodium-dev libcmocka-dev libcglm-dev libassimp-dev assimp-testmodels
libgl1-mesa-dri xvfb xauth sqlite3 libimgui-dev fonts-dejavu-core"

say() { printf '%s\n' "run.sh: $*" >&2; }

install_missing() {
    missing=""
    for p in $PACKAGES; do
        if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
            missing="$missing $p"
        fi
    done
    [ -z "$missing" ] && return 0
    say "installing:$missing"
    if [ "$(id -u)" -eq 0 ]; then
        SUDO=""
    elif command -v sudo >/dev/null 2>&1; then
        SUDO="sudo"
    else
        say "missing packages and neither root nor sudo: install them by hand:$missing"
        exit 1
    fi
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
    # shellcheck disable=SC2086
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing
}

JOBS=$(nproc 2>/dev/null || echo 2)
QUICK=0

build() { # build DIR [cmake options...]
    dir=$1
    shift
    cmake -S "$ROOT" -B "$dir" "$@" >/dev/null
    cmake --build "$dir" -j "$JOBS"
}

cmd_play() {
    build build -DFIGHT_WERROR=ON
    if [ -x build/bin/fight ]; then
        # The attack editor on a stock attack, working on files. (Fights
        # against a local server come with the fight mode.)
        exec build/bin/fight edit
    fi
    say "the game client (fight) was not built (FIGHT_BUILD_CLIENT is off); the"
    say "server is build/bin/fightd, the account and attack tool is build/bin/fight-bot"
    say "(README, 'fight-bot'), and here are the stock attacks:"
    for f in data/attacks/*.json; do
        printf '%-24s ' "$(basename "$f")"
        build/bin/fight-anim attack "$f"
    done
}

cmd_test() {
    build build -DFIGHT_WERROR=ON
    xvfb-run -a -s "-screen 0 1280x720x24" \
        ctest --test-dir build --output-on-failure -j "$JOBS" --timeout 600
    [ "$QUICK" -eq 1 ] && return 0
    say "sanitizer build (clang, ASan + UBSan, fuzz harnesses)"
    build build-asan -DCMAKE_C_COMPILER=clang -DFIGHT_WERROR=ON -DFIGHT_SANITIZE=ON \
        -DFIGHT_FUZZ=ON -DFIGHT_BUILD_BENCH=OFF
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        xvfb-run -a -s "-screen 0 1280x720x24" \
        ctest --test-dir build-asan --output-on-failure -j "$JOBS" --timeout 900
    say "all tests passed"
}

[ $# -ge 1 ] || { say "usage: ./run.sh play|test [--jobs N] [--quick]"; exit 2; }
command=$1
shift
while [ $# -gt 0 ]; do
    case $1 in
    --jobs) JOBS=$2; shift 2 ;;
    --quick) QUICK=1; shift ;;
    *) say "unknown option $1"; exit 2 ;;
    esac
done

install_missing
case $command in
play) cmd_play ;;
test) cmd_test ;;
*) say "unknown command $command (play or test)"; exit 2 ;;
esac
