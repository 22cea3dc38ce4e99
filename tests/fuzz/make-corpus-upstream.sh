#!/bin/sh
# tests/fuzz/make-corpus-upstream.sh - (re)build the seed corpus of the upstream-file targets
# (fuzz_upstream_eqs, fuzz_upstream_modal; docs/robustness.md section 1): the small matrix files of cases/*/ref
# and tests/data (under 64 KB, alone and in the pairs the programs read), and a one-coordinate system with
# load equations assembled here with flmat from tests/data/rha/sdof. Input layout (fuzz_upstream_files in
# fuzz_common.h): a control byte, a file, optionally a second file. Needs the release build (make); called by
# make-corpus.sh, runnable alone.
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
C=tests/fuzz/corpus
F=bin/flmat
tmp=$(mktemp -d "${TMPDIR:-/tmp}/flcorpus-up.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# seed DIR NAME CONTROL FILE [FILE2]: the control byte (octal escape) then the file(s)
seed() {
    d=$1 n=$2 c=$3
    shift 3
    { printf "\\$c"; cat "$@"; } >"$C/$d/$n"
}

# ---- equations and load equations
d=fuzz_upstream_eqs
rm -rf "${C:?}/$d"
mkdir -p "$C/$d"
S=tests/data/rha/sdof
A="--attr MACH=0.5 --attr VEL=100 --attr RHO=1 --attr Q=5000 --attr REFC=2"
mk() { n=$1; shift; SOURCE_DATE_EPOCH=1800000000 "$F" import --from csv "$S/$n.csv" $A "$@" >/dev/null; }
mk KHH -o "$tmp/eom.flm" --kind eom
for m in MHH BHH; do mk $m --append "$tmp/eom.flm" -o "$tmp/eom.flm"; done
mk C3 --append "$tmp/eom.flm" -o "$tmp/eom.flm" --attr KFREQ=0
mk C3 --append "$tmp/eom.flm" -o "$tmp/eom.flm" --attr KFREQ=0.5
# aerodynamic stiffness and damping at two reduced frequencies (qr needs them; fl_eqs_read interpolates them)
printf 'M4,x\nx,-20\n' >"$tmp/M4.csv"
printf 'M5,x\nx,3\n' >"$tmp/M5.csv"
printf 'LM4,x\nX,0.5\nSPRING,1\nMINUS X,2\n' >"$tmp/LM4.csv"
S=$tmp mk M4 --append "$tmp/eom.flm" -o "$tmp/eom.flm" --attr KFREQ=0
S=$tmp mk M4 --append "$tmp/eom.flm" -o "$tmp/eom.flm" --attr KFREQ=0.5
S=$tmp mk M5 --append "$tmp/eom.flm" -o "$tmp/eom.flm" --attr KFREQ=0.5
mk LM1 -o "$tmp/loads.flm" --kind loads
S=$tmp mk LM4 --append "$tmp/loads.flm" -o "$tmp/loads.flm" --attr KFREQ=0
mk LM2 --append "$tmp/loads.flm" -o "$tmp/loads.flm"
mk LOAD1G --append "$tmp/loads.flm" -o "$tmp/loads.flm"
# control: bit 0 checksums recomputed, bits 1-2 interpolation, bit 3 second file = loads of fl_eqs_read,
# bits 4-5 eqmod script (tests/fuzz/fuzz_upstream_eqs.c)
seed $d sdof_eom.fix 001 "$tmp/eom.flm"
seed $d sdof_eom.raw 000 "$tmp/eom.flm"
seed $d sdof_eom_loads.fix 011 "$tmp/eom.flm" "$tmp/loads.flm"
seed $d sdof_eom_loads_linear.fix 013 "$tmp/eom.flm" "$tmp/loads.flm"
seed $d sdof_eom_loads_addcoord.fix 031 "$tmp/eom.flm" "$tmp/loads.flm"
seed $d sdof_eom_loads_scale.fix 051 "$tmp/eom.flm" "$tmp/loads.flm"
seed $d bah_eom_loads.fix 011 cases/bah/ref/eom.flm cases/bah/ref/loads.flm
seed $d bah_eom_loads_axes.fix 071 cases/bah/ref/eom.flm cases/bah/ref/loads.flm
seed $d ar100_eom_rfa.fix 005 cases/ar100-theodorsen/ref/eom.flm
seed $d ar100_eom_linear.raw 002 cases/ar100-theodorsen/ref/eom.flm
seed $d goland_eom.fix 001 cases/goland/ref/eom.flm
seed $d goland_eom_dynpres.fix 001 cases/goland/ref/eom.flm
seed $d qr_msd.fix 001 tests/data/qr/msd.flm
seed $d qr_msd_closed.fix 021 tests/data/qr/msd_closed.flm
seed $d qr_ts.fix 003 tests/data/qr/ts.flm
seed $d bah_loads_as_eom.fix 001 cases/bah/ref/loads.flm cases/bah/ref/eom.flm
echo "$d: $(ls "$C/$d" | wc -l) seeds"

# ---- modal files (fuzz_upstream_modal: the deck is cases/bah/bah.bdf): alone, with the equations of motion
# (loads), with equations of another model (inconsistent generalized coordinates)
d=fuzz_upstream_modal
rm -rf "${C:?}/$d"
mkdir -p "$C/$d"
B=cases/bah/ref
seed $d bah_modes.fix 001 $B/modes.flm
seed $d bah_modes.raw 000 $B/modes.flm
seed $d bah_interp.fix 001 $B/interp.flm
seed $d bah_interp_eom.fix 001 $B/interp.flm $B/eom.flm
seed $d bah_interp_other_eom.fix 001 $B/interp.flm cases/ar100-theodorsen/ref/eom.flm
seed $d bah_modes_eom.fix 001 $B/modes.flm $B/eom.flm
# a small AIC file of the BAH wing: dublat's AJJ at two reduced frequencies, SKJ and D2JK at the first (exported
# and imported again)
for m in AJJ:0.02 AJJ:0.1 SKJ:0.02 D2JK:0.02; do
    k=${m#*:} m=${m%:*}
    "$F" export $B/aic.flm $m --where KFREQ=$k --to mm -o "$tmp/$m.mtx"
    app=""
    [ -f "$tmp/aic.flm" ] && app="--append $tmp/aic.flm"
    SOURCE_DATE_EPOCH=1800000000 "$F" import --from mm "$tmp/$m.mtx" --name $m $app -o "$tmp/aic.flm" --kind dublat-aic \
        --attr MACH=0.62 --attr KFREQ=$k --attr REFC=131.232 --attr SYMXZ=1 --attr SYMXY=0 >/dev/null
done
seed $d bah_interp_aic.fix 001 $B/interp.flm "$tmp/aic.flm"
seed $d transport_modes.fix 001 cases/transport-lateral/ref/modes.flm
seed $d supersonic_modes.fix 001 cases/supersonic-wing/ref/modes.flm
echo "$d: $(ls "$C/$d" | wc -l) seeds"
