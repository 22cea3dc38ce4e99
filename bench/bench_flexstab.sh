#!/bin/sh
# bench/bench_flexstab.sh - flexstab's supersonic steady AIC (M 2) for a tapered wing with a tailplane, the tail
# in the wing's plane (planar kernel only), 0.3 root chords above it and 1e-4 above it (the tail-wing pairs by the
# parallel-plane kernel, fs_sup_influence_offset, adaptive quadrature), at about 500, 2000 and 4000 boxes; the
# subsonic vortex lattice (M 0.6) of the same boxes for comparison. Prints the whole run's wall, user and
# system time and peak resident memory (/usr/bin/time -v) and the machine's load average before each run.
# Target: the offset tail costs no more than a few times the coplanar one (before the fix of session 5 a
# 64-box wing and tail took 10 s at h = 0.3 and 55 s at 1e-4: the quadrature met round-off near Mach-cone ends).
# Figures only; nothing is asserted.
#   FL_BIN (programs, default bin), FLEXSTAB_BENCH_SIZES (default "500 2000 4000").
set -u
bin=${FL_BIN:-bin}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/flexstab_bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
loadavg() { cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?"; }
# deck: wing root chord 1.2, tip 0.6, semispan 5, nc x ns boxes; tail root chord 0.6 at x 3, semispan 1.5,
# nc/2 x ns/2 boxes, at height h; half model (AEROS SYMXZ = 1)
gen() {
    awk -v nc="$1" -v ns="$2" -v h="$3" -v M="$4" 'BEGIN {
        print "BEGIN BULK"; print "AEROS,0,0,1.,10.,10.,1"; printf "TRIM,1,%s\n", M; print "PAERO1,1"
        printf "CAERO1,1000,1,,%d,%d\n,0.,0.,0.,1.2,0.8,5.,0.,0.6\n", ns, nc
        printf "CAERO1,90000,1,,%d,%d\n,3.,0.,%s,0.6,3.3,1.5,%s,0.4\n", int(ns / 2), int(nc / 2), h, h
        print "ENDDATA" }'
}
echo "flexstab benchmark: $(nproc) cores, OMP_NUM_THREADS=${OMP_NUM_THREADS:-unset}"
echo "load average (1, 5, 15 min) at start: $(loadavg)"
printf '%6s %5s %6s %8s %8s %8s %8s  %s\n' boxes M tail_h wall_s user_s sys_s peak_MB load
for size in ${FLEXSTAB_BENCH_SIZES:-500 2000 4000}; do
    # wing nc x ns plus the tail's (nc/2)(ns/2): 1.25 nc ns boxes, ns = 1.5 nc
    nc=$(awk -v s="$size" 'BEGIN { n = int(sqrt(s / 1.875) / 2 + 0.5) * 2; print (n < 2 ? 2 : n) }')
    ns=$(( 3 * nc / 2 ))
    for run in "2.0 0.0" "2.0 0.3" "2.0 1e-4" "0.6 0.3"; do
        set -- $run
        gen "$nc" "$ns" "$2" "$1" >"$tmp/d.bdf"
        la=$(loadavg)
        if ! /usr/bin/time -v -o "$tmp/time" "$bin/flexstab" -q --no-table "$tmp/d.bdf" -o "$tmp/o.flm" 2>"$tmp/log"
        then
            echo "$size M $1 h $2: flexstab failed: $(tail -1 "$tmp/log")"
            continue
        fi
        n=$("$bin/flmat" list "$tmp/o.flm" | awk '$2 == "AJJ" { print $3; exit }')
        rss=$(sed -n 's/.*Maximum resident set size (kbytes): *//p' "$tmp/time")
        wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): *//p' "$tmp/time" |
            awk -F: '{ s = 0; for (i = 1; i <= NF; i++) s = 60 * s + $i; printf "%.2f", s }')
        user=$(sed -n 's/.*User time (seconds): *//p' "$tmp/time")
        sys=$(sed -n 's/.*System time (seconds): *//p' "$tmp/time")
        printf '%6s %5s %6s %8s %8s %8s %8.1f  %s\n' "$n" "$1" "$2" "$wall" "$user" "$sys" \
            "$(awk -v k="$rss" 'BEGIN { print k / 1024 }')" "$la"
    done
done
