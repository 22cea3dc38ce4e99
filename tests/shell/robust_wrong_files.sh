#!/bin/sh
# tests/shell/robust_wrong_files.sh - the wrong file given to a program (flmat here; the library checks
# behind it, fl_matfile_read_upstream, are tested in tests/unit/test_robust_matfile.c): a deck, a
# directory, an empty file, a missing file, a truncated matrix file, a newer major format version,
# a matrix file given to an importer of text formats; and (session 4) paired upstream files over different
# generalized-coordinate sets (rha, ths, eqmod, loads, dublat --gaf, flexstab), labels made ambiguous (interp,
# eom, loads: fuzz finding F9 and its review, docs/robustness.md). Each must be refused with the documented exit
# code (3 input, 4 I/O) and one message that names the file(s) and says what was expected.
set -u
: "${FL_BIN:?}" "${FL_TMP:?}"
flmat=$FL_BIN/flmat
T=$FL_TMP
# expect RC PATTERN DESCRIPTION -- COMMAND...: the command exits RC and its stderr is one line matching
expect() {
    rc_want=$1 pat=$2 what=$3
    shift 4
    "$@" >"$T/out" 2>"$T/err"
    rc=$?
    if [ $rc -eq "$rc_want" ] && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -Eq "$pat" "$T/err"; then
        echo "ok - $what"
    else
        echo "not ok - $what (rc $rc, want $rc_want)"
        sed 's/^/#   /' "$T/err" | head -5
    fi
}
printf 'BEGIN BULK\nGRID,1,,0.,0.,0.\nENDDATA\n' >"$T/wing.bdf"
printf 'A,c1\nr1,1\n' >"$T/a.csv"
"$flmat" import --from csv "$T/a.csv" -o "$T/good.flm" 2>/dev/null
head -c 300 "$T/good.flm" >"$T/cut.flm"
: >"$T/empty.flm"
/usr/bin/python3 - "$T/good.flm" "$T/major.flm" <<'PY'
import struct, sys
sys.path.insert(0, 'tests/fuzz')
from flm_crc import crc32c
b = bytearray(open(sys.argv[1], 'rb').read())
b[8:10] = struct.pack('<H', 2)
b[16:20] = struct.pack('<I', crc32c(b[:16]))
open(sys.argv[2], 'wb').write(b)
PY
expect 3 "^flmat: $T/wing.bdf: not a flexloads matrix file \(bad magic number\)$" \
    "a deck given as a matrix file: exit 3, 'not a flexloads matrix file'" -- "$flmat" list "$T/wing.bdf"
expect 4 "^flmat: $T: read error: Is a directory$" "a directory: exit 4, 'Is a directory'" -- "$flmat" list "$T"
expect 4 "^flmat: $T/none.flm: cannot open: No such file or directory$" "a missing file: exit 4" -- \
    "$flmat" list "$T/none.flm"
expect 3 "^flmat: $T/empty.flm: " "an empty file: exit 3" -- "$flmat" list "$T/empty.flm"
expect 3 "^flmat: $T/cut.flm: .*truncated" "a truncated matrix file: exit 3, 'truncated'" -- "$flmat" list "$T/cut.flm"
expect 3 "^flmat: $T/major.flm: format version 2.0 is not supported \(this reader reads major version 1\)$" \
    "a newer major format version: exit 3, says which version is read" -- "$flmat" list "$T/major.flm"
expect 3 "^flmat: $T/major.flm: format version 2.0" "--append onto a newer major version: refused" -- \
    "$flmat" import --from csv "$T/a.csv" --append "$T/major.flm" -o "$T/x.flm"
expect 3 "^flmat: $T/good.flm:1: not a Matrix Market file \(expected '%%MatrixMarket" \
    "a matrix file given to the Matrix Market importer: exit 3, says what was expected" -- \
    "$flmat" import --from mm "$T/good.flm" -o "$T/x.flm"
expect 3 "^flmat: $T/good.flm:1: not an OUTPUT4 header \(expected NCOL NROW NF NTYPE" \
    "a matrix file given to the OUTPUT4 importer: exit 3, says what was expected" -- \
    "$flmat" import --from op4 "$T/good.flm" -o "$T/x.flm"
expect 3 "^flmat: $T/good.flm:[0-9]+: " \
    "a matrix file given to the CSV importer: exit 3, message names file and line" -- \
    "$flmat" import --from csv "$T/good.flm" -o "$T/x.flm"
[ ! -e "$T/x.flm" ] && echo "ok - no output written by any refused import" || echo "not ok - a refused import wrote $T/x.flm"
# a punch file with one mode twice (fuzz finding F7, docs/robustness.md: interp took both columns, with one
# mode number, and its mode look-ups then found the first one only)
cp tests/fuzz/regress/fuzz_punch/mode-twice.pch "$T/twice.pch"
expect 3 "^interp: $T/twice.pch:[0-9]+: mode 1 given twice$" \
    "a punch file giving a mode twice: exit 3, names file, line and mode" -- \
    "$FL_BIN/interp" tests/data/robust/small_pch.bdf "$T/twice.pch" -o "$T/x.flm"
cp tests/fuzz/regress/fuzz_punch/point-twice.pch "$T/ptwice.pch"   # F8: a grid twice in the eigenvectors
expect 3 "^interp: $T/ptwice.pch: point 101 is listed twice in the eigenvector of mode 1$" \
    "a punch file listing a grid twice: exit 3, names file, point and mode" -- \
    "$FL_BIN/interp" tests/data/robust/small_pch.bdf "$T/ptwice.pch" -o "$T/x.flm"
# ---- generalized-coordinate sets of paired upstream files (docs/robustness.md section 2, "Wrong files"): each
# program that reads two files over the same coordinates refuses another set, naming both files.
# expect_line RC PATTERN DESCRIPTION -- COMMAND...: exit RC and a line of stderr matching (warnings may precede it)
expect_line() {
    rc_want=$1 pat=$2 what=$3
    shift 4
    "$@" >"$T/out" 2>"$T/err"
    rc=$?
    if [ $rc -eq "$rc_want" ] && grep -Eq "$pat" "$T/err"; then
        echo "ok - $what"
    else
        echo "not ok - $what (rc $rc, want $rc_want)"
        sed 's/^/#   /' "$T/err" | head -5
    fi
}
A="--attr MACH=0.5 --attr VEL=100 --attr RHO=1 --attr Q=5000 --attr REFC=2"
imp() { "$flmat" import --from csv "$@" $A >/dev/null 2>>"$T/imp.err"; }
printf 'KHH,x\nx,800\n' >"$T/k1.csv"; printf 'MHH,x\nx,2\n' >"$T/m1.csv"; printf 'C3,gust angle\nx,300+0j\n' >"$T/c1.csv"
printf 'M4,x\nx,-20\n' >"$T/a1.csv"; printf 'M5,x\nx,3\n' >"$T/b1.csv"
imp "$T/k1.csv" -o "$T/eq1.flm" --kind eom && imp "$T/m1.csv" --append "$T/eq1.flm" -o "$T/eq1.flm" &&
    imp "$T/c1.csv" --append "$T/eq1.flm" -o "$T/eq1.flm" --attr KFREQ=0 &&
    imp "$T/a1.csv" --append "$T/eq1.flm" -o "$T/eq1.flm" --attr KFREQ=0 &&
    imp "$T/b1.csv" --append "$T/eq1.flm" -o "$T/eq1.flm" --attr KFREQ=0
printf 'LM1,x,y\nX,1,0\nY,0,1\n' >"$T/l2.csv"        # load equations over two coordinates x, y
printf 'LM1,y\nY,1\n' >"$T/ly.csv"                    # over one coordinate y
imp "$T/l2.csv" -o "$T/ld2.flm" --kind loads && imp "$T/ly.csv" -o "$T/ldy.flm" --kind loads
[ -s "$T/imp.err" ] && { echo "not ok - pair files assembled"; sed 's/^/#   /' "$T/imp.err"; }
printf 'BEGIN BULK\nENDDATA\n' >"$T/empty.bdf"
expect_line 3 "^rha: $T/ld2.flm: matrix LM1 has 2 columns, but the equations of motion $T/eq1.flm have 1 generalized coordinates: inconsistent generalized coordinates" \
    "rha: load equations over more coordinates than the equations: exit 3, names both files" -- \
    "$FL_BIN/rha" tests/data/rha/sdof/dryden.bdf "$T/eq1.flm" "$T/ld2.flm" -o "$T/x.flm"
expect_line 3 "^ths: $T/ldy.flm: matrix LM1 column 1 is labelled 'y', the equations of motion $T/eq1.flm have 'x'" \
    "ths: load equations over another coordinate: exit 3, names both files" -- \
    "$FL_BIN/ths" tests/data/ths/gust.bdf "$T/eq1.flm" "$T/ldy.flm" -o "$T/x.flm"
printf 'SCALE KHH 1\n' >"$T/s.eqm"
expect_line 3 "^eqmod: $T/ld2.flm: LM1 \(record 1\) has 2 columns, but the equations $T/eq1.flm have 1 generalized coordinates .*inconsistent generalized coordinates" \
    "eqmod: load equations over more coordinates: exit 3, names both files" -- \
    "$FL_BIN/eqmod" "$T/s.eqm" "$T/eq1.flm" "$T/ld2.flm" -o "$T/x.flm" -l "$T/xl.flm"
expect_line 3 "^eqmod: $T/ldy.flm: LM1 column 1 is labelled 'y', but coordinate 1 of the equations $T/eq1.flm is 'x': inconsistent generalized coordinates" \
    "eqmod: load equations over another coordinate: exit 3, names both files and the coordinate" -- \
    "$FL_BIN/eqmod" "$T/s.eqm" "$T/eq1.flm" "$T/ldy.flm" -o "$T/x.flm" -l "$T/xl.flm"
[ ! -e "$T/x.flm" ] && [ ! -e "$T/xl.flm" ] && echo "ok - no output written by a refused pair" ||
    echo "not ok - a refused pair wrote an output"
# loads: the BAH interp file with equations of another model (2 coordinates, not 11)
B=cases/bah/ref
# relabel SRC DST OLD NEW: a copy of the matrix file SRC with every OLD replaced by NEW (same length) and its
# checksums recomputed, so that only the labels are wrong
relabel() {
    /usr/bin/python3 - "$@" <<'PY'
import sys
sys.path.insert(0, 'tests/fuzz')
from flm_crc import fix_crcs
b = bytearray(open(sys.argv[1], 'rb').read()).replace(sys.argv[3].encode(), sys.argv[4].encode())
open(sys.argv[2], 'wb').write(fix_crcs(b))
PY
}
expect_line 3 "^loads: inconsistent generalized coordinates: cases/ar100-theodorsen/ref/eom.flm has 2 coordinates \(MHH 2 x 2\), $B/interp.flm has 11 modes" \
    "loads: equations of another model: exit 3, names both files and both counts" -- \
    "$FL_BIN/loads" cases/bah/bah.bdf $B/interp.flm $B/aic.flm cases/ar100-theodorsen/ref/eom.flm -o "$T/x.flm"
# dublat --gaf and flexstab: the modes at the boxes and the generalized stiffness over the same modes
for m in PHIKD PHIKC PHIKS KHH MHH; do "$flmat" export $B/interp.flm $m --to csv -o "$T/$m.csv" 2>/dev/null; done
/usr/bin/python3 - "$T" <<'PY'
import sys
t = sys.argv[1]
for name in ('PHIKC', 'KHH'):   # columns (PHIKC) and rows (KHH) of modes 3 and 4 swapped
    lines = open('%s/%s.csv' % (t, name)).read().splitlines()
    if name == 'PHIKC':
        h = lines[0].split(','); h[1], h[2] = h[2], h[1]; lines[0] = ','.join(h)
    else:
        lines[1], lines[2] = 'mode 4' + lines[1][len('mode 3'):], 'mode 3' + lines[2][len('mode 4'):]
    open('%s/%s_swapped.csv' % (t, name), 'w').write('\n'.join(lines) + '\n')
PY
mkset() { # OUT PHIKC-CSV KHH-CSV: an interp-kind file of PHIKD, PHIKC, PHIKS, KHH, MHH
    "$flmat" import --from csv "$T/PHIKD.csv" -o "$1" --kind interp >/dev/null &&
        "$flmat" import --from csv "$2" --name PHIKC --append "$1" -o "$1" >/dev/null &&
        "$flmat" import --from csv "$T/PHIKS.csv" --append "$1" -o "$1" >/dev/null &&
        "$flmat" import --from csv "$3" --name KHH --append "$1" -o "$1" >/dev/null &&
        "$flmat" import --from csv "$T/MHH.csv" --append "$1" -o "$1" >/dev/null
}
mkset "$T/phikc_swapped.flm" "$T/PHIKC_swapped.csv" "$T/KHH.csv"
mkset "$T/khh_swapped.flm" "$T/PHIKC.csv" "$T/KHH_swapped.csv"
expect_line 3 "^dublat: $T/phikc_swapped.flm: PHIKC column 1 is 'mode 4' but PHIKD column 1 is 'mode 3': the modes differ" \
    "dublat --gaf: PHIKC over other modes than PHIKD: exit 3" -- \
    "$FL_BIN/dublat" --gaf cases/bah/bah.bdf "$T/phikc_swapped.flm" -o "$T/x.flm"
expect_line 3 "^flexstab: $T/khh_swapped.flm: KHH row 1 is 'mode 4' but PHIKD column 1 is 'mode 3': the modes differ \(inconsistent generalized coordinates\)" \
    "flexstab: KHH over other modes than PHIKD: exit 3" -- \
    "$FL_BIN/flexstab" tests/data/flexstab/rect_sub.bdf "$T/khh_swapped.flm" -o "$T/x.flm"
# a modes file whose PHIG has one mode number twice (fuzz finding F9: interp took both columns as one mode)
/usr/bin/python3 - cases/bah/ref/modes.flm "$T/mtwice.flm" <<'PY'
import sys
sys.path.insert(0, 'tests/fuzz')
from flm_crc import fix_crcs
b = bytearray(open(sys.argv[1], 'rb').read())
i = b.find(b'mode 6')          # the first: a column label of PHIG (record 2, after GEOM)
b[i:i + 6] = b'mode 2'
open(sys.argv[2], 'wb').write(fix_crcs(b))
PY
expect 3 "^interp: $T/mtwice.flm: PHIG columns 2 and 6 are both mode 2$" \
    "a modes file with one mode number twice: exit 3, names file, columns and mode" -- \
    "$FL_BIN/interp" cases/bah/bah.bdf "$T/mtwice.flm" -o "$T/x.flm"
# eom: a coordinate whose label is the name EOMRB gives another one (the equations would have two 'plunge')
relabel cases/bah/ref/interp.flm "$T/plunge.flm" 'mode 3' 'plunge'   # every label of mode 3
expect_line 3 "^eom: $T/plunge.flm: coordinates 1 \('plunge'\) and 10 \('mode 101'\) are both labelled 'plunge' after the EOMRB and CSMODE renaming" \
    "eom: two coordinates with one label after the EOMRB renaming: exit 3" -- \
    "$FL_BIN/eom" cases/bah/bah.bdf "$T/plunge.flm" $B/aic.flm -o "$T/x.flm"
# loads: equations with two coordinates of one label (mode 4 relabelled mode 3 throughout)
relabel $B/eom.flm "$T/eomdup.flm" 'mode 4' 'mode 3'
expect_line 3 "^loads: $T/eomdup.flm: MHH rows 1 and 2 have the same label 'mode 3'$" \
    "loads: equations with two coordinates of one label: exit 3" -- \
    "$FL_BIN/loads" cases/bah/bah.bdf $B/interp.flm $B/aic.flm "$T/eomdup.flm" -o "$T/x.flm"
# loads: an AIC file of as many boxes, but other ones (box 1002 relabelled box 9002 throughout: the count alone
# would not see it)
relabel $B/aic.flm "$T/aicother.flm" 'box 1002' 'box 9002'
expect_line 3 "^loads: $T/aicother.flm: AJJ box 2 is 'box 9002' but the deck's box 2 is box 1002: the aerodynamic file was made from other boxes$" \
    "loads: an AIC file of other boxes with the same count: exit 3, names the box" -- \
    "$FL_BIN/loads" cases/bah/bah.bdf $B/interp.flm "$T/aicother.flm" $B/eom.flm -o "$T/x.flm"
exit 0
