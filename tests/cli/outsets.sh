#!/usr/bin/env bash
# outsets.sh - an output folder holds one command's files (io.h, output sets):
# every command that writes into --out refuses a folder of other files (exit 2,
# --out and a file named, nothing written); a rerun replaces the set listed in
# DIR/.netfrac; a run without an answer removes the previous results; a run
# stopped by a signal leaves the previous set whole beside its checkpoint and
# --resume then replaces it; a staging folder of a killed run is removed; a
# sweep's folder and a run's are not mixed.
# usage: bash outsets.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: outsets.sh NETFRAC DATA_DIR}
DATA=${2:?usage: outsets.sh NETFRAC DATA_DIR}
DATA=$(cd "$DATA" && pwd)
EX=$(cd "$DATA/../../examples" && pwd)
. "$(dirname "$0")/lib/check.sh"
bad() { failed=$((failed + 1)); echo "FAIL  $1"; sed 's/^/      /' "$tmp/stderr" 2>/dev/null; }
small=(--set network.layers=4)

# refused NAME DIR -- CMD...: DIR holds notes.txt; CMD must exit 2 naming
# --out and DIR, and leave DIR holding notes.txt alone, unchanged
refused() {
    local name=$1 dir=$2
    shift 3
    mkdir -p "$dir"
    printf 'precious\n' >"$dir/notes.txt"
    "$NF" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    local rc=$? why=""
    [ "$rc" -eq 2 ] || why="exit $rc"
    grep -qF -- "--out '$dir'" "$tmp/stderr" || why="$why; stderr lacks --out '$dir'"
    grep -qF "notes.txt" "$tmp/stderr" || why="$why; stderr lacks notes.txt"
    [ "$(ls -A "$dir")" = "notes.txt" ] || why="$why; left: $(ls -A "$dir" | tr '\n' ' ')"
    [ "$(cat "$dir/notes.txt")" = "precious" ] || why="$why; notes.txt changed"
    [ -z "$why" ] && ok "$name into a folder of other files: refused" || bad "$name: $why"
}
refused run "$tmp/f_run" -- run "${small[@]}" --out "$tmp/f_run"
refused decay "$tmp/f_decay" -- decay "${small[@]}" --out "$tmp/f_decay"
refused figures "$tmp/f_fig" -- figures "${small[@]}" --out "$tmp/f_fig"
refused export-lammps "$tmp/f_lmp" -- export-lammps "${small[@]}" --out "$tmp/f_lmp"
refused fit-strand "$tmp/f_fs" -- fit-strand "$DATA/case_table.ini" --out "$tmp/f_fs"
refused identify "$tmp/f_id" -- identify "$EX/lab_identify.ini" \
    "$EX/data/pure_shear_measured_invented.csv" --w0 100 --out "$tmp/f_id"
refused predict "$tmp/f_pr" -- predict --out "$tmp/f_pr"
refused sweep "$tmp/f_sw" -- sweep "$EX/sweep_size.ini" --out "$tmp/f_sw"

# a run writes its set and lists it
d="$tmp/out"
"$NF" run "${small[@]}" --set output.vtk=true --out "$d" >/dev/null 2>"$tmp/stderr"
if [ $? -eq 0 ] && head -1 "$d/.netfrac" | grep -qx "netfrac output set 1" &&
    grep -qx "state complete" "$d/.netfrac" && grep -qx "main results.json" "$d/.netfrac" &&
    [ "$(grep -c '^file ' "$d/.netfrac")" -eq 5 ] && [ -z "$(ls -A "$d" | grep '^\.netfrac-new')" ]; then
    ok "run: five files listed in .netfrac (state complete), no staging folder"
else
    bad "run's manifest"
    cat "$d/.netfrac" 2>/dev/null
fi
cp "$d/results.json" "$tmp/first.json"

# stopped by a signal: the previous set stays whole, beside the checkpoint
NF_TEST_STOP_AFTER_STEPS=2 "$NF" run "${small[@]}" --set strand.L_f=7 --out "$d" \
    >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" -eq 143 ] && [ -f "$d/checkpoint.bin" ] && cmp -s "$d/results.json" "$tmp/first.json" &&
    [ -f "$d/critical.vtu" ] && [ -f "$d/notched.csv" ]; then
    ok "stopped: exit 143, the previous set whole beside checkpoint.bin"
else
    bad "stopped: exit $rc; $(ls -A "$d" | tr '\n' ' ')"
fi
# resumed: the new set replaces the old one (no critical.vtu any more)
"$NF" run "${small[@]}" --set strand.L_f=7 --resume --out "$d" >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" -eq 0 ] && ! cmp -s "$d/results.json" "$tmp/first.json" && [ ! -e "$d/critical.vtu" ] &&
    [ ! -e "$d/checkpoint.bin" ] && grep -Eq '"L_f":[[:space:]]*7' "$d/results.json" &&
    [ "$(ls -A "$d" | sort | tr '\n' ' ')" = ".netfrac case.ini notched.csv results.json unnotched.csv " ]; then
    ok "resumed: the new set replaced the old (critical.vtu gone), no checkpoint"
else
    bad "resumed: exit $rc; $(ls -A "$d" | tr '\n' ' ')"
fi

# a staging folder left by a killed run goes with the next run
mkdir "$d/.netfrac-new-KILLED" && printf 'x\n' >"$d/.netfrac-new-KILLED/results.json"
"$NF" run "${small[@]}" --out "$d" >/dev/null 2>"$tmp/stderr"
[ $? -eq 0 ] && [ ! -e "$d/.netfrac-new-KILLED" ] && ok "a killed run's staging folder removed" \
    || bad "staging folder left"

# no answer: the previous set goes (results.json first), nothing stands for it
"$NF" run "${small[@]}" --set solver.h_max_over_h0=1.2 --out "$d" >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" -eq 3 ] && [ -z "$(ls -A "$d")" ]; then
    ok "no answer: exit 3, the previous results removed, the folder empty"
else
    bad "no answer: exit $rc; left: $(ls -A "$d" | tr '\n' ' ')"
fi
# refused input leaves the previous set as it was
"$NF" run "${small[@]}" --out "$d" >/dev/null 2>&1
cp "$d/results.json" "$tmp/first.json"
"$NF" run "${small[@]}" --set strand.L_f=-1 --out "$d" >/dev/null 2>"$tmp/stderr"
rc=$?
[ "$rc" -eq 2 ] && cmp -s "$d/results.json" "$tmp/first.json" \
    && ok "refused input: exit 2, the previous set untouched" || bad "refused input: exit $rc"

# decay replaces a run's set with its own
"$NF" decay --set network.layers=6 --out "$d" >/dev/null 2>"$tmp/stderr"
rc=$?
if [ "$rc" -eq 0 ] && [ -f "$d/decay.csv" ] && [ ! -e "$d/notched.csv" ] && grep -qx "command decay" "$d/.netfrac"; then
    ok "decay into a run's folder: its set replaces the run's"
else
    bad "decay over a run: exit $rc; $(ls -A "$d" | tr '\n' ' ')"
fi

# a sweep's folder and a run's are not mixed
"$NF" sweep "$EX/sweep_size.ini" --out "$d" >/dev/null 2>"$tmp/stderr"
rc=$?
[ "$rc" -eq 2 ] && grep -q "holds the files of netfrac decay" "$tmp/stderr" \
    && ok "sweep into a decay's folder: refused" || bad "sweep into a decay's folder: exit $rc"
mkdir -p "$tmp/sw" && printf 'netfrac output set 1\ncommand sweep\nstate empty\n' >"$tmp/sw/.netfrac"
"$NF" run "${small[@]}" --out "$tmp/sw" >/dev/null 2>"$tmp/stderr"
rc=$?
[ "$rc" -eq 2 ] && grep -q "holds the files of netfrac sweep" "$tmp/stderr" && [ ! -e "$tmp/sw/results.json" ] \
    && ok "run into a sweep's folder: refused" || bad "run into a sweep's folder: exit $rc"

# a folder an earlier netfrac wrote (no manifest, only netfrac's file names,
# results.json among them) is adopted: its files are the previous set and go
lg="$tmp/legacy"
mkdir -p "$lg" && printf '{}\n' >"$lg/results.json" && printf 'x\n' >"$lg/network.png"
"$NF" run "${small[@]}" --out "$lg" >/dev/null 2>"$tmp/stderr"
rc=$?
[ "$rc" -eq 0 ] && [ ! -e "$lg/network.png" ] && grep -q '"gamma0"' "$lg/results.json" &&
    grep -qx "state complete" "$lg/.netfrac" \
    && ok "an earlier netfrac's folder (no manifest): adopted, its files replaced" \
    || bad "legacy folder: exit $rc, left: $(ls -A "$lg" | tr '\n' ' ')"
# ... but not with a file of someone else's in it, which the message names
lg2="$tmp/legacy2"
mkdir -p "$lg2" && printf '{}\n' >"$lg2/results.json" && printf 'x\n' >"$lg2/mydata.csv"
"$NF" run "${small[@]}" --out "$lg2" >/dev/null 2>"$tmp/stderr"
rc=$?
[ "$rc" -eq 2 ] && grep -qF "mydata.csv" "$tmp/stderr" && [ "$(ls -A "$lg2" | tr '\n' ' ')" = "mydata.csv results.json " ] \
    && ok "a netfrac-looking folder with a foreign file: refused, the file named" \
    || bad "legacy folder with a foreign file: exit $rc"

# a sweep folder from before output sets (no manifest): taken over and resumed
"$NF" sweep "$EX/sweep_size.ini" --out "$tmp/lsw" --jobs 2 >/dev/null 2>&1
rm -f "$tmp/lsw/.netfrac"
"$NF" sweep "$EX/sweep_size.ini" --out "$tmp/lsw" --jobs 2 >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
[ "$rc" -eq 0 ] && grep -q "recorded earlier" "$tmp/stdout" && [ -e "$tmp/lsw/.netfrac" ] \
    && ok "an earlier netfrac's sweep folder (no manifest): taken over and resumed" \
    || bad "legacy sweep folder: exit $rc"

summary
