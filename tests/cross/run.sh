#!/bin/sh
# tests/cross/run.sh: the golden hashes on another CPU.
#   tests/cross/run.sh ARCH BUILD_DIR FIXTURE GOLDEN_FILE
# Builds the simulation alone (tests/cross/CMakeLists.txt) with ARCH's cross
# compiler (ARCH-linux-gnu-gcc, Debian's gcc-ARCH-linux-gnu), statically, into
# BUILD_DIR, and runs its sim-golden under qemu-user (qemu-ARCH) on FIXTURE
# (fight-anim golden --fixture) and GOLDEN_FILE. Exit status: sim-golden's,
# or 1 when a tool is missing or the build fails, naming what.
set -eu
[ $# -eq 4 ] || { echo "usage: tests/cross/run.sh ARCH BUILD_DIR FIXTURE GOLDEN_FILE" >&2; exit 2; }
arch=$1 dir=$2 fixture=$3 golden=$4
here=$(cd "$(dirname "$0")" && pwd)
cc=$arch-linux-gnu-gcc
qemu=qemu-$arch
for tool in "$cc" "$qemu"; do
    command -v "$tool" >/dev/null 2>&1 || {
        echo "tests/cross/run.sh: $tool is missing: apt-get install gcc-$arch-linux-gnu qemu-user" \
            "(./run.sh test installs them)" >&2
        exit 1
    }
done
cmake -S "$here" -B "$dir" -DCMAKE_SYSTEM_NAME=Linux -DCMAKE_SYSTEM_PROCESSOR="$arch" \
    -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFIGHT_WERROR=ON >"$dir.log" 2>&1 &&
    cmake --build "$dir" >>"$dir.log" 2>&1 || {
    echo "tests/cross/run.sh: the $arch build failed:" >&2
    tail -n 40 "$dir.log" >&2
    exit 1
}
echo "$(basename "$dir")/sim-golden, built by $($cc --version | head -n 1), run by $($qemu --version | head -n 1):"
exec "$qemu" "$dir/sim-golden" "$fixture" "$golden"
