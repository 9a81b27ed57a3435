# check.sh - what the CLI test scripts share (sourced): a temporary folder
# $tmp removed at exit (kept, and named, with KEEP=1), the counters, ok/bad
# to record a check, and summary to print the counts and exit non-zero if
# any check failed. A script may redefine bad or the EXIT trap after it.
tmp=$(mktemp -d)
[ -n "${KEEP:-}" ] && echo "keeping $tmp" || trap 'rm -rf "$tmp"' EXIT
pass=0
failed=0
ok() { pass=$((pass + 1)); echo "ok    $1"; }
bad() { failed=$((failed + 1)); echo "FAIL  $1"; }
summary() {
    echo "$pass passed, $failed failed"
    [ "$failed" -eq 0 ]
}
