#!/bin/sh
# Writes docs/programs.md from the programs' own --help (BIN: the folder of
# the built programs): sh tests/programs_doc.sh build/bin > docs/programs.md
# The test test_programs_doc checks the file against the programs, so that
# the two cannot drift: run this after changing an option or a help text.
set -e
BIN=${1:-build/bin}
PROGRAMS="fight fightd fight-bot fight-anim fight-bench"

# The command names a --help lists under "commands:" or "groups:" is not one.
commands() {
    "$BIN/$1" --help | sed -n '/^commands:$/,/^$/p' | sed -n 's/^  \([a-z0-9-]*\)  *.*/\1/p'
}
anchor() { echo "$1" | tr ' ' '-'; }

echo "# The programs and their options"
echo
echo "What each program and each of its commands prints for \`--help\`, as it"
echo "prints it. Every program reads its options from one table"
echo "(common/base/cli.h): \`--opt value\` and \`--opt=value\` both work, a bad"
echo "command line gets one line on standard error naming the option, the value"
echo "and what is allowed, and exit status 2."
echo
echo "This file is made from the programs: \`sh tests/programs_doc.sh build/bin >"
echo "docs/programs.md\`; the test \`test_programs_doc\` fails when it and the"
echo "programs differ."
echo
echo "## Contents"
echo
for p in $PROGRAMS; do
    line="- [$p](#$p)"
    sep=": "
    for c in $(commands "$p"); do
        line="$line$sep[$c](#$(anchor "$p $c"))"
        sep=", "
    done
    echo "$line"
done
for p in $PROGRAMS; do
    echo
    echo "## $p"
    echo
    echo '```text'
    "$BIN/$p" --help
    echo '```'
    for c in $(commands "$p"); do
        echo
        echo "### $p $c"
        echo
        echo '```text'
        "$BIN/$p" "$c" --help
        echo '```'
    done
done
