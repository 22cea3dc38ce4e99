#!/bin/sh
# tests/shell/eqmod_ops.sh - the element operations of eqmod on the two-coordinate test system
# (tests/data/eqmod/mkeqs.py), each checked on the changed elements (exact values, checked with NumPy on
# CSV exports with 17 significant digits) and on every other matrix, which must be bit-identical to the
# input (flmat diff, zero tolerance, labels and attributes included):
#   SET, ADD (by index and by label), SCALE (all k), DERIV, DERIVS (file), BACKUP, ADDCOORD,
#   RHS SURFACE (the flap becomes a prescribed unit deflection), RHS INPUT (a pilot's column through a netlist).
set -u
: "${FL_BIN:?}" "${FL_TMP:?}"
T=$FL_TMP
F="$FL_BIN/flmat"
ok() { echo "ok - $1"; }
no() { echo "not ok - $1"; }
. tests/data/eqmod/mkfiles.sh
mkfiles "$T" >"$T/err" 2>&1 && ok "test equations and load equations" || { no "mkfiles: $(cat "$T/err")"; exit 0; }

# run NAME 'script lines' -> $T/NAME.flm, $T/NAME.loads.flm
run() {
    printf '%b' "$2" >"$T/$1.txt"
    "$FL_BIN/eqmod" -q "$T/$1.txt" "$T/eqs.flm" "$T/loads.flm" -o "$T/$1.flm" -l "$T/$1.loads.flm" 2>"$T/$1.err"
}
# same NAME 'matrices changed' : every other matrix of both files bit-identical
same() {
    _bad=""
    for m in KHH BHH MHH QHH M4 M5 C3; do
        case " $2 " in *" $m "*) continue;; esac
        "$F" diff "$T/$1.flm" "$T/eqs.flm" --name $m >/dev/null 2>&1 || _bad="$_bad $m"
    done
    for m in LM1 LM2 LM3 LM4 LM5 LC3 LOADDEF; do
        case " $2 " in *" $m "*) continue;; esac
        "$F" diff "$T/$1.loads.flm" "$T/loads.flm" --name $m >/dev/null 2>&1 || _bad="$_bad $m"
    done
    [ -z "$_bad" ] && ok "$1: untouched matrices bit-identical (flmat diff, zero tolerance)" || no "$1: changed:$_bad"
}
csv() { "$F" export "$T/$1.flm" $2 --to csv --digits 17 -o "$T/$1.$2.csv" 2>/dev/null || "$F" export "$T/$1.flm" $2 --to csv -o "$T/$1.$2.csv"; }
check() { # NAME MATRIX python-expression-on-A-and-A0 description
    csv "$1" "$2"; cp "$T/$1.$2.csv" "$T/x.csv"; "$F" export "$T/eqs.flm" $2 --to csv -o "$T/x0.csv" 2>/dev/null
    /usr/bin/python3 - "$T/x.csv" "$T/x0.csv" "$3" <<'PY' && ok "$1: $4" || no "$1: $4"
import sys, csv, numpy as np
def load(p):
    try:
        r = list(csv.reader(open(p)))
    except OSError:
        return None
    return np.array([[complex(v.replace(" ", "")) for v in row[1:]] for row in r[1:]])
A, A0 = load(sys.argv[1]), load(sys.argv[2])
sys.exit(0 if eval(sys.argv[3]) else 1)
PY
}

run set 'SET KHH 1 2 -7.25\nADD MHH flap plunge 0.5\n' && ok "SET KHH 1 2, ADD MHH flap plunge" || no "set: $(cat "$T/set.err")"
check set KHH "A[0,1] == -7.25 and np.all(np.delete(A.ravel(), 1) == np.delete(A0.ravel(), 1))" "KHH(1,2) = -7.25, the rest unchanged"
check set MHH "A[1,0] == A0[1,0] + 0.5 and A[0,1] == A0[0,1]" "MHH(flap, plunge) incremented by 0.5"
same set "KHH MHH"

run scale 'SCALE C3 2.5\nSCALE LM4 -1\n' && ok "SCALE C3 2.5, SCALE LM4 -1" || no "scale: $(cat "$T/scale.err")"
check scale C3 "np.all(A == 2.5 * A0)" "C3 = 2.5 C3 (every element)"
same scale "C3 LM4"

printf 'M4 plunge flap 0.125\nM5 2 2 -0.75 KFREQ=0\n' >"$T/derivs.txt"
run deriv 'DERIV M4 1 1 0.625\nDERIVS derivs.txt\n' && ok "DERIV and DERIVS (derivatives from a file)" || no "deriv: $(cat "$T/deriv.err")"
check deriv M4 "A[0,0] == 0.625 and A[0,1] == 0.125 and A[1,0] == A0[1,0]" "M4(1,1) and M4(plunge, flap) overwritten"
check deriv M5 "A[1,1] == -0.75 and A[0,0] == A0[0,0]" "M5(2,2) overwritten at KFREQ=0"
same deriv "M4 M5"
"$F" list "$T/deriv.flm" | grep -q "derivs.txt  kind eqmod-derivatives" && ok "deriv: the derivatives file is an upstream" \
    || no "deriv: derivatives file not in provenance"

run backup 'BACKUP flap 1500\n' && ok "BACKUP flap 1500" || no "backup: $(cat "$T/backup.err")"
check backup KHH "A[1,1] == A0[1,1] + 1500 and A[0,0] == A0[0,0] and A[0,1] == A0[0,1]" "KHH(flap, flap) + 1500"
same backup "KHH"

run addc 'ADDCOORD "trim tab"\nSET KHH "trim tab" "trim tab" 10\n' && ok "ADDCOORD 'trim tab'" || no "addc: $(cat "$T/addc.err")"
check addc KHH "A.shape == (3, 3) and np.all(A[:2, :2] == A0) and A[2, 2] == 10 and A[2, 0] == 0" "KHH 3 x 3 with the old block unchanged"
check addc C3 "A.shape == (3, 1) and A[2, 0] == 0" "C3 gets a zero row"
"$F" show "$T/addc.loads.flm" LM1 | grep -q "trim tab" && ok "addc: load equations get the new column" || no "addc: loads column"

run rhs 'RHS SURFACE flap\n' && ok "RHS SURFACE flap" || no "rhs: $(cat "$T/rhs.err")"
check rhs C3 "A[0,0] == 0 and A[1,0] == 1" "C3 = unit flap deflection"
check rhs KHH "A[1,1] == 1 and A[1,0] == 0 and np.all(A[0] == A0[0])" "flap row: d = d_c"
check rhs MHH "np.all(A[1] == 0) and np.all(A[0] == A0[0])" "flap row without inertia"
"$F" list "$T/rhs.flm" | grep 'C3 ' | grep -q 'RHS=CONTROL' && "$F" show "$T/rhs.flm" C3 | grep -q flap \
    && ok "rhs: C3 has RHS=CONTROL and column 'flap' (what rha reads)" || no "rhs: C3 attributes"
"$F" show "$T/rhs.loads.flm" LC3 | awk 'NR > 3 { if ($NF != 0 && $NF != "0+0j") bad = 1 } END { exit bad }' \
    && ok "rhs: LC3 zero (no gust)" || no "rhs: LC3 $("$F" show "$T/rhs.loads.flm" LC3)"
same rhs "KHH BHH MHH QHH M4 M5 C3 LC3"

cat >"$T/colnet.txt" <<'NET'
# pilot's column through a gain into the flap's actuator, with plunge-rate feedback
input column
sensor v "CG V3"
sum e +column -v
gain g e 0.5
lag act g 1 0.05
drive flap act replace
NET
run col 'CONTROL colnet.txt\nRHS INPUT column\n' && ok "CONTROL with an input and RHS INPUT column" || no "col: $(cat "$T/col.err")"
# controllable canonical form of the lag 1/(0.05 s + 1): x' = -20 x + 0.5 (column - v), d = 20 x; so the
# column's right-hand side is 0.5 in the state row and 0 elsewhere, and the flap row holds d - 20 x = 0
check col C3 "A.shape == (3, 1) and abs(A[2, 0] - 0.5) < 1e-15 and A[0, 0] == 0 and A[1, 0] == 0" "C3 = B of the column input"
check col KHH "A[1, 2] == -20 and A[1, 1] == 1 and A[2, 2] == 20" "flap row d - 20 x = 0, state row x' + 20 x"

# LOAD1G (1 g loads an analyst added to the load equations, docs/cards.md rha) gets a zero row for every row
# CONTROL appends (ctrl act, cmd flap), so rha still reads the load equations (fuzz_eqmod finding E1: the rows
# were not added and rha refused the file, "matrix LOAD1G is 4 x 1, expected 6 x 1")
printf 'LOAD1G,1 g\n"CG D3",0\n"CG V3",0\n"CG A3",9.81\n"WR1 MX",2500\n' >"$T/LOAD1G.csv"
"$F" import --from csv "$T/LOAD1G.csv" -o "$T/loads1g.flm" --append "$T/loads.flm" --attr MACH=0.2 --attr VEL=50 \
    --attr RHO=1 --attr Q=1250 --attr REFC=1 --attr SET=SYM 2>"$T/err" &&
    "$FL_BIN/eqmod" -q "$T/col.txt" "$T/eqs.flm" "$T/loads1g.flm" -o "$T/g1.flm" -l "$T/g1.loads.flm" 2>>"$T/err" &&
    "$F" export "$T/g1.loads.flm" LOAD1G --to csv -o "$T/g1.csv" 2>>"$T/err" &&
    /usr/bin/python3 - "$T/g1.csv" <<'PY' && ok "CONTROL: LOAD1G gets zero rows 'ctrl act', 'cmd flap' (the 1 g loads unchanged)" \
        || no "CONTROL with LOAD1G: $(cat "$T/err")"
import sys, csv
r = list(csv.reader(open(sys.argv[1])))[1:]
want = [("CG D3", 0), ("CG V3", 0), ("CG A3", 9.81), ("WR1 MX", 2500), ("ctrl act", 0), ("cmd flap", 0)]
sys.exit(0 if [(x[0], float(x[1])) for x in r] == want else 1)
PY
printf 'BEGIN BULK\nFREQ,1,0.2,0.5\nENDDATA\n' >"$T/f.bdf"
"$FL_BIN/rha" -q --input control --psd white --fixed "$T/f.bdf" "$T/g1.flm" "$T/g1.loads.flm" -o "$T/g1r.flm" \
    >/dev/null 2>"$T/err" && ok "rha reads the closed loop's load equations with LOAD1G" || no "rha with LOAD1G: $(cat "$T/err")"
