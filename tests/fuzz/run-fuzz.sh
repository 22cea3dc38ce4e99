#!/bin/sh
# tests/fuzz/run-fuzz.sh - build the libFuzzer targets with clang-14 (-fsanitize=fuzzer,address,undefined)
# and run each for a set time, printing executions and coverage per target (docs/robustness.md).
#
#   sh tests/fuzz/run-fuzz.sh [SECONDS] [TARGET...]     run each target SECONDS (default 60)
#   sh tests/fuzz/run-fuzz.sh --build                    only build
#   sh tests/fuzz/run-fuzz.sh --replay [TARGET...]       run each target once over its seed corpus and its
#                                                        regression inputs (tests/fuzz/regress/TARGET/)
# Environment: FUZZ_JOBS  targets run at the same time (default 1; each is one process)
#              FUZZ_BUILD build directory (default build/fuzz); CLANG (default clang-14)
#              FUZZ_WORK  where the inputs found are kept (default FUZZ_BUILD/corpus)
#              FUZZ_LOGS, FUZZ_ARTIFACTS  logs and findings (default FUZZ_BUILD/logs, /artifacts)
#              FUZZ_WITH_REGRESS=1  also run tests/fuzz/regress/TARGET/ at the start of a timed run
#              FUZZ_RUNS  a fixed number of executions per target instead of SECONDS;
#              FUZZ_SEED  libFuzzer -seed (default: random); FUZZ_SAVE=0: do not copy findings into
#                         tests/fuzz/regress (they stay in FUZZ_ARTIFACTS)
#
# The libcommon and flmat sources are compiled directly with clang (the Makefile builds with gcc). The
# inputs the fuzzer finds go to FUZZ_BUILD/corpus/TARGET (kept between runs; the seed corpus
# tests/fuzz/corpus/TARGET is read, never written). A crash, leak, timeout or out-of-memory is copied to
# tests/fuzz/regress/TARGET/ so that tests/shell/fuzz_short.sh replays it from then on; the script then
# exits 1. Exit 0: every target ran its time without a finding.
set -u
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top" || exit 2
B=${FUZZ_BUILD:-build/fuzz}
case "$B" in /*) ;; *) B="$top/$B" ;; esac   # absolute: fuzz_deck runs in its own scratch directory
T="$top/tests/fuzz"
W=${FUZZ_WORK:-$B/corpus}
case "$W" in /*) ;; *) W="$top/$W" ;; esac
L=${FUZZ_LOGS:-$B/logs}                 # logs and findings of this run (two runs may share $B)
A=${FUZZ_ARTIFACTS:-$B/artifacts}
CLANG=${CLANG:-clang-14}
JOBS=${FUZZ_JOBS:-1}
ALL_TARGETS="fuzz_deck fuzz_matfile fuzz_flmat_import_csv fuzz_flmat_import_mm fuzz_flmat_import_op4 fuzz_f06 fuzz_punch fuzz_netlist fuzz_cards fuzz_interp fuzz_loads fuzz_modes fuzz_flexstab fuzz_ths fuzz_upstream_eqs fuzz_upstream_modal fuzz_eqmod"

mode=run
secs=60
case "${1:-}" in
--build) mode=build; shift ;;
--replay) mode=replay; shift ;;
--help|-h) sed -n '2,/^set -u/p' "$0" | grep '^#' | sed 's/^# \{0,1\}//'; exit 0 ;;
'') ;;
*[!0-9]*) echo "run-fuzz.sh: SECONDS must be a whole number, got '$1'" >&2; exit 2 ;;
*) secs=$1; shift ;;
esac
targets=${*:-$ALL_TARGETS}

if ! command -v "$CLANG" >/dev/null 2>&1; then
    echo "run-fuzz.sh: $CLANG not found (Debian packages clang-14 and libclang-rt-14-dev)" >&2
    exit 2
fi

# Sources of the code under test: every libcommon source, flmat's formats and eqmod's netlist parser go
# into one archive (a target links the members it uses); a program's card readers are linked into its own
# target only (prog_sources), so two programs' global names never meet.
LIB=$(cd libcommon && ls *.c | sed 's/\.c$//')
FLMAT="util fmt_csv fmt_mm fmt_op4"
EQMOD="netlist"
PROGCARDS="qr/cards eom/cards eom/indicial rha/cards rha/spectrum ths/cards ths/input ths/peaks"   # fuzz_cards: the programs' card readers
prog_sources() { # target -> the program sources compiled into it
    case "$1" in
    fuzz_cards) echo "$PROGCARDS" ;;
    fuzz_interp) echo "interp/interp_cards interp/interp_struct interp/interp_build interp/interp_spline" ;;
    fuzz_loads) echo "loads/cards loads/input loads/build" ;;
    fuzz_modes) echo "modes/model modes/elements modes/plates modes/substruct modes/solve" ;;
    fuzz_flexstab) echo "flexstab/input flexstab/steady flexstab/deriv flexstab/output flexstab/bodies dublat/aic dublat/bodies dublat/kernel dublat/horseshoe dublat/vmath" ;;
    fuzz_upstream_modal) echo "interp/interp_struct loads/input loads/upstream eom/struct eom/aero eom/cards eom/indicial eom/upstream dublat/input flexstab/elastic flexstab/steady flexstab/input flexstab/bodies dublat/aic dublat/bodies dublat/kernel dublat/horseshoe dublat/vmath" ;;
    fuzz_upstream_eqs) echo "qr/eom eqmod/ops ths/sys ths/lag" ;;
    fuzz_eqmod) echo "eqmod/ops" ;;
    fuzz_ths) echo "ths/input ths/cards ths/td_cards ths/sys ths/lag ths/peaks ths/td_solve ths/td_ss ths/rfa ths/td_turb ths/solve" ;;
    esac
}
# the libraries libcommon's linear algebra, FFT, ODE and sparse wrappers need (as the Makefile's LDLIBS)
LIBS="-lcholmod -lklu -lamd -lcolamd -lsuitesparseconfig -larpack -lsundials_cvode -lsundials_ida -lsundials_sunlinsolklu -lsundials_nvecserial -lsundials_sunmatrixsparse -llapacke -llapack -lopenblas -lfftw3 -lgomp -lm"
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
CFLAGS="-std=c17 -g -O1 -Wall -Wextra $SAN"
CPPFLAGS="-Ilibcommon -Iflmat -Ieqmod -Itests/fuzz -I/usr/include/suitesparse -D_DEFAULT_SOURCE -DFL_VERSION=\"0.1.0\""
# glibc defines CMPLX only for gcc; clang has the same builtin.
CMPLX_DEF='-DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y))'

# every libcommon allocation above 256 MB fails as on a small machine (tests/fuzz/fuzz_alloc_cap.c)
WRAP="-Wl,--wrap=fl_calloc,--wrap=fl_malloc,--wrap=fl_realloc,--wrap=fl_grow"
mkdir -p "$B/obj" "$L"

# stale OBJ SRC: is OBJ missing or older than SRC or any header it included (OBJ.d, written by clang -MMD)?
stale() {
    [ -f "$1" ] && [ -f "$1.d" ] || return 0
    for h in "$2" $(sed -e 's/^[^:]*://' -e 's/\\$//' "$1.d"); do
        [ -e "$h" ] || return 0
        [ "$h" -nt "$1" ] && return 0
    done
    return 1
}

compile() { # src obj [extra flags]
    src=$1 obj=$2; shift 2
    if stale "$obj" "$src"; then
        # shellcheck disable=SC2086
        # into a temporary, then renamed: another run building at the same time never links a half-written object
        if ! $CLANG $CPPFLAGS "$CMPLX_DEF" $CFLAGS "$@" -MMD -MF "$obj.d.$$" -c "$src" -o "$obj.$$" 2>"$obj.log.$$"; then
            echo "run-fuzz.sh: cannot compile $src:" >&2
            sed 's/^/    /' "$obj.log.$$" >&2
            rm -f "$obj.$$" "$obj.log.$$" "$obj.d.$$"
            return 1
        fi
        mv "$obj.log.$$" "$obj.log"
        mv "$obj.d.$$" "$obj.d"
        mv "$obj.$$" "$obj"
    fi
}

build() {
    objs=""
    for s in $LIB; do
        compile "libcommon/$s.c" "$B/obj/$s.o" -fsanitize=fuzzer-no-link || return 1
        objs="$objs $B/obj/$s.o"
    done
    for s in $FLMAT; do
        compile "flmat/$s.c" "$B/obj/flmat_$s.o" -fsanitize=fuzzer-no-link || return 1
        objs="$objs $B/obj/flmat_$s.o"
    done
    for s in $EQMOD; do
        compile "eqmod/$s.c" "$B/obj/eqmod_$s.o" -fsanitize=fuzzer-no-link || return 1
        objs="$objs $B/obj/eqmod_$s.o"
    done
    arch=$B/libflfuzz.a
    newer=0
    [ -f "$arch" ] || newer=1
    for o in $objs; do [ "$o" -nt "$arch" ] && newer=1; done
    if [ $newer = 1 ]; then
        # shellcheck disable=SC2086
        rm -f "$arch.$$" && ar rcs "$arch.$$" $objs && mv "$arch.$$" "$arch" || { echo "run-fuzz.sh: cannot make $arch" >&2; return 1; }
    fi
    compile tests/fuzz/fuzz_alloc_cap.c "$B/obj/fuzz_alloc_cap.o" -fsanitize=fuzzer-no-link || return 1
    for t in $targets; do
        compile "tests/fuzz/$t.c" "$B/obj/$t.o" -fsanitize=fuzzer-no-link || return 1
        pobjs=""
        for s in $(prog_sources "$t"); do
            compile "$s.c" "$B/obj/$(echo "$s" | tr / _).o" -fsanitize=fuzzer-no-link || return 1
            pobjs="$pobjs $B/obj/$(echo "$s" | tr / _).o"
        done
        relink=0
        [ -f "$B/$t" ] || relink=1
        for o in "$B/obj/$t.o" $pobjs "$B/obj/fuzz_alloc_cap.o" "$arch"; do [ "$o" -nt "$B/$t" ] && relink=1; done
        if [ $relink = 1 ]; then
            # shellcheck disable=SC2086
            $CLANG $SAN -fsanitize=fuzzer $WRAP -o "$B/$t.$$" "$B/obj/$t.o" $pobjs "$B/obj/fuzz_alloc_cap.o" "$arch" $LIBS \
                2>"$L/$t.link" || {
                echo "run-fuzz.sh: cannot link $t:" >&2; sed 's/^/    /' "$L/$t.link" >&2; rm -f "$B/$t.$$"; return 1; }
            mv "$B/$t.$$" "$B/$t"
        fi
    done
}

# Options of every run: no input may take 10 s or 2 GB; leaks are findings.
FUZZ_OPTS="-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048"

dict_of() { # target -> -dict=... or nothing
    d=$T/dict/$1.dict
    [ -f "$d" ] && echo "-dict=$d"
}

# replay TARGET: every seed and regression input once. Prints "ok"/"not ok" lines; returns 1 on failure.
replay() {
    t=$1 rc=0
    for dir in "$T/corpus/$t" "$T/regress/$t"; do
        [ -d "$dir" ] || continue
        files=$(find "$dir" -type f ! -name README | sort)
        [ -n "$files" ] || continue
        n=$(echo "$files" | wc -l)
        case "$dir" in */regress/*) what=regression ;; *) what=seed ;; esac
        log="$L/$t.replay.$what.log"
        # shellcheck disable=SC2086
        if echo "$files" | xargs "$B/$t" $FUZZ_OPTS -runs=1 >"$log" 2>&1; then
            echo "ok - $t: $n $what inputs replayed without a finding"
        else
            echo "not ok - $t: a $what input fails:"
            grep -aE 'ERROR|SUMMARY|invariant|Running:' "$log" | tail -8 | sed 's/^/#   /'
            rc=1
        fi
    done
    return $rc
}

# fuzz TARGET SECONDS: one timed run; prints the figures; returns 1 on a finding.
fuzz() {
    t=$1 s=$2
    mkdir -p "$W/$t" "$A/$t"
    log="$L/$t.log"
    seeds=""
    [ -d "$T/corpus/$t" ] && seeds="$T/corpus/$t"
    # FUZZ_WITH_REGRESS=1: the regression inputs are read (and so run) with the seeds at the start
    [ "${FUZZ_WITH_REGRESS:-0}" = 1 ] && [ -d "$T/regress/$t" ] && seeds="$seeds $T/regress/$t"
    # shellcheck disable=SC2086
    # FUZZ_RUNS: a fixed number of executions instead of a time (with FUZZ_SEED the run is then the same on
    # any machine and under any load: what make test needs to stay deterministic)
    if [ -n "${FUZZ_RUNS:-}" ]; then limit="-runs=$FUZZ_RUNS"; else limit="-max_total_time=$s"; fi
    "$B/$t" $FUZZ_OPTS $(dict_of "$t") $limit -print_final_stats=1 \
        ${FUZZ_SEED:+-seed=$FUZZ_SEED} -artifact_prefix="$A/$t/" "$W/$t" $seeds >"$log" 2>&1
    rc=$?
    execs=$(grep -a '^stat::number_of_executed_units:' "$log" | sed 's/.*: *//' | tail -1)
    rate=$(grep -a '^stat::average_exec_per_sec:' "$log" | sed 's/.*: *//' | tail -1)
    last=$(grep -aE '^#[0-9]+' "$log" | tail -1)
    cov=$(echo "$last" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')
    ft=$(echo "$last" | sed -n 's/.*ft: \([0-9]*\).*/\1/p')
    corp=$(echo "$last" | sed -n 's/.*corp: \([0-9]*\)\/\([0-9a-zA-Z]*\).*/\1 inputs (\2)/p')
    found=$(find "$A/$t" -type f -newer "$log.start" 2>/dev/null)
    nseed=$(find $seeds -type f 2>/dev/null | wc -l)
    if [ "$rc" -eq 0 ] && [ -z "$found" ]; then
        echo "$t: $nseed seed/regression inputs, then ${execs:-?} executions in ${s} s (${rate:-?}/s), cov: ${cov:-?} ft: ${ft:-?}, corpus ${corp:-?}, no crash"
        return 0
    fi
    echo "$t: FINDING after ${execs:-?} executions (cov: ${cov:-?} ft: ${ft:-?}); log $log"
    grep -aE '^==[0-9]+==ERROR|^SUMMARY|invariant failed|runtime error' "$log" | head -5 | sed 's/^/    /'
    if [ "${FUZZ_SAVE:-1}" = 0 ]; then
        for a in $found; do echo "    input kept in $a"; done
        return 1
    fi
    mkdir -p "$T/regress/$t"
    for a in $found; do
        cp "$a" "$T/regress/$t/"
        echo "    saved as regression input tests/fuzz/regress/$t/$(basename "$a")"
    done
    return 1
}

build || exit 2
[ "$mode" = build ] && exit 0

status=0
if [ "$mode" = replay ]; then
    for t in $targets; do replay "$t" || status=1; done
    exit $status
fi

echo "fuzzing $(echo $targets | wc -w) targets for $secs s each ($JOBS at a time), clang: $($CLANG --version | head -1)"
set -- $targets
while [ $# -gt 0 ]; do
    pids="" outs=""
    j=0
    while [ $# -gt 0 ] && [ $j -lt "$JOBS" ]; do
        touch "$L/$1.log.start"
        fuzz "$1" "$secs" >"$L/$1.summary" 2>&1 &
        pids="$pids $!" outs="$outs $1"
        shift
        j=$((j + 1))
    done
    for p in $pids; do wait "$p" || status=1; done
    for t in $outs; do cat "$L/$t.summary"; done
done
exit $status
