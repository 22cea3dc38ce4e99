/*
 * test_ths_frf.c - ths's frequency responses are rha's (libcommon fl_eqs / fl_frf): the not-a-knot spline in k,
 * held beyond the table, with several right-hand-side columns.
 *
 * Reference (independent of the interpolation code): a not-a-knot cubic spline reproduces a cubic polynomial
 * exactly (de Boor, A Practical Guide to Splines, 1978, ch. IV), so with tabulated M4(k), Im A(k) = omega M5(k) and
 * C3(k) that are cubics in k the FRF anywhere inside the table equals the direct complex solve with the exact cubic
 * matrices (tolerance 1e-10 relative; piecewise linear interpolation, ths's former method, misses by ~1e-3 here,
 * which the test also shows, so it would fail if ths still interpolated linearly). Beyond the table M4 and M5 are
 * held (Re A constant, Im A proportional to omega), checked the same way (1e-12). The lag-state form against the
 * closed form of an oscillator with a Kussner filter and a gust delay (1e-13).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "fl.h"
#include "../../ths/ths.h"

#define NK 6
static const double VEL = 50.0, REFC = 2.0; /* omega = 50 k */

/* Exact cubic aerodynamics: M4(k) (2 x 2), Im A(k) (2 x 2) and C3(k) (2 x 2 columns). */
static void exact(double k, double *m4, double *ima, double complex *c3)
{
    double p = k, p2 = k * k, p3 = k * k * k;
    m4[0] = 300.0 * (1 + 0.4 * p - 0.7 * p2 + 0.2 * p3);
    m4[1] = 40.0 * (p - p3);
    m4[2] = -60.0 * (1 + p2);
    m4[3] = 900.0 * (1 - 0.5 * p + 0.3 * p3);
    ima[0] = 120.0 * (p + 0.5 * p2 - 0.3 * p3);
    ima[1] = -20.0 * p2;
    ima[2] = 35.0 * (p - 0.2 * p3);
    ima[3] = 200.0 * (p + p2);
    c3[0] = 10.0 * (1 - p2) + I * 4.0 * (p - p3);
    c3[1] = 3.0 * p + I * (1 + p3);
    c3[2] = -2.0 + I * 5.0 * p2;
    c3[3] = 7.0 * (1 + 0.5 * p3) - I * 2.0 * p;
}

static const double M1[4] = {2000.0, 100.0, 100.0, 8000.0}, M2[4] = {4.0, 0.0, 0.0, 9.0},
                    M3[4] = {3.0, 0.2, 0.2, 1.5};

static void direct(double omega, const double *m4, const double *ima, const double complex *c3, double complex *h)
{
    double complex z[4];
    for (int i = 0; i < 4; i++)
        z[i] = M1[i] + I * omega * M2[i] - omega * omega * M3[i] + m4[i] + I * ima[i];
    double complex det = z[0] * z[3] - z[2] * z[1];
    for (int c = 0; c < 2; c++) { /* control input: r = 1 */
        double complex b0 = c3[2 * c], b1 = c3[2 * c + 1];
        h[2 * c] = (z[3] * b0 - z[2] * b1) / det;
        h[2 * c + 1] = (-z[1] * b0 + z[0] * b1) / det;
    }
}

static void test_spline_in_k(void **state)
{
    (void)state;
    fl_ctx ctx;
    fl_ctx_init(&ctx, "ths");
    ctx.log = NULL;
    const double kt[NK] = {0.0, 0.1, 0.25, 0.45, 0.7, 1.0};
    double m4[NK][4], m5[NK][4], ima[4];
    double complex c3[NK][4];
    ths_kdata kd[NK];
    for (int j = 0; j < NK; j++) {
        exact(kt[j], m4[j], ima, c3[j]);
        double w = kt[j] * 2 * VEL / REFC;
        for (int i = 0; i < 4; i++)
            m5[j][i] = w > 0 ? ima[i] / w : 0.0;
        kd[j] = (ths_kdata){.k = kt[j], .m4 = m4[j], .m5 = w > 0 ? m5[j] : NULL, .c3 = c3[j]};
    }
    ths_sys *s = ths_sys_new(&ctx, 2, 2, M1, M2, M3, VEL, REFC, false, NK, kd);
    assert_non_null(s);
    double worst = 0, worst_lin = 0;
    for (int t = 0; t <= 40; t++) {
        double k = 0.025 * t, omega = k * 2 * VEL / REFC;
        double e4[4], ei[4];
        double complex ec[4], ref[4], hq[4];
        exact(k, e4, ei, ec);
        direct(omega, e4, ei, ec, ref);
        assert_int_equal(ths_frf(&ctx, s, omega, hq, NULL), FL_EXIT_OK);
        double big = 0, err = 0;
        for (int i = 0; i < 4; i++) {
            big = fmax(big, cabs(ref[i]));
            err = fmax(err, cabs(hq[i] - ref[i]));
        }
        worst = fmax(worst, err / big);
        /* what linear interpolation of the same table gives (ths's former method) */
        int j = 0;
        while (j + 2 < NK && kt[j + 1] < k)
            j++;
        double a = (kt[j + 1] - k) / (kt[j + 1] - kt[j]), l4[4], li[4], ia[4], ib[4];
        double complex lc[4], hl[4], ca[4], cb[4];
        exact(kt[j], l4, ia, ca);
        exact(kt[j + 1], li, ib, cb);
        for (int i = 0; i < 4; i++) {
            l4[i] = a * l4[i] + (1 - a) * li[i];
            li[i] = a * ia[i] + (1 - a) * ib[i];
            lc[i] = a * ca[i] + (1 - a) * cb[i];
        }
        direct(omega, l4, li, lc, hl);
        for (int i = 0; i < 4; i++)
            worst_lin = fmax(worst_lin, cabs(hl[i] - ref[i]) / big);
    }
    printf("# FRF inside the table vs exact cubic aerodynamics: spline %.2e, linear would be %.2e\n", worst,
           worst_lin);
    assert_true(worst < 1e-10);
    assert_true(worst_lin > 1e-4);
    /* beyond the table: M4, M5 (and C3) held at k = 1 */
    double e4[4], ei[4];
    double complex ec[4], ref[4], hq[4];
    exact(1.0, e4, ei, ec);
    for (int t = 1; t <= 3; t++) {
        double k = 1.0 + 0.5 * t, omega = k * 2 * VEL / REFC;
        double ih[4];
        for (int i = 0; i < 4; i++)
            ih[i] = ei[i] * k; /* Im A = omega M5(1) */
        direct(omega, e4, ih, ec, ref);
        assert_int_equal(ths_frf(&ctx, s, omega, hq, NULL), FL_EXIT_OK);
        for (int i = 0; i < 4; i++)
            assert_true(cabs(hq[i] - ref[i]) < 1e-12 * cabs(ref[i]) + 1e-300);
    }
    ths_sys_free(s);
    fl_ctx_done(&ctx);
}

/*
 * The lag-state form (ths_frf_lag): an oscillator m q'' + c q' + k q = b v written as x' = A x + B v, x = [q; q'],
 * with a one-state Kussner filter K(s) = kd + kc kb / (s - ka) and a gust delay tau: H(i omega) per unit gust
 * velocity = b K e^{-i omega tau} / (V (k - m omega^2 + i c omega)) (closed form, 1e-13), loads 2 q + q' + 0.5 q''
 * the same times (2 + i omega - omega^2 / 2); and at complex s (the exponential window) likewise.
 */
static void test_lag_state(void **state)
{
    (void)state;
    fl_ctx ctx;
    fl_ctx_init(&ctx, "ths");
    ctx.log = NULL;
    const double m = 2.0, c = 0.8, k = 800.0, b = 30.0, tau = 0.05, ka = -3.0, kb = 1.0, kc = 1.5, kd = 0.5;
    double m1 = k, m2 = c, m3 = m;
    double complex c3 = b; /* the table form (unused by the lag path) */
    ths_kdata kd0 = {.k = 0.0, .c3 = &c3};
    ths_sys *s = ths_sys_new(&ctx, 1, 1, &m1, &m2, &m3, VEL, REFC, true, 1, &kd0);
    assert_non_null(s);
    double l1[1] = {2.0}, l2[1] = {1.0}, l3[1] = {0.5};
    ths_kdata lk = {.k = 0.0};
    assert_int_equal(ths_sys_set_loads(&ctx, s, 1, l1, l2, l3, 1, &lk), FL_EXIT_OK);
    fl_lagstate *l = calloc(1, sizeof *l);
    assert_non_null(l);
    l->ns = 2, l->ng = 1, l->nf = 1, l->kd = kd;
    l->a = calloc(4, sizeof *l->a), l->b = calloc(2, sizeof *l->b), l->delay = calloc(1, sizeof *l->delay);
    l->ka = calloc(1, sizeof *l->ka), l->kb = calloc(1, sizeof *l->kb), l->kc = calloc(1, sizeof *l->kc);
    assert_true(l->a && l->b && l->delay && l->ka && l->kb && l->kc);
    l->a[2] = 1.0, l->a[1] = -k / m, l->a[3] = -c / m, l->b[1] = b / m, l->delay[0] = tau;
    l->ka[0] = ka, l->kb[0] = kb, l->kc[0] = kc;
    s->lag = l;
    const double complex sv[4] = {0.0, 5.0 * I, 20.0 * I, 0.3 + 7.0 * I};
    for (int t = 0; t < 4; t++) {
        double complex h[2], kk = kd + kc * kb / (sv[t] - ka);
        double complex ref = b * kk * cexp(-sv[t] * tau) / (VEL * (k + c * sv[t] + m * sv[t] * sv[t]));
        double complex refl = (2.0 + sv[t] + 0.5 * sv[t] * sv[t]) * ref;
        assert_int_equal(ths_frf_s(&ctx, s, sv[t], h), FL_EXIT_OK);
        assert_true(cabs(h[0] - ref) < 1e-13 * cabs(ref));
        assert_true(cabs(h[1] - refl) < 1e-13 * cabs(refl));
    }
    /* at the Kussner filter's pole s = ka, sI - KUSSA is singular: the message names the equations file, the
     * flight condition and s (issue 17) */
    s->path = "lag.flm";
    s->mach = 0.7;
    double complex hbad[2];
    assert_int_equal(ths_frf_s(&ctx, s, ka, hbad), FL_EXIT_NUMERIC);
    if (!strstr(ctx.errmsg, "equations of lag.flm at MACH = 0.7, V = 50, s = -3+0i rad/s: Kussner filter (sI - KUSSA)"))
        fail_msg("'%s'", ctx.errmsg);
    double complex roots[3];
    size_t nr;
    assert_int_equal(ths_roots(&ctx, s, roots, &nr), FL_EXIT_OK);
    assert_int_equal(nr, 3); /* the oscillator's pair and the filter's ka */
    ths_sys_free(s);
    fl_ctx_done(&ctx);
}

/* Z(s) of the exponential window, M1 = M2 = 0 (a free mass): singular at s = 0; the message names the
 * equations file, the flight condition and s. */
static void test_window_singular_message(void **state)
{
    (void)state;
    fl_ctx ctx;
    fl_ctx_init(&ctx, "ths");
    ctx.log = NULL;
    double m1 = 0.0, m2 = 0.0, m3 = 2.0;
    double complex c3 = 1.0;
    ths_kdata kd0 = {.k = 0.0, .c3 = &c3};
    ths_sys *s = ths_sys_new(&ctx, 1, 1, &m1, &m2, &m3, VEL, REFC, true, 1, &kd0);
    assert_non_null(s);
    s->path = "free.flm";
    s->mach = 0.25;
    double complex h[1];
    assert_int_equal(ths_frf_s(&ctx, s, 0.0, h), FL_EXIT_NUMERIC);
    if (!strstr(ctx.errmsg, "equations of free.flm at MACH = 0.25, V = 50, s = 0+0i rad/s: Z(s) of the exponential window"))
        fail_msg("'%s'", ctx.errmsg);
    assert_int_equal(ths_frf_s(&ctx, s, 0.5, h), FL_EXIT_OK);   /* Z(0.5) = 0.5, per unit gust velocity: h = 1 / (0.5 V) */
    assert_true(cabs(h[0] - 1.0 / (0.5 * VEL)) < 1e-15);
    ths_sys_free(s);
    fl_ctx_done(&ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spline_in_k),
        cmocka_unit_test(test_lag_state),
        cmocka_unit_test(test_window_singular_message),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
