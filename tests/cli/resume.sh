#!/usr/bin/env bash
# resume.sh - checkpoint and restart of `netfrac run` (issue 17, item 5).
# A run interrupted between load steps (the hidden hook NF_TEST_STOP_AFTER_STEPS
# raises the stop flag as SIGTERM does, deterministically) exits 143 with
# DIR/checkpoint.bin and no results.json; `--resume` continues from it and
# gives the uninterrupted run's h_c/h0 and gamma0 (to 1e-12; in fact bit for
# bit) and the same work counters: interrupted while the notched sample
# loads, while h_c is located, while the un-notched sample loads, and twice
# in a row. The honeycomb case climbs the shift ladder, so Newton's memory
# must be restored for the factorisation counts to agree. Real SIGTERM and
# SIGINT (exit 143, 130) once a periodic checkpoint exists; periodic
# checkpoints leave the path alone and a finished run removes its checkpoint;
# --resume without a checkpoint starts from the beginning; a truncated, a
# corrupted checkpoint and one of another case are refused (exit 2).
# usage: bash resume.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: resume.sh NETFRAC DATA_DIR}
DATA=${2:?usage: resume.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"
show() { sed 's/^/      /' "$1"; }

CASE=(--set network.layers=12 --set network.lattice=hexagonal
    --set strand.nonlinearity=1000 --set solver.threads=1)

# same RESULTS_A RESULTS_B: h_c/h0, gamma0 to 1e-12 relative; the counters equal
same() {
    python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p))["results"] for p in sys.argv[1:3])
for k in ("h_c_over_h0", "gamma0", "gamma0_integrated"):
    assert abs(a[k] - b[k]) <= 1e-12 * abs(a[k]), (k, a[k], b[k])
for k in ("load_steps", "newton_iterations", "factorizations"):
    assert a[k] == b[k], (k, a[k], b[k])
for s in ("notched", "unnotched"):
    for k in ("load_steps", "newton_iterations", "factorizations", "shifted", "step_cuts"):
        assert a["solver"][s][k] == b["solver"][s][k], (s, k, a["solver"][s][k], b["solver"][s][k])
PY
}
# interrupted DIR LOG CODE: exit CODE, a checkpoint, no results.json
interrupted() {
    local dir=$1 log=$2 code=$3 got=$4
    if [ "$got" -eq "$code" ] && [ -s "$dir/checkpoint.bin" ] && [ ! -e "$dir/results.json" ]; then
        return 0
    fi
    echo "      exit $got (expected $code); files: $(ls -A "$dir" 2>/dev/null | tr '\n' ' ')"
    show "$log"
    return 1
}

# 0. the uninterrupted run
a="$tmp/a"
if "$NF" run "${CASE[@]}" --out "$a" >"$tmp/a.out" 2>"$tmp/a.err"; then
    ok "uninterrupted run"
else
    bad "uninterrupted run exits $?"
    show "$tmp/a.err"
    exit 1
fi
read -r notched total shifted < <(python3 -c "
import json; r = json.load(open('$a/results.json'))['results']
print(r['solver']['notched']['load_steps'], r['load_steps'], r['solver']['notched']['shifted'])")
[ "$shifted" -gt 0 ] && ok "the case climbs the shift ladder ($shifted shifted factorisations)" \
    || bad "the case never shifts: Newton's memory is not exercised"

# 1. interrupted at load step N, resumed: the same result
# resume_at NAME N PHASE_WORDS
resume_at() {
    local name=$1 n=$2 words=$3 d="$tmp/$1"
    NF_TEST_STOP_AFTER_STEPS=$n "$NF" run "${CASE[@]}" --out "$d" >"$d.out1" 2>"$d.err1"
    local e=$?
    if interrupted "$d" "$d.err1" 143 $e && grep -q "interrupted: at h/h0 = .*--resume" "$d.err1"; then
        ok "$name: stopped after $n load steps: exit 143, checkpoint.bin, no results.json"
    else
        bad "$name: stopped after $n load steps"
        return
    fi
    "$NF" run "${CASE[@]}" --out "$d" --resume >"$d.out2" 2>"$d.err2"
    e=$?
    if [ $e -ne 0 ]; then
        bad "$name: --resume exits $e"
        show "$d.err2"
        return
    fi
    grep -q "resumed from .*($words" "$d.err2" && ok "$name: resumed in the $words" \
        || { bad "$name: not resumed in the $words"; show "$d.err2"; }
    if same "$a/results.json" "$d/results.json"; then
        ok "$name: h_c/h0, gamma0 (1e-12) and the work counters as uninterrupted"
    else
        bad "$name: the resumed result differs"
    fi
    [ ! -e "$d/checkpoint.bin" ] && ok "$name: the finished run removed its checkpoint" \
        || bad "$name: checkpoint.bin left after the run finished"
}
resume_at notched 10 "notched sample at"
resume_at locating $((notched - 1)) "notched sample, locating h_c"
resume_at unnotched $((notched + 5)) "un-notched sample"

# 2. twice in a row: notched, then un-notched, then to the end
d="$tmp/twice"
NF_TEST_STOP_AFTER_STEPS=5 "$NF" run "${CASE[@]}" --out "$d" >/dev/null 2>"$d.err1"
e1=$?
NF_TEST_STOP_AFTER_STEPS=$((notched + 3)) "$NF" run "${CASE[@]}" --out "$d" --resume \
    >/dev/null 2>"$d.err2"
e2=$?
grep -q "resumed from .*(notched sample at" "$d.err2" && [ "$e1" -eq 143 ] && [ "$e2" -eq 143 ] \
    && grep -q "interrupted: at .*(un-notched sample" "$d.err2" \
    && ok "twice: stopped in the notched, resumed and stopped again in the un-notched sample" \
    || { bad "twice: exits $e1, $e2"; show "$d.err2"; }
"$NF" run "${CASE[@]}" --out "$d" --resume >/dev/null 2>"$d.err3" \
    && grep -q "resumed from .*(un-notched sample" "$d.err3" && same "$a/results.json" "$d/results.json" \
    && ok "twice: the second resume gives the uninterrupted result" \
    || { bad "twice: the second resume"; show "$d.err3"; }

# 3. periodic checkpoints (every poll) leave the path alone; none left at the end;
#    checkpoint_every is not part of the case: resume without it
d="$tmp/often"
"$NF" run "${CASE[@]}" --set solver.checkpoint_every=1e-9 --out "$d" >/dev/null 2>"$d.err" \
    && same "$a/results.json" "$d/results.json" && [ ! -e "$d/checkpoint.bin" ] \
    && [ -z "$(ls -A "$d" | grep '^\.' | grep -vx '\.netfrac')" ] \
    && ok "checkpoints at every load step: the same result, no checkpoint or temporary left" \
    || { bad "checkpoints at every load step"; ls -A "$d"; show "$d.err"; }
d="$tmp/often2"
NF_TEST_STOP_AFTER_STEPS=20 "$NF" run "${CASE[@]}" --set solver.checkpoint_every=1e-9 \
    --out "$d" >/dev/null 2>&1
"$NF" run "${CASE[@]}" --out "$d" --resume >/dev/null 2>"$d.err" \
    && grep -q "resumed from" "$d.err" && same "$a/results.json" "$d/results.json" \
    && ok "resumed without the solver.checkpoint_every of the interrupted run" \
    || { bad "resume with another solver.checkpoint_every"; show "$d.err"; }

# 4. --resume without a checkpoint starts from the beginning
d="$tmp/fresh"
"$NF" run "${CASE[@]}" --out "$d" --resume >/dev/null 2>"$d.err" \
    && grep -q "no .*checkpoint.bin: starting from the beginning" "$d.err" \
    && same "$a/results.json" "$d/results.json" \
    && ok "--resume without a checkpoint: starts from the beginning, the same result" \
    || { bad "--resume without a checkpoint"; show "$d.err"; }

# 5. bad checkpoints are refused (exit 2), the checkpoint left as it was
d="$tmp/bad"
NF_TEST_STOP_AFTER_STEPS=10 "$NF" run "${CASE[@]}" --out "$d" >/dev/null 2>&1
cp "$d/checkpoint.bin" "$tmp/good.bin"
size=$(stat -c %s "$tmp/good.bin")
# refused NAME PATTERN [--set ...]
refused() {
    local name=$1 pattern=$2
    shift 2
    "$NF" run "${CASE[@]}" "$@" --out "$d" --resume >"$d.out" 2>"$d.err"
    local e=$?
    if [ $e -eq 2 ] && grep -q "error: --resume: .*$pattern" "$d.err" && [ ! -e "$d/results.json" ]; then
        ok "$name: refused (exit 2): $(sed -n 's/^netfrac: error: //p' "$d.err" | cut -c1-90)..."
    else
        bad "$name: exit $e"
        show "$d.err"
    fi
}
head -c $((size / 2)) "$tmp/good.bin" >"$d/checkpoint.bin"
refused "truncated to half" "truncated or corrupt"
head -c 40 "$tmp/good.bin" >"$d/checkpoint.bin"
refused "truncated in the header" "truncated"
cp "$tmp/good.bin" "$d/checkpoint.bin"
printf '\x55' | dd of="$d/checkpoint.bin" bs=1 seek=$((size / 2)) conv=notrunc status=none
refused "one byte changed" "corrupt (checksum)"
printf 'not a checkpoint at all, but long enough to hold a header ........................................' \
    >"$d/checkpoint.bin"
refused "another file" "not a netfrac checkpoint"
cp "$tmp/good.bin" "$d/checkpoint.bin"
refused "another case (network.layers=14)" "another case" --set network.layers=14
cmp -s "$tmp/good.bin" "$d/checkpoint.bin" && ok "a refused checkpoint is left as it was" \
    || bad "the refused checkpoint was changed"
"$NF" run "${CASE[@]}" --out "$d" --resume >/dev/null 2>&1 && same "$a/results.json" "$d/results.json" \
    && ok "the good checkpoint still resumes" || bad "the good checkpoint does not resume"

# 6. a strand table edited after the checkpoint is another law: refused
t="$tmp/table"
cp "$DATA/strand_mfjc_table.csv" "$tmp/law.csv"
TAB=(--set strand.law=table --set "strand.table=$tmp/law.csv" --set network.layers=8)
NF_TEST_STOP_AFTER_STEPS=3 "$NF" run "${TAB[@]}" --out "$t" >/dev/null 2>"$t.err1"
if [ $? -eq 143 ] && [ -e "$t/checkpoint.bin" ]; then
    touch -d '+1 minute' "$tmp/law.csv"
    "$NF" run "${TAB[@]}" --out "$t" --resume >/dev/null 2>"$t.err"
    e=$?
    if [ $e -eq 2 ] && grep -q "another case" "$t.err"; then
        ok "an edited strand table: refused (exit 2)"
    else
        bad "an edited strand table: exit $e"
        show "$t.err"
    fi
else
    bad "the table case did not stop with a checkpoint"
    show "$t.err1"
fi

# 6. real signals, once a periodic checkpoint exists: SIGTERM -> 143, SIGINT -> 130
BIG=(--set network.layers=30 --set network.lattice=hexagonal --set strand.nonlinearity=1000
    --set solver.threads=1)
# signalled NAME SIGNAL CODE
signalled() {
    local name=$1 sig=$2 code=$3 d="$tmp/$1"
    "$NF" run "${BIG[@]}" --set solver.checkpoint_every=0.05 --out "$d" >"$d.out" 2>"$d.err" &
    bg=$!
    for _ in $(seq 1 1000); do # up to 10 s
        [ -s "$d/checkpoint.bin" ] && break
        kill -0 "$bg" 2>/dev/null || break
        sleep 0.01
    done
    kill -"$sig" "$bg" 2>/dev/null
    wait "$bg"
    local e=$?
    bg=
    if [ -e "$d/results.json" ]; then
        echo "note  $name: the run finished before the signal (fast machine): not checked"
        return 1
    fi
    if interrupted "$d" "$d.err" "$code" $e; then
        ok "$name: exit $code, checkpoint.bin, no results.json"
    else
        bad "$name"
        return 1
    fi
}
if signalled sigterm TERM 143; then
    d="$tmp/sigterm"
    "$NF" run "${BIG[@]}" --out "$tmp/big" >/dev/null 2>&1
    "$NF" run "${BIG[@]}" --out "$d" --resume >/dev/null 2>"$d.err2" \
        && grep -q "resumed from" "$d.err2" && same "$tmp/big/results.json" "$d/results.json" \
        && ok "sigterm: resumed, the uninterrupted result" \
        || { bad "sigterm: resume"; show "$d.err2"; }
fi
signalled sigint INT 130

summary
