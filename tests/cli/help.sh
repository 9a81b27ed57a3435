#!/usr/bin/env bash
# help.sh - help and version: exit 0 and print something sensible; an unknown
# command or option is a usage error (exit 2).
# usage: bash help.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: help.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"

# expect NAME CODE TEXT STREAM -- ARGS...: exit CODE and TEXT in STREAM.
expect() {
    local name=$1 code=$2 text=$3 stream=$4
    shift 5
    # stdout capped: a wrongly accepted huge --points must not fill the disk
    "$NF" "$@" 2>"$tmp/stderr" | head -c 1000000 >"$tmp/stdout"
    local rc=${PIPESTATUS[0]} why=""
    [ "$rc" -eq "$code" ] || why="exit $rc, expected $code"
    grep -qF -- "$text" "$tmp/$stream" || why="${why:+$why; }$stream lacks '$text'"
    verdict "$name" "$why" "$tmp/stdout" "$tmp/stderr"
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
# integer options: overflow and out-of-range values are refused, naming the
# option, the value and the allowed range
expect points_overflow 2 "--points '99999999999999999999': expected an integer in [2, 1000000]" \
    stderr -- strand --points 99999999999999999999
expect points_blank    2 "--points ' 5': expected an integer in [2, 1000000]" \
    stderr -- strand "--points= 5"
expect points_plus     2 "--points '+5': expected an integer in [2, 1000000]" \
    stderr -- strand --points +5
expect points_too_many 2 "--points '1000001': expected an integer in [2, 1000000]" \
    stderr -- strand --points 1000001
expect jobs_overflow   2 "--jobs '99999999999999999999': expected an integer in [1, 1024]" \
    stderr -- sweep none.ini --jobs 99999999999999999999
expect table_points_overflow 2 \
    "--table-points '99999999999999999999': expected an integer in [10, 10000000]" \
    stderr -- export-lammps --table-points 99999999999999999999
expect table_points_few 2 "--table-points '9': expected an integer in [10, 10000000]" \
    stderr -- export-lammps --table-points 9

# the largest --points is accepted: a header and 1000000 rows
rows=$("$NF" strand --points=1000000 2>/dev/null | wc -l)
[ "$rows" -eq 1000001 ] && ok "points_max" || bad "points_max: $rows lines, expected 1000001"

# version looks like a version
"$NF" --version | grep -qE '^netfrac [0-9]+\.[0-9]+\.[0-9]+' && ok "version_format" ||
    bad "version_format"

summary
