#!/usr/bin/env bash
# sweep_resume.sh - a sweep killed after its first recorded case resumes:
# the rerun skips what was recorded, runs the rest, and in the end every
# case appears exactly once in results.jsonl and results.csv, none lost.
# The kill is SIGKILL of the sweep (no chance to clean up); its workers die
# with it (PR_SET_PDEATHSIG) and leave no orphans.
# A case recorded as failed (here: its results.json could not be written) is
# run again on resume, and its old line replaced: one final line per case.
# A symbolic link in place of results.jsonl or results.csv is refused.
# usage: bash sweep_resume.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: sweep_resume.sh NETFRAC DATA_DIR}
DATA=${2:?usage: sweep_resume.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"

cat >"$tmp/six.ini" <<'INI'
[network]
layers = 6
[sweep]
network.lattice = triangular, square, hexagonal
strand.nonlinearity = 10, 1000
INI
out="$tmp/out"

# 1. start, wait for the first recorded line, kill -9
"$NF" sweep "$tmp/six.ini" --out "$out" --jobs 2 >"$tmp/run1.out" 2>"$tmp/run1.err" &
bg=$!
for _ in $(seq 1 1000); do # up to 10 s
    [ -s "$out/results.jsonl" ] && break
    kill -0 "$bg" 2>/dev/null || break
    sleep 0.01
done
kill -KILL "$bg" 2>/dev/null
wait "$bg" 2>/dev/null
bg=
n1=$(wc -l <"$out/results.jsonl" 2>/dev/null || echo 0)
if [ "$n1" -ge 1 ]; then ok "killed after $n1 of 6 cases recorded"; else bad "nothing recorded before the kill"; fi
[ "$n1" -lt 6 ] || echo "note  the sweep finished before the kill (fast machine): resume still checked"
sleep 0.3
if pgrep -f "$out/cases" >/dev/null; then bad "workers left running after the kill"; else ok "no orphan workers"; fi

# 2. rerun: resumes
if "$NF" sweep "$tmp/six.ini" --out "$out" --jobs 2 >"$tmp/run2.out" 2>"$tmp/run2.err"; then
    ok "rerun exits 0"
else
    bad "rerun exits $?"
    sed 's/^/      /' "$tmp/run2.err"
fi
grep -q "$n1 recorded earlier" "$tmp/run2.out" && ok "rerun skips the $n1 recorded cases" \
    || { bad "rerun does not report $n1 recorded earlier"; sed 's/^/      /' "$tmp/run2.out"; }

# 3. every case exactly once, in both files
if python3 - "$out" "$tmp/six.ini" "$NF" <<'PY'; then
import csv, json, subprocess, sys
out, sweep, nf = sys.argv[1:4]
ids = [l.split()[0] for l in subprocess.run([nf, "sweep", sweep, "--list"], capture_output=True,
       text=True, check=True).stdout.splitlines()[1:]]
assert len(ids) == 6 and len(set(ids)) == 6, ids
recs = [json.loads(l) for l in open(out + "/results.jsonl")]
got = [r["id"] for r in recs]
assert sorted(got) == sorted(ids), (got, ids)          # each once, none lost
assert all(r["status"] == "ok" and r["outcome"] == "rupture" for r in recs), recs
rows = list(csv.DictReader(open(out + "/results.csv")))
assert sorted(r["id"] for r in rows) == sorted(ids), rows
for r in recs:
    assert r["alpha"] > 0 and r["gamma0"] > 0, r
PY
    ok "each of the 6 cases exactly once in results.jsonl and results.csv"
else
    bad "results after resume"
fi

# 4. a third run has nothing to do
"$NF" sweep "$tmp/six.ini" --out "$out" --jobs 2 >"$tmp/run3.out" 2>&1
grep -q "6 recorded earlier, 0 run now" "$tmp/run3.out" && ok "third run: nothing to do" \
    || { bad "third run"; sed 's/^/      /' "$tmp/run3.out"; }
[ "$(wc -l <"$out/results.jsonl")" -eq 6 ] && ok "still 6 lines" || bad "lines added"

# 5. failed cases are run again on resume, ok ones are not. The failure is
# one of the environment, as a full disk would be: the case's results.json
# cannot be written (a directory is in the way); then it is removed.
cp "$DATA/sweep_two_cases.ini" "$tmp/two.ini"
tout="$tmp/two_out"
id2=$("$NF" sweep "$tmp/two.ini" --list | sed -n 3p | cut -d' ' -f1)
mkdir -p "$tout/cases/$id2/results.json"
printf 'netfrac output set 1\ncommand sweep\nstate empty\n' >"$tout/.netfrac" # a sweep's folder
"$NF" sweep "$tmp/two.ini" --out "$tout" --jobs 2 >"$tmp/t1.out" 2>"$tmp/t1.err"
code=$?
[ "$code" -eq 4 ] && grep -q "(1 ok, 1 failed)" "$tmp/t1.out" &&
    grep -q "\"$id2\",\"status\":\"failed\"" "$tout/results.jsonl" \
    && ok "results.json blocked: 1 ok, 1 failed, exit 4" \
    || { bad "first run: exit $code"; sed 's/^/      /' "$tmp/t1.out" "$tmp/t1.err"; }
# rerun while the cause is still there: the case fails again, and its earlier
# failure line gives way to the new one (one final line per case)
"$NF" sweep "$tmp/two.ini" --out "$tout" --jobs 2 >"$tmp/t1b.out" 2>&1
code=$?
[ "$code" -eq 4 ] && [ "$(wc -l <"$tout/results.jsonl")" -eq 2 ] &&
    [ "$(grep -c "\"$id2\",\"status\":\"failed\"" "$tout/results.jsonl")" -eq 1 ] \
    && ok "a rerun that fails again: one failure line for the case (the new one), exit 4" \
    || { bad "rerun failing again: exit $code"; cat "$tout/results.jsonl"; }
rmdir "$tout/cases/$id2/results.json" # the failure's cause is gone
"$NF" sweep "$tmp/two.ini" --out "$tout" --jobs 2 >"$tmp/t2.out" 2>"$tmp/t2.err"
code=$?
[ "$code" -eq 0 ] && grep -q "1 recorded earlier, 1 run now (1 ok, 0 failed)" "$tmp/t2.out" &&
    grep -q "1 cases recorded as failed earlier were run again" "$tmp/t2.out" \
    && ok "resume runs the failed case again, not the ok one; exit 0" \
    || { bad "second run: exit $code"; sed 's/^/      /' "$tmp/t2.out" "$tmp/t2.err"; }
if python3 - "$tout" "$id2" <<'PY'; then
import csv, json, sys
out, id2 = sys.argv[1:3]
recs = [json.loads(l) for l in open(out + "/results.jsonl")]
assert len(recs) == 2 and len({r["id"] for r in recs}) == 2, recs  # one line per case
assert id2 in {r["id"] for r in recs}, recs
assert all(r["status"] == "ok" and r["alpha"] > 0 for r in recs), recs
rows = list(csv.DictReader(open(out + "/results.csv")))
assert sorted(r["id"] for r in rows) == sorted(r["id"] for r in recs), rows
assert all(r["status"] == "ok" for r in rows), rows
PY
    ok "one final line per case in results.jsonl and results.csv, both ok"
else
    bad "results after retrying the failed case"
fi
"$NF" sweep "$tmp/two.ini" --out "$tout" --jobs 2 >"$tmp/t3.out" 2>&1
grep -q "2 recorded earlier, 0 run now" "$tmp/t3.out" && ok "then nothing to do" \
    || { bad "third run"; sed 's/^/      /' "$tmp/t3.out"; }

# 6. a symbolic link in place of results.jsonl or results.csv is refused, not
# followed (no append, truncation or rewrite through it) nor replaced
for f in results.jsonl results.csv; do
    lout="$tmp/link_out_$f"
    mkdir -p "$lout"
    printf 'netfrac output set 1\ncommand sweep\nstate empty\n' >"$lout/.netfrac" # a sweep's folder
    printf 'precious\n' >"$tmp/victim_$f"
    ln -s "$tmp/victim_$f" "$lout/$f"
    "$NF" sweep "$tmp/two.ini" --out "$lout" --jobs 2 >"$tmp/l.out" 2>"$tmp/l.err"
    code=$?
    if [ "$code" -eq 1 ] && grep -qF "$lout/$f' is a symbolic link" "$tmp/l.err" &&
        [ "$(cat "$tmp/victim_$f")" = "precious" ] && [ -L "$lout/$f" ] &&
        [ ! -e "$lout/cases/$id2/results.json" ]; then
        ok "$f a symbolic link: refused (exit 1), its target untouched, nothing run"
    else
        bad "$f a symbolic link: exit $code, target: $(head -c 200 "$tmp/victim_$f")"
        sed 's/^/      /' "$tmp/l.err"
    fi
done
# a torn last line in a linked file: not truncated through the link either
printf 'precious' >"$tmp/victim_torn"
mkdir -p "$tmp/link_torn"
printf 'netfrac output set 1\ncommand sweep\nstate empty\n' >"$tmp/link_torn/.netfrac"
ln -s "$tmp/victim_torn" "$tmp/link_torn/results.jsonl"
"$NF" sweep "$tmp/two.ini" --out "$tmp/link_torn" >/dev/null 2>&1
[ $? -eq 1 ] && [ "$(cat "$tmp/victim_torn")" = "precious" ] && [ -L "$tmp/link_torn/results.jsonl" ] \
    && ok "torn linked results.jsonl: refused, untouched" || bad "torn linked results.jsonl"

summary
