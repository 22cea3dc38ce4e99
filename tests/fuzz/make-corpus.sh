#!/bin/sh
# tests/fuzz/make-corpus.sh - (re)build the seed corpus tests/fuzz/corpus/TARGET/ from the shipped decks
# (tests/data/decks, the BAH wing deck /work/shared/reference/bah_ha146c/ha146c.bdf copied in, a few
# decks written here for the syntax the shipped ones lack) and small matrix files written by gen_seeds.c
# and exported by flmat. Needs the release build (make). Run from anywhere; rewrites the generated corpus
# dirs (the hand-written seeds of fuzz_netlist and fuzz_cards are left alone).
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
C=tests/fuzz/corpus
tmp=$(mktemp -d "${TMPDIR:-/tmp}/flcorpus.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# only the generated seed dirs: corpus/fuzz_netlist and corpus/fuzz_cards are written by hand and kept
for d in fuzz_deck fuzz_matfile fuzz_flmat_import_csv fuzz_flmat_import_mm fuzz_flmat_import_op4 fuzz_f06 fuzz_punch; do
    rm -rf "${C:?}/$d"
done
mkdir -p "$C/fuzz_deck" "$C/fuzz_matfile" "$C/fuzz_flmat_import_csv" "$C/fuzz_flmat_import_mm" \
    "$C/fuzz_flmat_import_op4" "$C/fuzz_f06" "$C/fuzz_punch"

# ---- decks
for f in $(find tests/data/decks -name '*.bdf' | sort); do
    cp "$f" "$C/fuzz_deck/$(echo "${f#tests/data/decks/}" | tr / _)"
done
ref=tests/data/modes/ha146c.bdf   # a copy of ../shared/reference/bah_ha146c/ha146c.bdf
[ -f "$ref" ] && cp "$ref" "$C/fuzz_deck/bah_ha146c.bdf" && chmod 644 "$C/fuzz_deck/bah_ha146c.bdf"
cat >"$C/fuzz_deck/syntax_mix.bdf" <<'DECK'
SOL 145
CEND
TITLE = fuzz seed
BEGIN BULK
$ small field, continuation by marker, large field, free field
CORD2R  10      0       0.      0.      0.      0.      0.      1.      +C1
+C1     1.      0.      0.
CORD2C* 11              10              1.0             2.0             *C2
*C2     1.0             2.0             3.0             1.0             *C3
*C3     0.5             2.0
CORD2S,12,11,0.,0.,0.,0.,0.,1.
,1.,0.,1.
GRID    1       10      1.-5    1.3+4   .5                      123456
GRID*   2               11              7.E3            -.5
*       1.D3            0
GRID,3,12,1.,45.,45.,,3
AERO    0       250.    2.0     1.225   1       -1
AEROS   0       0       2.0     10.     20.     1
MKAERO1 0.5     0.8
        0.1     0.5     1.0
MKAERO2 0.9     0.2     0.95    0.3
PARAM   WTMASS  .00259
PARAM,GRDPNT,0
PARAM   AUNITS  FT
SET1    5       1       THRU    3       7
AEFACT  7       0.      .25     .5      1.
INCLUDE 'inc1.bdf'
INCLUDE 'inc2.bdf'
ENDDATA
after the end
DECK
cat >"$C/fuzz_deck/include_cycle.bdf" <<'DECK'
BEGIN BULK
INCLUDE 'inc3.bdf'
DECK
cat >"$C/fuzz_deck/bad_fields.bdf" <<'DECK'
CAERO1  1001    2000            3       4.5     4               1       +CA
+CA     0.      0.      0.      1.      0.      5.      0.      1.
GRID    x       0       nan     inf     1.0.0
SET1    1       5       THRU    2
	GRID	9		1.	2.	3.
DECK
printf 'GRID,1,,0.,0.,0.\r\nGRID,2,,1.,0.,0.\r\n' >"$C/fuzz_deck/crlf.bdf"

# ---- matrix files
gcc -std=c17 -D_DEFAULT_SOURCE -Ilibcommon -o "$tmp/gen" tests/fuzz/gen_seeds.c build/release/libflcommon.a -lm
mkdir "$tmp/m"
SOURCE_DATE_EPOCH=1800000000 "$tmp/gen" "$tmp/m"
mv "$tmp/m/modes.pch" "$C/fuzz_punch/modes.pch"
for f in "$tmp"/m/*.flm; do
    b=$(basename "$f" .flm)
    # control byte (tests/fuzz/fuzz_matfile.c): 0 = checksums as found, 1 = recomputed before reading
    { printf '\001'; cat "$f"; } >"$C/fuzz_matfile/$b.fix"
    { printf '\000'; cat "$f"; } >"$C/fuzz_matfile/$b.raw"
done
# a newer minor version with an unknown record (reads) and a newer major version (refused)
/usr/bin/python3 - "$tmp/m/real_dense_labels.flm" "$C/fuzz_matfile" <<'PY'
import struct, sys
sys.path.insert(0, 'tests/fuzz')
from flm_crc import crc32c
src, out = sys.argv[1], sys.argv[2]
b = bytearray(open(src, 'rb').read())
minor = bytearray(b); minor[10:12] = struct.pack('<H', 3)
endf = minor.rfind(b'ENDF')
extra = b'XTRA' + struct.pack('<Q', 5) + b'hello'
extra += struct.pack('<I', crc32c(extra))
minor = minor[:endf] + extra + minor[endf:]
minor[16:20] = struct.pack('<I', crc32c(minor[:16]))
open(out + '/newer_minor.fix', 'wb').write(b'\x01' + minor)
major = bytearray(b); major[8:10] = struct.pack('<H', 2)
major[16:20] = struct.pack('<I', crc32c(major[:16]))
open(out + '/newer_major.raw', 'wb').write(b'\x00' + major)
PY

# ---- external formats, exported by flmat from the same matrices
x() { bin/flmat export "$@" 2>/dev/null; }
x "$tmp/m/real_dense_labels.flm" PHIG --to csv -o "$tmp/a.csv"
x "$tmp/m/complex_sparse.flm" QHH --where KFREQ=0.1 --to csv -o "$tmp/b.csv"
x "$tmp/m/real_sparse_collabels.flm" GPKG --to csv --plain -o "$tmp/c.csv"
{ printf '\000'; cat "$tmp/a.csv"; } >"$C/fuzz_flmat_import_csv/real_labels.csv"
{ printf '\000'; cat "$tmp/b.csv"; } >"$C/fuzz_flmat_import_csv/complex.csv"
{ printf '\001'; cat "$tmp/c.csv"; } >"$C/fuzz_flmat_import_csv/plain.csv"
printf '\000"A,""x""",c1,"c 2"\r\n"r,1",1,2\r\n,3.5,-4e-3\n' >"$C/fuzz_flmat_import_csv/quoted.csv"
x "$tmp/m/real_dense_labels.flm" PHIG --to mm -o "$C/fuzz_flmat_import_mm/real_dense.mtx"
x "$tmp/m/complex_sparse.flm" QHH --to mm -o "$C/fuzz_flmat_import_mm/complex_sparse.mtx"
x "$tmp/m/real_sparse_collabels.flm" GPKG --to mm -o "$C/fuzz_flmat_import_mm/real_sparse.mtx"
printf '%%%%MatrixMarket matrix coordinate real symmetric\n%% c\n3 3 3\n1 1 1.0\n2 1 -2.5\n3 3 4e2\n' \
    >"$C/fuzz_flmat_import_mm/symmetric.mtx"
printf '%%%%MatrixMarket matrix coordinate pattern general\n2 2 2\n1 2\n2 1\n' >"$C/fuzz_flmat_import_mm/pattern.mtx"
printf '%%%%MatrixMarket matrix array complex hermitian\n2 2\n1 0\n2 -1\n3 0\n' >"$C/fuzz_flmat_import_mm/hermitian.mtx"
x "$tmp/m/real_dense_labels.flm" PHIG --to op4 -o "$C/fuzz_flmat_import_op4/real_dense.op4"
x "$tmp/m/complex_sparse.flm" QHH --to op4 --digits 9 -o "$C/fuzz_flmat_import_op4/complex_sparse.op4"
x "$tmp/m/real_dense_labels.flm" PHIG --to op4b -o "$C/fuzz_flmat_import_op4/real_dense.op4b"
x "$tmp/m/complex_sparse.flm" QHH --to op4b -o "$C/fuzz_flmat_import_op4/complex_sparse.op4b"
cp tests/data/flmat/nastran_layouts.op4 "$C/fuzz_flmat_import_op4/"
# ---- Nastran print and punch files
for f in tests/data/*/*.f06; do [ -f "$f" ] && cp "$f" "$C/fuzz_f06/"; done
for f in tests/data/*/*.pch; do [ -f "$f" ] && cp "$f" "$C/fuzz_punch/"; done
# ---- the programs' card readers (fuzz_interp, fuzz_loads, fuzz_modes, fuzz_flexstab, fuzz_ths): the decks of
# cases/ and tests/data that use the program's cards (INCLUDEs inlined: the targets skip decks that mention
# INCLUDE), the examples of the program's section of docs/cards.md alone and appended to a deck with geometry
for d in fuzz_interp fuzz_loads fuzz_modes fuzz_flexstab fuzz_ths; do rm -rf "${C:?}/$d"; mkdir -p "$C/$d"; done
/usr/bin/python3 - "$C" <<'PY'
import glob, os, re, sys
C = sys.argv[1]
def inline(path, depth=0):   # the deck with its INCLUDE lines replaced by the included text (not cycles)
    out = []
    for line in open(path, errors='replace').read().splitlines():
        m = re.match(r"(?i)^include\s+'([^']+)'", line)
        if m:
            inc = os.path.join(os.path.dirname(path), m.group(1))
            out += inline(inc, depth + 1).splitlines() if os.path.exists(inc) and depth < 4 else []
        else:
            out.append(line)
    return '\n'.join(out) + '\n'
def examples(section):   # card lines of the code blocks of a docs/cards.md section, the field-name headers left out
    text = open('docs/cards.md').read()
    m = re.search(r'^## %s\n(.*?)(?=^## |\Z)' % section, text, re.M | re.S)
    cards = []
    for block in re.findall(r'^```\n(.*?)^```', m.group(1), re.M | re.S):
        lines = block.splitlines()
        name = lines[0].split()[0] if lines and lines[0].split() else ''
        k = 1
        while k < len(lines) and not lines[k].startswith(name):   # the header's continuation lines
            k += 1
        cards += lines[k:]
    return '\n'.join(cards) + '\n'
def with_cards(deck, cards):   # cards inserted before ENDDATA
    i = deck.upper().rfind('ENDDATA')
    return (deck[:i] + cards + deck[i:]) if i >= 0 else deck + cards
targets = {
    'fuzz_interp': ('interp', r'^(SPLINE1|SPLINE2|SPLINEMP|SPLINEMA|SPLINEPL|RBMODE|CSMODE|NODEADD)', 'cases/goland/goland.bdf'),
    'fuzz_loads': ('loads', r'^(AVDPNT|PLDS|NPLDS|VBMT|MONPNT1|PLMASS)', 'cases/arw2-like/arw2-like.bdf'),
    'fuzz_modes': ('modes', r'^(EIGRL|EIGR |CBAR|CBEAM|CQUAD4|CTRIA3|CROD|CELAS)', 'cases/goland/goland.bdf'),
    'fuzz_flexstab': ('flexstab', r'^(TRIM|AEROS)', 'tests/data/flexstab/rect_sub.bdf'),
    'fuzz_ths': ('ths', r'^(THSIN|TDNL|THSTURB|TABLED1)', None),
}
decks = sorted(glob.glob('cases/*/*.bdf') + glob.glob('tests/data/*/*.bdf'))
for t, (section, pat, base) in targets.items():
    n = 0
    for f in decks:
        text = inline(f)
        if re.search(pat, text, re.M) and len(text) < 60000:
            open('%s/%s/%s' % (C, t, f.replace('/', '_')), 'w').write(text)
            n += 1
    ex = examples(section)
    open('%s/%s/cards_md_%s.bdf' % (C, t, section), 'w').write('BEGIN BULK\n' + ex + 'ENDDATA\n')
    if base:
        open('%s/%s/cards_md_%s_on_%s' % (C, t, section, os.path.basename(base)), 'w').write(with_cards(inline(base), ex))
# interp with its structural file: the BAH deck and its rigid-mode .f06; a small deck and the seed punch file
bah = 'tests/data/interp/bah_ha146c.bdf'
if os.path.exists(bah) and os.path.exists('tests/data/interp/bah_rigid.f06'):
    open(C + '/fuzz_interp/bah_f06.bdf', 'w').write(inline(bah) + '$$F06\n' + open('tests/data/interp/bah_rigid.f06').read())
small = open('tests/data/robust/small_pch.bdf').read()
pch = C + '/fuzz_punch/modes.pch'
if os.path.exists(pch):
    open(C + '/fuzz_interp/small_pch.bdf', 'w').write(small + '$$PCH\n' + open(pch).read())
PY

sh tests/fuzz/make-corpus-upstream.sh >/dev/null   # fuzz_upstream_eqs, fuzz_upstream_modal
# eqmod's scripts with their netlists (fuzz_eqmod: tests/fuzz/eqmod_seeds.py)
rm -rf "${C:?}/fuzz_eqmod" && /usr/bin/python3 tests/fuzz/eqmod_seeds.py "$C/fuzz_eqmod"

for d in "$C"/*; do echo "$(basename "$d"): $(ls "$d" | wc -l) seeds"; done
