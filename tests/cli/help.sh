#!/usr/bin/env bash
# help.sh - help and version: exit 0 and print something sensible; an unknown
# command or option is a usage error (exit 2).
# usage: bash help.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: help.sh NETFRAC DATA_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
failed=0

# expect NAME CODE TEXT STREAM -- ARGS...: exit CODE and TEXT in STREAM.
expect() {
    local name=$1 code=$2 text=$3 stream=$4
    shift 5
    "$NF" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    local rc=$? why=""
    [ "$rc" -eq "$code" ] || why="exit $rc, expected $code"
    grep -qF -- "$text" "$tmp/$stream" || why="${why:+$why; }$stream lacks '$text'"
    if [ -z "$why" ]; then
        pass=$((pass + 1))
        echo "ok    $name"
    else
        failed=$((failed + 1))
        echo "FAIL  $name: $why"
        sed 's/^/      stdout: /' "$tmp/stdout"
        sed 's/^/      stderr: /' "$tmp/stderr"
    fi
}

expect help            0 "usage: netfrac"        stdout -- --help
expect help_short      0 "commands:"             stdout -- -h
expect run_help        0 "usage: netfrac run"    stdout -- run --help
expect run_help_set    0 "--set section.key"     stdout -- run --help
expect strand_help     0 "usage: netfrac strand" stdout -- strand --help
expect keys_help       0 "usage: netfrac keys"   stdout -- keys --help
expect version         0 "netfrac "              stdout -- --version
expect keys            0 "strand.nonlinearity"   stdout -- keys
expect unknown_command 2 "unknown command"       stderr -- frobnicate
expect unknown_option  2 "unknown option"        stderr -- run --frobnicate
expect no_command      2 "usage: netfrac"        stderr --
expect two_cases       2 "unexpected argument"   stderr -- run a.ini b.ini
expect set_no_value    2 "needs a value"         stderr -- run --set
expect bad_points      2 "--points"              stderr -- strand --points 1

# version looks like a version
if "$NF" --version | grep -qE '^netfrac [0-9]+\.[0-9]+\.[0-9]+'; then
    pass=$((pass + 1))
    echo "ok    version_format"
else
    failed=$((failed + 1))
    echo "FAIL  version_format"
fi

echo "$pass passed, $failed failed"
[ "$failed" -eq 0 ]
