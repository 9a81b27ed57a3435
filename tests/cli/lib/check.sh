# check.sh - what the CLI test scripts share (sourced): a temporary folder
# $tmp removed at exit (kept, and named, with KEEP=1), $bg (a background
# process of the script, killed at exit while set), the counters, ok/bad to
# record a check, verdict to record one with its reasons, exits0 to check that
# a command succeeds, and summary to print the counts and exit non-zero if any
# check failed. A script may redefine bad or the EXIT trap after it.
tmp=$(mktemp -d)
bg=  # a background process of the script, killed at exit while set
stop_bg() { [ -n "$bg" ] && kill -KILL "$bg" 2>/dev/null; }
if [ -n "${KEEP:-}" ]; then
    echo "keeping $tmp"
    trap 'stop_bg' EXIT
else
    trap 'stop_bg; rm -rf "$tmp"' EXIT
fi
pass=0
failed=0
ok() { pass=$((pass + 1)); echo "ok    $1"; }
bad() { failed=$((failed + 1)); echo "FAIL  $1"; }
# verdict NAME WHY [FILE...]: ok NAME when WHY is empty, else bad "NAME: WHY"
# with each FILE shown below it, its lines prefixed by the file's name.
verdict() {
    local name=$1 why=$2 f
    shift 2
    if [ -z "$why" ]; then
        ok "$name"
    else
        bad "$name: $why"
        for f in "$@"; do sed "s/^/      $(basename "$f"): /" "$f"; done
    fi
}
# exits0 NAME ARGS...: netfrac ($NF) run with ARGS, its stdout in $tmp/stdout
# and its stderr in $tmp/stderr: ok "NAME exits 0", or bad with the exit
# code and the stderr.
exits0() {
    local name=$1 rc
    shift
    "$NF" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    verdict "$name exits 0" "$([ "$rc" -eq 0 ] || echo "exit $rc")" "$tmp/stderr"
}
summary() {
    echo "$pass passed, $failed failed"
    [ "$failed" -eq 0 ]
}
