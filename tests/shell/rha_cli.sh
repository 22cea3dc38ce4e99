#!/bin/sh
# tests/shell/rha_cli.sh - rha end to end on a single-degree-of-freedom oscillator (tests/data/rha/sdof, see
# its README.md) assembled with flmat import, against references computed here in Python (numpy), independent
# of rha:
#   - Dryden input (GUSTPSD): A-bar and N0 of the loads X = x, SPRING = k x + c x' from the Lyapunov equation of
#     the oscillator driven by the Dryden forming filter (tolerance 3e-4 relative; rha's default tol 1e-3 is on
#     m0 and m2, its estimate is conservative); correlation X/SPRING > 0.999, X/MINUS X = -1 (1e-9);
#     CS 25.341(b) (GUSTDES, 20000 ft, F_g = 1): U_sigma = 90 - 11 * 20000/24000 = 80.8333 ft/s, limit loads
#     1 g +- U_sigma A-bar (1e-9 relative to the printed A-bar); the ellipse of X and SPRING;
#   - white noise (--psd white): m0 = Phi0 b^2 pi / (2 k c) and Rice's N0 = f_n = sqrt(k/m) / 2 pi (5e-4);
#   - a flat TABRND1 0.5 per Hz over 0-20 Hz with GUST WG V = 2 (Nastran semantics: per Hz, PSD of the input
#     scaled by (WG V)^2): rms against a fine numpy trapezoid of the same truncated integral (1e-3), and
#     A-bar independent of the GUST scale;
#   - --fixed on a coarse FREQ1 list: warning that the resonance is missed; adaptive: the same list gives the
#     Dryden answer;
#   - bad input: TABRND1 not increasing, negative PSD, no C3, a load file whose columns are not the
#     coordinates, an unknown --pair label, a non-equations file: exit codes and messages.
set -u
: "${FL_BIN:?}" "${FL_TMP:?}"
R="$FL_BIN/rha"
F="$FL_BIN/flmat"
D=tests/data/rha/sdof
T="$FL_TMP"
PY=/usr/bin/python3
check() { if eval "$2"; then echo "ok - $1"; else echo "not ok - $1"; fi; }

"$R" --help >"$T/help" 2>&1
check "--help exits 0 and names the outputs" "[ $? -eq 0 ] && grep -q 'STATS' '$T/help'"
"$R" --version >"$T/ver" 2>&1
check "--version exits 0" "[ $? -eq 0 ] && grep -q 'rha' '$T/ver'"
"$R" --bogus >/dev/null 2>&1
check "unknown option: exit 2" "[ $? -eq 2 ]"
"$R" "$D/dryden.bdf" >/dev/null 2>&1
check "missing equations file operand: exit 2" "[ $? -eq 2 ]"

A="--attr MACH=0.5 --attr VEL=100 --attr RHO=1 --attr Q=5000 --attr REFC=2"
mk() { n=$1; shift; "$F" import --from csv "$D/$n.csv" $A "$@" >/dev/null 2>&1; }
ok=1
mk KHH -o "$T/eom.flm" --kind eom || ok=0
for m in MHH BHH; do mk $m --append "$T/eom.flm" -o "$T/eom.flm" || ok=0; done
cp "$T/eom.flm" "$T/noc3.flm"
mk C3 --append "$T/eom.flm" -o "$T/eom.flm" --attr KFREQ=0 || ok=0
mk LM1 -o "$T/loads.flm" --kind loads || ok=0
mk LM2 --append "$T/loads.flm" -o "$T/loads.flm" || ok=0
mk LOAD1G --append "$T/loads.flm" -o "$T/loads.flm" || ok=0
mk LM1_badcol -o "$T/badloads.flm" --kind loads --name LM1 || ok=0
check "test files assembled with flmat import" "[ $ok -eq 1 ]"

"$R" "$D/dryden.bdf" "$T/eom.flm" "$T/loads.flm" -o "$T/dry.flm" --pair "X,SPRING" >"$T/dry.out" 2>"$T/dry.err"
rc=$?
check "Dryden run: exit 0" "[ $rc -eq 0 ]"
check "summary on stdout: converged, table of loads" "grep -q 'converged' '$T/dry.out' && grep -q '^SPRING' '$T/dry.out'"
for m in STATS CORR DESIGN DESCOR ELLIPSE FREQ HL; do
    "$F" export "$T/dry.flm" $m --to csv -o "$T/$m.csv" 2>/dev/null
done
"$F" list "$T/dry.flm" >"$T/list" 2>&1
check "output kind rha with deck and both upstream files" \
    "grep -q 'kind: *rha' '$T/list' && grep -q 'eom.flm  kind eom' '$T/list' && grep -q 'loads.flm  kind loads' '$T/list'"

$PY - "$T" <<'EOF' >"$T/py.out" 2>&1
import sys, csv, numpy as np
t = sys.argv[1]
m, c, k, b, V = 2.0, 0.4, 800.0, 3.0, 100.0
def rd(name):
    rows = list(csv.reader(open(f"{t}/{name}.csv")))
    return rows[0], {r[0]: [complex(x.replace('i', 'j')) if 'j' in x else float(x) for x in r[1:]] for r in rows[1:]}
hdr, st = rd("STATS")
ia, i0 = hdr.index("ABAR") - 1, hdr.index("N0 PER TIME") - 1
# Lyapunov: Dryden forming filter K (1 + sqrt3 tau s) / (1 + tau s)^2 driving the oscillator, W = pi
L, sig = 300.0, 1.7
tau, K = L / V, np.sqrt(sig**2 * L / (np.pi * V))
A = np.zeros((4, 4)); A[0, 1] = 1; A[1, 0] = -1 / tau**2; A[1, 1] = -2 / tau; A[2, 3] = 1
A[3, 0] = b * K / tau**2 / m; A[3, 1] = b * K * np.sqrt(3) / tau / m; A[3, 2] = -k / m; A[3, 3] = -c / m
Q = np.zeros((4, 4)); Q[1, 1] = np.pi
P = np.linalg.solve(np.kron(np.eye(4), A) + np.kron(A, np.eye(4)), -Q.reshape(-1, order='F')).reshape(4, 4, order='F')
vx, vv = P[2, 2], P[3, 3]
abar_x, n0 = np.sqrt(vx) / sig, np.sqrt(vv / vx) / (2 * np.pi)
# SPRING = k x + c x': variance k^2 vx + c^2 vv + 2 k c cov(x, x') (cov(x, x') = 0 for a stationary x)
abar_s = np.sqrt(k**2 * vx + c**2 * vv + 2 * k * c * P[2, 3]) / sig
ok = True
def cmp(what, got, want, tol):
    global ok
    e = abs(got / want - 1)
    print(f"{what}: rha {got:.8g} reference {want:.8g} rel {e:.2e}")
    if not e < tol: ok = False
cmp("A-bar X", st["X"][ia], abar_x, 3e-4)
cmp("N0 X", st["X"][i0], n0, 3e-4)
cmp("A-bar SPRING", st["SPRING"][ia], abar_s, 3e-4)
hc, cr = rd("CORR")
jx, js, jm = hc.index("X") - 1, hc.index("SPRING") - 1, hc.index("MINUS X") - 1
if not (cr["X"][js] > 0.999 and abs(cr["X"][jm] + 1) < 1e-9): ok = False; print("correlations", cr["X"])
hd, de = rd("DESIGN")
us = 90 - 11 * 20000 / 24000
for lab, g in (("X", 0.01), ("SPRING", 8.0)):
    ab = st[lab][ia]
    want = (g + us * ab, g - us * ab)
    got = (de[lab][hd.index("LIMIT +") - 1], de[lab][hd.index("LIMIT -") - 1])
    if not all(abs(a - w) <= 1e-9 * abs(us * ab) + 1e-12 for a, w in zip(got, want)): ok = False; print("design", lab, got, want)
# correlated: SPRING when X is at its design value = 8 + U rho A_S
hq, dc = rd("DESCOR")
want = 8.0 + us * cr["X"][js] * st["SPRING"][ia]
if not abs(dc["SPRING"][hq.index("X") - 1] - want) < 1e-9 * abs(want): ok = False; print("descor", dc["SPRING"], want)
he = list(csv.reader(open(f"{t}/ELLIPSE.csv")))
pts = np.array([[float(x) for x in r[1:]] for r in he[1:]])
# the ellipse's extreme in X is 1 g + U A-bar_X (72 points: theta = 0 is on it)
if not abs(pts[:, 0].max() - (0.01 + us * st["X"][ia])) < 1e-9: ok = False; print("ellipse", pts[:, 0].max())
print("PASS" if ok else "FAIL")
EOF
check "Dryden: A-bar, N0 vs Lyapunov (3e-4), correlations, CS 25.341(b) limits, ellipse" "grep -q '^PASS' '$T/py.out'"
[ -n "${FL_VERBOSE:-}" ] && cat "$T/py.out"

"$R" "$D/dryden.bdf" "$T/eom.flm" -o "$T/q.flm" --psd white --white-level 0.7 >"$T/w.out" 2>"$T/w.err"
rc=$?
check "white noise without loads (coordinates only): exit 0" "[ $rc -eq 0 ] && grep -q '^x ' '$T/w.out'"
"$F" export "$T/q.flm" STATS --to csv -o "$T/qs.csv" 2>/dev/null
$PY - "$T/qs.csv" <<'EOF' >"$T/pyw.out" 2>&1
import sys, csv, numpy as np
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]; x = [float(v) for v in rows[1][1:]]
m, c, k, b = 2.0, 0.4, 800.0, 3.0
rms, n0 = x[h.index("RMS") - 1], x[h.index("N0 PER TIME") - 1]
m0 = 0.7 * b * b * np.pi / (2 * k * c)
e1, e2 = abs(rms**2 / m0 - 1), abs(n0 / (np.sqrt(k / m) / (2 * np.pi)) - 1)
print(e1, e2)
print("PASS" if e1 < 5e-4 and e2 < 5e-4 and x[h.index("ABAR") - 1] == 0 else "FAIL")
EOF
check "white noise: m0 closed form and Rice N0 = f_n (5e-4); A-bar undefined (0)" "grep -q '^PASS' '$T/pyw.out'"

"$R" "$D/flat_table.bdf" "$T/eom.flm" "$T/loads.flm" -o "$T/flat.flm" >"$T/f.out" 2>"$T/f.err"
rc=$?
"$F" export "$T/flat.flm" STATS --to csv -o "$T/fs.csv" 2>/dev/null
$PY - "$T/fs.csv" <<'EOF' >"$T/pyf.out" 2>&1
import sys, csv, numpy as np
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]; st = {r[0]: [float(v) for v in r[1:]] for r in rows[1:]}
m, c, k, b = 2.0, 0.4, 800.0, 3.0
w = np.linspace(0, 2 * np.pi * 20, 4000001)
phi = 4 * 0.5 / (2 * np.pi)          # (WG V)^2 G / 2 pi per rad/s
g = np.abs(b / (k - m * w**2 + 1j * c * w))**2 * phi
m0 = np.trapz(g, w)
rms = st["X"][h.index("RMS") - 1]
abar = st["X"][h.index("ABAR") - 1]
sigw = np.sqrt(4 * 0.5 * 20)
e1, e2 = abs(rms / np.sqrt(m0) - 1), abs(abar / (np.sqrt(m0) / sigw) - 1)
print(rms, np.sqrt(m0), e1, e2)
print("PASS" if e1 < 1e-3 and e2 < 1e-3 else "FAIL")
EOF
check "TABRND1 per Hz with GUST WG V scaling: rms vs fine trapezoid (1e-3), A-bar = rms / sigma_w" \
    "[ $rc -eq 0 ] && grep -q '^PASS' '$T/pyf.out'"

"$R" "$D/coarse.bdf" "$T/eom.flm" "$T/loads.flm" -o "$T/c.flm" --fixed >/dev/null 2>"$T/c.err"
rc=$?
check "--fixed coarse list: warning names the missed resonance" \
    "[ $rc -eq 0 ] && grep -q 'no point within the half-power band of the resonance at 3.183' '$T/c.err' && grep -q 'peak is missed' '$T/c.err'"
"$R" "$D/coarse.bdf" "$T/eom.flm" "$T/loads.flm" -o "$T/c2.flm" >/dev/null 2>"$T/c2.err"
"$F" export "$T/c2.flm" STATS --to csv -o "$T/c2.csv" 2>/dev/null
"$F" export "$T/dry.flm" STATS --to csv -o "$T/d2.csv" 2>/dev/null
$PY - "$T/c2.csv" "$T/d2.csv" <<'EOF' >"$T/pyc.out" 2>&1
import sys, csv
def ab(p):
    rows = list(csv.reader(open(p))); h = rows[0]
    return {r[0]: float(r[h.index("ABAR")]) for r in rows[1:]}
a, b = ab(sys.argv[1]), ab(sys.argv[2])
# same oscillator and spectrum shape (sigma 1 vs 1.7: A-bar is per unit rms); the list only covers 0.01-9.76 Hz
print(a["X"], b["X"]); print("PASS" if abs(a["X"] / b["X"] - 1) < 2e-3 else "FAIL")
EOF
check "adaptive on the same coarse list: peak resolved, A-bar as with the automatic grid (2e-3)" "grep -q '^PASS' '$T/pyc.out'"

"$R" "$D/bad_table.bdf" "$T/eom.flm" -o "$T/x.flm" >/dev/null 2>"$T/e1"
rc=$?
check "TABRND1 not increasing: exit 3, file:line and the point" \
    "[ $rc -eq 3 ] && grep -q 'bad_table.bdf:3: TABRND1 20: frequencies are not in increasing order (point 3, f = 1 Hz, follows f = 2 Hz)' '$T/e1'"
"$R" "$D/neg_table.bdf" "$T/eom.flm" -o "$T/x.flm" >/dev/null 2>"$T/e2"
rc=$?
check "TABRND1 negative PSD: exit 3" "[ $rc -eq 3 ] && grep -q 'PSD -0.5 at f = 2 Hz is negative' '$T/e2'"
"$R" "$D/dryden.bdf" "$T/noc3.flm" -o "$T/x.flm" >/dev/null 2>"$T/e3"
rc=$?
check "no C3 in the equations: exit 3" "[ $rc -eq 3 ] && grep -q 'no gust column C3' '$T/e3'"
"$R" "$D/dryden.bdf" "$T/eom.flm" "$T/badloads.flm" -o "$T/x.flm" >/dev/null 2>"$T/e4"
rc=$?
check "load columns not the coordinates: exit 3" \
    "[ $rc -eq 3 ] && grep -q \"badloads.flm: matrix LM1 column 1 is labelled 'y', the equations of motion $T/eom.flm have 'x'\" '$T/e4'"
"$R" "$D/dryden.bdf" "$T/eom.flm" "$T/loads.flm" -o "$T/x.flm" --pair "X,NOPE" >/dev/null 2>"$T/e5"
rc=$?
check "unknown --pair label: exit 2" "[ $rc -eq 2 ] && grep -q \"unknown: 'NOPE'\" '$T/e5'"
"$R" "$D/dryden.bdf" "$T/loads.flm" -o "$T/x.flm" >/dev/null 2>"$T/e6"
rc=$?
check "a loads file as equations: exit 3" "[ $rc -eq 3 ] && grep -q \"is a 'loads' file\" '$T/e6'"
check "no output written on failure" "[ ! -f '$T/x.flm' ]"
