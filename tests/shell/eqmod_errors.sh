#!/bin/sh
# tests/shell/eqmod_errors.sh - bad input to eqmod: each case must fail with its exit code (docs/exit-codes.md)
# and a message naming the script's line (and the netlist's line where the error is in a netlist); no output
# file may be left behind.
set -u
: "${FL_BIN:?}" "${FL_TMP:?}"
T=$FL_TMP
ok() { echo "ok - $1"; }
no() { echo "not ok - $1"; }
. tests/data/eqmod/mkfiles.sh
mkfiles "$T" >"$T/err" 2>&1 || { no "mkfiles: $(cat "$T/err")"; exit 0; }

# expect NAME CODE 'message fragment' 'script' ['netlist']
expect() {
    printf '%b' "$4" >"$T/$1.txt"
    [ $# -ge 5 ] && printf '%b' "$5" >"$T/$1.net"
    rm -f "$T/$1.out.flm"
    "$FL_BIN/eqmod" "$T/$1.txt" "$T/eqs.flm" "$T/loads.flm" -o "$T/$1.out.flm" -l "$T/$1.outl.flm" 2>"$T/$1.err"
    rc=$?
    if [ $rc -eq "$2" ] && grep -qF -- "$3" "$T/$1.err" && [ ! -e "$T/$1.out.flm" ]; then
        ok "$1: exit $rc, '$(head -1 "$T/$1.err")'"
    else
        no "$1: exit $rc (expected $2), message '$(cat "$T/$1.err")' (expected '$3')"
    fi
}
S="$T"
expect unparsable 3 "$S/unparsable.txt:2: unknown operation 'FROB'" '# comment\nFROB KHH 2\n'
expect setargs 3 "$S/setargs.txt:1: expected 'SET MATRIX ROW COLUMN VALUE" 'SET KHH 1 2\n'
expect range 3 "$S/range.txt:1: row index 3 out of range: KHH is 2 x 2" 'SET KHH 3 1 1.0\n'
expect label 3 "$S/label.txt:1: KHH has no column labelled 'aileron'" 'ADD KHH 1 aileron 1.0\n'
expect number 3 "$S/number.txt:1: '1.0x' is not a number" 'SCALE M4 1.0x\n'
expect nomatrix 3 "$S/nomatrix.txt:1: no matrix KGG" 'SCALE KGG 2\n'
expect quote 3 "$S/quote.txt:1: unterminated quote" 'BACKUP "flap 3\n'
expect backup 3 "$S/backup.txt:1: BACKUP: 'rudder' is not a generalized coordinate" 'BACKUP rudder 10\n'
expect rhsin 3 "$S/rhsin.txt:1: RHS INPUT: no input 'column'" 'RHS INPUT column\n'
expect unconnected 3 "$S/unconnected.txt:1: CONTROL unconnected.net: $S/unconnected.net:2: input 'w' of lag 'act' is not connected" \
    'CONTROL unconnected.net\n' 'sensor v "CG V3"\nlag act w 1 0.05\ndrive flap act replace\n'
expect algebraic 3 "$S/algebraic.txt:1: CONTROL algebraic.net: $S/algebraic.net:2: algebraic loop" 'CONTROL algebraic.net\n' \
    'sensor v "CG V3"\nsum e +v -g\ngain g e 2\nlag act g 1 0.05\ndrive flap act replace\n'
expect sensor 3 "$S/sensor.txt:1: CONTROL sensor.net: $S/sensor.net:1: sensor row 'CG V2' is not in the load equations" \
    'CONTROL sensor.net\n' 'sensor v "CG V2"\nlag act v 1 0.05\ndrive flap act replace\n'
expect aerosensor 3 "sensor row 'WR1 MX' has aerodynamic terms" 'CONTROL aerosensor.net\n' \
    'sensor v "WR1 MX"\nlag act v 1 0.05\ndrive flap act replace\n'
expect surface 3 "$S/surface.txt:1: CONTROL surface.net: $S/surface.net:3: surface 'rudder' is not a generalized coordinate" \
    'CONTROL surface.net\n' 'sensor v "CG V3"\nlag act v 1 0.05\ndrive rudder act replace\n'
expect element 3 "$S/element.txt:1: CONTROL element.net: $S/element.net:2: unknown element 'pid'" 'CONTROL element.net\n' 'sensor v "CG V3"\npid act v 1 2 3\ndrive flap act replace\n'
expect nodrive 3 "$S/nodrive.txt:1: CONTROL nodrive.net: $S/nodrive.net: no 'drive' line" 'CONTROL nodrive.net\n' 'sensor v "CG V3"\nlag act v 1 0.05\n'
expect twice 3 "$S/twice.net:3: signal 'act' is defined twice (line 2)" 'CONTROL twice.net\n' \
    'sensor v "CG V3"\nlag act v 1 0.05\ngain act v 2\ndrive flap act replace\n'
expect tau 3 "$S/tau.net:2: lag 'act': time constants and frequencies must be positive" 'CONTROL tau.net\n' \
    'sensor v "CG V3"\nlag act v 1 -0.05\ndrive flap act replace\n'
expect nonet 4 "$S/nonet.txt:1: CONTROL missing.net: cannot read the netlist: $S/missing.net: cannot open" 'CONTROL missing.net\n'
expect axes 3 "$S/axes.txt:1: AXES: KHH has stiffness in the column 'plunge'" 'AXES BODY\n'
# found by tests/fuzz/fuzz_eqmod.c: an overflow of the script's numbers, a label AXES BODY would give twice
expect overflow 3 "$S/overflow.txt:2: SCALE: KHH of $T/eqs.flm becomes infinite at row 1 ('plunge'), column 1 ('plunge'): the numbers overflow" \
    'SCALE KHH 1e200\nSCALE KHH 1e200\n'
expect addover 3 "$S/addover.txt:2: ADD: MHH(1, 1) becomes infinite: the numbers overflow" 'SET MHH 1 1 1e308\nADD MHH 1 1 1e308\n'
expect backover 3 "$S/backover.txt:2: BACKUP: KHH('flap', 'flap') becomes infinite" 'SET KHH flap flap 1e308\nBACKUP flap 1e308\n'
expect axeslabel 3 "$S/axeslabel.txt:2: AXES BODY: 'plunge' would become 'w-body', but $T/eqs.flm has a coordinate 'w-body' already" \
    'ADDCOORD w-body\nAXES BODY\n'
# command line
"$FL_BIN/eqmod" "$T/axes.txt" "$T/eqs.flm" "$T/loads.flm" -o "$T/x.flm" 2>"$T/err"
[ $? -eq 2 ] && grep -q -- "-l LOADS-OUT.flm" "$T/err" && ok "loads without -l: usage error" || no "loads without -l: $(cat "$T/err")"
"$FL_BIN/eqmod" "$T/axes.txt" "$T/loads.flm" -o "$T/x.flm" 2>"$T/err"
[ $? -eq 3 ] && grep -q "expected" "$T/err" && ok "a loads file as the equations: refused ($(head -1 "$T/err"))" || no "wrong kind: $(cat "$T/err")"
"$FL_BIN/eqmod" --help | grep -q "Usage: eqmod" && "$FL_BIN/eqmod" --version | grep -q eqmod && ok "--help and --version" || no "--help/--version"
printf "M4 1 1 0.5\nM4 1 9 0.5\n" >"$T/d.txt"
expect derivs 3 "$S/derivs.txt:1: DERIVS $S/d.txt:2: column index 9 out of range: M4 is 2 x 2" "DERIVS d.txt\n"
