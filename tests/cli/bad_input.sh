#!/usr/bin/env bash
# bad_input.sh - every bad input is refused: non-zero exit, a message on
# stderr naming the key and the bad value, and no results.json; the same for
# strand, decay, sweep, identify and fit-strand (expect_cmd: exit 2 unless
# said, nothing written at all: no --out folder, nothing on stdout).
# usage: bash bad_input.sh PATH/TO/netfrac TESTS/DATA/DIR
set -u
NF=${1:?usage: bad_input.sh NETFRAC DATA_DIR}
DATA=${2:?usage: bad_input.sh NETFRAC DATA_DIR}
. "$(dirname "$0")/lib/check.sh"
WRAP=""   # a command to run netfrac under (limited: a 2 GB address space)
MAX_MS="" # if set: the refusal must come within this many milliseconds
EXIT=""   # if set: the exit code expected
limited() { (ulimit -v 2000000 && "$@"); }

# expect NAME KEY VALUE -- ARGS...: `netfrac run ARGS --out DIR` must fail
# with KEY and VALUE in stderr and leave no DIR/results.json.
expect() {
    local name=$1 key=$2 value=$3
    shift 4
    local out="$tmp/out_$name" why=""
    local t0=$(date +%s%N)
    $WRAP "$NF" run "$@" --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
    local rc=$?
    local ms=$((($(date +%s%N) - t0) / 1000000))
    [ "$rc" -ne 0 ] || why="exit code 0"
    [ -z "$MAX_MS" ] || [ "$ms" -le "$MAX_MS" ] || why="${why:+$why; }took $ms ms (> $MAX_MS)"
    [ -z "$EXIT" ] || [ "$rc" -eq "$EXIT" ] || why="${why:+$why; }exit $rc, not $EXIT"
    grep -qF -- "$key" "$tmp/stderr" || why="${why:+$why; }stderr lacks '$key'"
    grep -qF -- "$value" "$tmp/stderr" || why="${why:+$why; }stderr lacks '$value'"
    [ ! -e "$out/results.json" ] || why="${why:+$why; }$out/results.json exists"
    verdict "$name (exit $rc)" "$why" "$tmp/stderr"
}

printf '# decreasing force in row 4\nlength,force\n1,0\n2,0.5\n3,0.4\n4,1\n' >"$tmp/nonmonotone.csv"
printf '[strand]\nf_f = 2\n[network]\nlatice = square\n' >"$tmp/typo.ini"

expect unknown_key        strand.foo        strand.foo     -- --set strand.foo=1
expect unknown_key_file   network.latice    typo.ini       -- "$tmp/typo.ini"
expect unknown_section    '[mesh]'          mesh.size      -- --set mesh.size=3
expect unknown_lattice    network.lattice   kagome         -- --set network.lattice=kagome
expect L0_negative        strand.L0         "'-1'"         -- --set strand.L0=-1
expect L0_zero            strand.L0         "'0'"          -- --set strand.L0=0
expect stretch_f_one      strand.stretch_f  "'1'"          -- --set strand.stretch_f=1
expect stretch_f_half     strand.stretch_f  "'0.5'"        -- --set strand.stretch_f=0.5
expect nonlinearity_zero  strand.nonlinearity "'0'"        -- --set strand.nonlinearity=0
expect nonlinearity_neg   strand.nonlinearity "'-2'"       -- --set strand.nonlinearity=-2
# extreme values that once passed (UB in the lattice): refused with the range
# PETSc options on the command line: refused when too many, never cut short
expect petsc_cli_long     "PETSc options"   "4095 characters" -- --set solver.backend=petsc \
    --set network.layers=4 $(for i in $(seq 300); do printf -- '-ksp_rtol 1e-12 '; done)
expect petsc_cli_words    "PETSc options"   "510 words"     -- --set solver.backend=petsc \
    --set network.layers=4 $(for i in $(seq 260); do printf -- '-ksp_type cg '; done)
# a path that the echoed case.ini could not read back (inline comment, newline)
expect table_semicolon    strand.table      "'a;b.csv'"     -- --set strand.law=table --set "strand.table=a;b.csv"
expect table_hash         strand.table      "'a#b.csv'"     -- --set strand.law=table --set "strand.table=a#b.csv"
expect table_newline      strand.table      "control characters" -- --set strand.law=table --set "strand.table=$(printf 'a\nb.csv')"
expect L_f_huge           strand.L_f        "'1e308': out of range (expected a real in [1e-30, 1e+30]" \
                                                              -- --set strand.L_f=1e308
expect stretch_f_huge     strand.stretch_f  "'1e308': out of range (expected a real in (1, 1000000]" \
                                                              -- --set strand.stretch_f=1e308
expect L0_tiny            strand.L0         "'1e-31'"      -- --set strand.L0=1e-31
expect f_f_huge           strand.f_f        "'1e308': out of range (expected a real in [1e-30, 1e+30]" \
                                                              -- --set strand.f_f=1e308
expect f_f_subnormal      strand.f_f        "'1e-320': out of range" -- --set strand.f_f=1e-320
expect nonlinearity_huge  strand.nonlinearity "'1e308': out of range (expected a real in [1e-06," \
                                                              -- --set strand.nonlinearity=1e308
expect nonlinearity_tiny  strand.nonlinearity "'1e-300': out of range" \
                                                              -- --set strand.nonlinearity=1e-300
expect K2_huge            strand.K2         "'1e308'"      -- --set strand.K1=0.01 --set strand.K2=1e308 \
                                                              --set strand.Lx=1 --set strand.L0=0.2
# the 3D keys with a 2D lattice (only their defaults are accepted)
expect thickness_2d       network.thickness "'3': only a 3D lattice" -- --set network.thickness=3
expect z_faces_2d         network.z_faces   "'free': only a 3D lattice" -- --set network.lattice=square \
                                                              --set network.z_faces=free
expect malformed_number   strand.f_f        "'1.0x'"       -- --set strand.f_f=1.0x
expect malformed_in_file  strand.f_f        "1.0x"         -- "$DATA/case_bad_number.ini"
expect layers_too_few     network.layers    "'3'"          -- --set network.layers=3
expect dh_below_resolution solver.dh_initial 1e-300        -- --set network.layers=4 \
                                                              --set solver.dh_min=1e-300 \
                                                              --set solver.dh_initial=1e-300 \
                                                              --set solver.dh_max=1e-300
expect missing_table      strand.table      missing.csv    -- --set strand.law=table \
                                                              --set "strand.table=$tmp/missing.csv"
expect nonmonotone_table  strand.table      nonmonotone.csv -- --set strand.law=table \
                                                              --set "strand.table=$tmp/nonmonotone.csv"
# the table reader: only a regular file within 64 MiB, read as text
expect table_device       strand.table      "/dev/zero: not a regular file" -- \
                                                              --set strand.law=table --set strand.table=/dev/zero
printf 'length,force\n1,0\n2,1\n3,2\n4,3\n' >"$tmp/big.csv"
truncate -s 67108865 "$tmp/big.csv"
expect table_too_large    strand.table      "big.csv: 67108865 bytes, larger than the limit" -- \
                                                              --set strand.law=table --set "strand.table=$tmp/big.csv"
printf 'length,force\n1,0\n2,1\0,9\n3,2\n4,3\n' >"$tmp/nul.csv"
expect table_nul_byte     strand.table      "nul.csv: line 3: NUL byte" -- \
                                                              --set strand.law=table --set "strand.table=$tmp/nul.csv"
expect missing_case_file  "case file"       nowhere.ini    -- "$tmp/nowhere.ini"
expect L0_and_stretch_f   strand.L0         strand.stretch_f -- --set strand.L0=0.1 \
                                                              --set strand.stretch_f=8
# a case key must not run a program or write outside --out (PETSc's option
# database can do both); refused at parsing, whatever the backend
printf '#!/bin/sh\ntouch "%s/ran"\n' "$tmp" >"$tmp/evil.sh"
chmod +x "$tmp/evil.sh"
expect petsc_debugger     solver.petsc_options -start_in_debugger -- --set solver.backend=petsc \
                                                              --set "solver.petsc_options=-start_in_debugger $tmp/evil.sh"
expect petsc_log_view     solver.petsc_options -log_view   -- \
                                                              --set "solver.petsc_options=-log_view :$tmp/log.txt"
printf '[solver]\nbackend = petsc\npetsc_options = -ksp_rtol 1e-9 -options_file %s/evil.sh\n' \
    "$tmp" >"$tmp/evil.ini"
expect petsc_options_file solver.petsc_options -options_file -- "$tmp/evil.ini"
for f in ran log.txt; do
    if [ -e "$tmp/$f" ]; then
        failed=$((failed + 1))
        echo "FAIL  petsc options: $tmp/$f was written"
    fi
done
# coarse layouts outside those validated against full networks (this one gave
# alpha 0.773 for the full network's 0.696, exit 0)
expect coarse_fine_radius network.coarse_fine_radius "'1': below the layouts validated" -- \
                                                              --set network.coarse=auto --set network.coarse_max_level=24 \
                                                              --set network.coarse_fine_radius=1 \
                                                              --set network.coarse_level_width=2 --set network.layers=64
expect coarse_level_width network.coarse_level_width "'4': below the layouts validated" -- \
                                                              --set network.coarse=auto --set network.coarse_level_width=4
expect coarse_max_level   network.coarse_max_level "'13': above the layouts validated" -- \
                                                              --set network.coarse=auto --set network.coarse_max_level=13

# memory: a sample that cannot fit is refused before it is built, with the
# keys, the estimate and the limit (under a 2 GB address space, so that a
# regression fails at once instead of filling the machine's memory)
WRAP=limited MAX_MS=3000 EXIT=2
expect memory_wide_2d     "network.width_ratio = 1e+06" "refused before building it" -- \
                                                              --set network.width_ratio=1e6
expect memory_thick_3d    "network.thickness = 100000" "GB of the address-space limit (ulimit -v)" -- \
                                                              --set network.lattice=bcc --set network.thickness=100000 \
                                                              --set network.layers=4
expect memory_coarse_wide "network.width_ratio = 1e+06 with network.coarse = auto" \
                                                              "refused before building it" -- \
                                                              --set network.coarse=auto --set network.width_ratio=1e6
expect memory_coarse_grid "network.layers = 100000" "grid of sites" -- --set network.coarse=auto \
                                                              --set network.lattice=bcc --set network.layers=100000
WRAP="" MAX_MS="" EXIT=""
# ... while what is built coarse-grained is judged by its own size: the
# 4,000-layer reference (29,171 nodes for 28 million) gets past the build
# under the same limit (and stops at once: no rupture below h/h0 = 1.02)
limited "$NF" run --set network.coarse=auto --set network.layers=4000 \
    --set solver.h_max_over_h0=1.02 --out "$tmp/ref" >/dev/null 2>"$tmp/stderr"
rc=$?
why=""
[ "$rc" -eq 3 ] && grep -q "no rupture" "$tmp/stderr" || why="exit $rc"
verdict "memory_coarse_reference (exit 3, built)" "$why" "$tmp/stderr"

# expect_cmd NAME KEY VALUE CMD -- ARGS...: `netfrac CMD ARGS --out DIR`
# (strand: no --out) must exit with $EXIT (default 2), name KEY and VALUE on
# stderr, print nothing on stdout and leave no DIR
expect_cmd() {
    local name=$1 key=$2 value=$3 cmd=$4
    shift 5
    local out="$tmp/out_${cmd}_$name" why="" want=${EXIT:-2}
    local o=(--out "$out")
    [ "$cmd" = strand ] && o=()
    "$NF" "$cmd" "$@" "${o[@]}" >"$tmp/stdout" 2>"$tmp/stderr"
    local rc=$?
    [ "$rc" -eq "$want" ] || why="exit $rc, not $want"
    grep -qF -- "$key" "$tmp/stderr" || why="${why:+$why; }stderr lacks '$key'"
    grep -qF -- "$value" "$tmp/stderr" || why="${why:+$why; }stderr lacks '$value'"
    [ ! -s "$tmp/stdout" ] || why="${why:+$why; }stdout not empty"
    [ ! -e "$out" ] || why="${why:+$why; }$out written: $(ls -A "$out" | tr '\n' ' ')"
    verdict "$cmd $name (exit $rc)" "$why" "$tmp/stderr"
}
EX=$(cd "$DATA/../../examples" && pwd)
CURVE="$EX/data/pure_shear_measured_invented.csv"
LAB="$EX/lab_identify.ini"
TAB="$DATA/case_table.ini"
printf '[sweep]\nstrand.L_f = 1, 2\n' >"$tmp/sw_ok.ini"
printf '[sweep]\nstrand.foo = 1, 2\n' >"$tmp/sw_unknown.ini"
printf '[sweep]\nstrand.L_f = lin(1,2,0)\n' >"$tmp/sw_lin0.ini"
printf '[sweep]\nstrand.L_f = log(-1,2,3)\n' >"$tmp/sw_logneg.ini"
printf '[sweep]\nnetwork.lattice = square, kagome\n' >"$tmp/sw_lattice.ini"
printf '[base]\nstrand.L0 = -1\n[sweep]\nstrand.L_f = 1, 2\n' >"$tmp/sw_base.ini"
printf 'h,force\n1,2\n' >"$tmp/short.csv"

expect_cmd points_one      --points "'1'"              strand -- --points 1
expect_cmd points_text     --points "'abc'"            strand -- --points abc
expect_cmd points_huge     --points "'1000001'"        strand -- --points 1000001
expect_cmd law_unknown     strand.law "'foo'"          strand -- --set strand.law=foo
expect_cmd K1_negative     strand.K1 "'-1'"            strand -- --set strand.K1=-1
expect_cmd option_unknown  --bogus "netfrac strand"    strand -- --bogus
expect_cmd step_min_zero   decay.step_min "'0'"        decay -- --set decay.step_min=0
expect_cmd stiffness_neg   decay.stiffness "'-1'"      decay -- --set decay.stiffness=-1
expect_cmd key_unknown     decay.foo "valid keys in [decay]" decay -- --set decay.foo=1
expect_cmd step_max_text   decay.step_max "'abc'"      decay -- --set decay.step_max=abc
expect_cmd key_unknown     strand.foo sw_unknown.ini   sweep -- "$tmp/sw_unknown.ini"
expect_cmd lin_n_zero      strand.L_f "n = '0'"        sweep -- "$tmp/sw_lin0.ini"
expect_cmd log_negative    strand.L_f "log(-1,2,3)"    sweep -- "$tmp/sw_logneg.ini"
expect_cmd lattice_unknown network.lattice "'kagome'"  sweep -- "$tmp/sw_lattice.ini"
expect_cmd section_unknown "[base]" base.strand.L0     sweep -- "$tmp/sw_base.ini"
expect_cmd jobs_zero       --jobs "'0'"                sweep -- "$tmp/sw_ok.ini" --jobs 0
expect_cmd jobs_huge       --jobs "'2000'"             sweep -- "$tmp/sw_ok.ini" --jobs 2000
EXIT=1 expect_cmd file_missing "sweep file" nowhere.ini sweep -- "$tmp/nowhere.ini"
expect_cmd w0_negative     --w0 "'-1'"                 identify -- "$LAB" "$CURVE" --w0 -1
expect_cmd w0_text         --w0 "'abc'"                identify -- "$LAB" "$CURVE" --w0 abc
expect_cmd h0_zero         --h0 "'0'"                  identify -- "$LAB" "$CURVE" --w0 100 --h0 0
expect_cmd model_unknown   --model "'foo'"             identify -- "$LAB" "$CURVE" --w0 100 --model foo
expect_cmd length_unit_neg --length-unit "'-2'"        identify -- "$LAB" "$CURVE" --w0 100 --length-unit -2
expect_cmd force_unit_inf  --force-unit "'inf'"        identify -- "$LAB" "$CURVE" --w0 100 --force-unit inf
expect_cmd curve_short     short.csv "1 data rows"     identify -- "$LAB" "$tmp/short.csv" --w0 100
expect_cmd curve_device    /dev/zero "not a regular file" identify -- "$LAB" /dev/zero --w0 100
expect_cmd f_f_negative    strand.f_f "'-1'"           identify -- "$LAB" "$CURVE" --w0 100 --set strand.f_f=-1
EXIT=1 expect_cmd curve_missing nowhere.csv "cannot open" identify -- "$LAB" "$tmp/nowhere.csv" --w0 100
expect_cmd law_not_table   strand.law mfjc             fit-strand -- "$TAB" --set strand.law=mfjc
expect_cmd table_malformed strand.table "line 4"       fit-strand -- "$TAB" --set "strand.table=$DATA/strand_malformed.csv"
expect_cmd table_few       strand.table "3 data rows"  fit-strand -- "$TAB" --set "strand.table=$DATA/strand_few.csv"
expect_cmd unit_zero       strand.table_length_unit "'0'" fit-strand -- "$TAB" --set strand.table_length_unit=0
expect_cmd option_unknown  --bogus "unknown option"    fit-strand -- "$TAB" --bogus
EXIT=1 expect_cmd table_missing strand.table "cannot open" fit-strand -- "$TAB" --set "strand.table=$tmp/nowhere.csv"

echo "$pass passed, $failed failed (the bad-input catalogue: $((pass + failed)) cases over run, strand, decay, sweep, identify and fit-strand)"
[ "$failed" -eq 0 ]
