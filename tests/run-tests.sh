#!/bin/sh
# tests/run-tests.sh - run every unit test binary and every shell test, count, and end with the line
# "N passed, N failed". Called by `make test` (FL_BIN: freshly built programs, FL_UNIT: unit test binaries).
#
# Unit tests are cmocka programs: each test case counts once ("[       OK ]" / "[  FAILED  ]" lines).
# Shell tests (tests/shell/*.sh and cases/*/run-test.sh) print TAP-like lines "ok - text" / "not ok - text";
# each line counts once; a script that exits non-zero having printed no line counts as one failure.
# FL_VALGRIND=1 runs the unit tests under valgrind memcheck (an error makes the test fail), and the shell tests
# with every program of FL_BIN wrapped in valgrind (memcheck, definite leaks are errors): each program run
# that reports an error adds one failure to its script, with the valgrind log shown.
# FL_ONLY=PATTERN restricts the run to tests whose file name contains PATTERN.
# FL_SAN_BIN, FL_SAN_UNIT (set by `make test`): after the pass over FL_BIN and FL_UNIT, the same tests again
# with the AddressSanitizer + UBSan build (programs and unit tests of build/asan), each line and failure marked
# "asan"; tests/shell/fuzz_short.sh only in the first pass (the fuzz targets are sanitizer builds themselves).
# The last line counts both passes.
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
: "${FL_BIN:?FL_BIN must name the directory of freshly built programs}"
: "${FL_UNIT:?FL_UNIT must name the directory of unit test binaries}"
export FL_TOP="$top"
release_path=$PATH
pass=0
fail=0
log=$(mktemp -d "${TMPDIR:-/tmp}/fltest.XXXXXX")
failed_list=""

count_tap() { # file -> sets p f
    p=$(grep -c '^ok\b' "$1")
    f=$(grep -c '^not ok\b' "$1")
}

tally() { # name out: add this test's p passed and f failed to the totals, print its line (and its output when it failed)
    pass=$((pass + p)); fail=$((fail + f))
    if [ "$f" -gt 0 ]; then
        failed_list="$failed_list $tag$1"
        echo "FAIL $tag$1 ($p passed, $f failed)"; sed 's/^/    /' "$2" | tail -40
    else
        echo "ok   $tag$1 ($p)"
    fi
}

# One pass over the unit tests of $FL_UNIT and the shell tests with the programs of $FL_BIN; tag prefixes the
# lines and the failures ("" or "asan ").
run_pass() {
    tag=$1
    export FL_BIN
    PATH="$FL_BIN:$release_path"
    export PATH
    for t in "$FL_UNIT"/test_*; do
        [ -x "$t" ] || continue
        name=$(basename "$t")
        case "$name" in *.o|*.d) continue ;; esac
        if [ -n "${FL_ONLY:-}" ]; then case "$name" in *"$FL_ONLY"*) ;; *) continue ;; esac; fi
        out="$log/$tag$name.out"
        if [ "${FL_VALGRIND:-0}" = 1 ]; then
            (cd "$top" && OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
                --show-leak-kinds=definite "$t") >"$out" 2>&1
        else
            (cd "$top" && "$t") >"$out" 2>&1
        fi
        rc=$?
        p=$(grep -c '^\[       OK \]' "$out")
        f=$(grep -c '^\[  FAILED  \]' "$out")
        # cmocka prints a summary "[  FAILED  ] N test(s), listed below:" too; count only per-test lines.
        f2=$(grep -c '^\[  FAILED  \] [0-9]* test(s)' "$out")
        f=$((f - f2))
        if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
        tally "$name" "$out"
    done

    real_bin=$FL_BIN
    if [ "${FL_VALGRIND:-0}" = 1 ]; then
        # wrappers with the programs' names: scripts call "$FL_BIN/prog" or prog from PATH
        vbin="$log/vbin"
        mkdir -p "$vbin" "$log/vglog"
        # reachable by the user a test drops to (robust_write.sh runs flmat as nobody): the wrappers and the logs
        chmod 755 "$log" "$vbin" "$log/vglog"
        for b in "$real_bin"/*; do
            [ -x "$b" ] || continue
            n=$(basename "$b")
            cat >"$vbin/$n" <<WRAP
#!/bin/sh
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
exec valgrind -q --leak-check=full --errors-for-leak-kinds=definite --show-leak-kinds=definite \\
    --log-file="\$FL_VGLOG/$n.%p.vg" "$b" "\$@"
WRAP
            chmod +x "$vbin/$n"
        done
    fi

    for s in "$top"/tests/shell/*.sh "$top"/cases/*/run-test.sh; do
        [ -f "$s" ] || continue
        rel=${s#"$top"/}
        if [ -n "${FL_ONLY:-}" ]; then case "$rel" in *"$FL_ONLY"*) ;; *) continue ;; esac; fi
        [ -n "$tag" ] && [ "$rel" = tests/shell/fuzz_short.sh ] && continue
        out="$log/$tag$(echo "$rel" | tr / _).out"
        tmp=$(mktemp -d "$log/tmp.XXXXXX")
        if [ "${FL_VALGRIND:-0}" = 1 ]; then
            vgl="$log/vglog/$(echo "$rel" | tr / _)"
            mkdir -p "$vgl" && chmod 1777 "$vgl"
            (cd "$top" && FL_TMP="$tmp" FL_BIN="$vbin" PATH="$vbin:$PATH" FL_VGLOG="$vgl" sh "$s") >"$out" 2>&1
            rc=$?
            for v in "$vgl"/*.vg; do
                [ -s "$v" ] || continue
                echo "not ok - valgrind: $(basename "$v" .vg) reported errors:" >>"$out"
                sed 's/^/    /' "$v" | head -30 >>"$out"
            done
        else
            (cd "$top" && FL_TMP="$tmp" sh "$s") >"$out" 2>&1
            rc=$?
        fi
        count_tap "$out"
        if [ "$rc" -ne 0 ] && [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then f=1; fi
        tally "$rel" "$out"
    done
}

run_pass ""
if [ -n "${FL_SAN_BIN:-}" ] && [ -n "${FL_SAN_UNIT:-}" ] && [ "${FL_VALGRIND:-0}" != 1 ]; then
    echo "--- the same tests with AddressSanitizer and UBSan (build/asan)"
    FL_BIN=$FL_SAN_BIN
    FL_UNIT=$FL_SAN_UNIT
    run_pass "asan "
fi

[ -n "$failed_list" ] && echo "failed:$failed_list"
rm -rf "$log"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
