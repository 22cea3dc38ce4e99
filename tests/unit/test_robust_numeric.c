/*
 * test_robust_numeric.c - the numerical defences of libcommon's linear algebra (issue 17; docs/robustness.md
 * section 3): every factorization and eigensolver refuses a matrix with a NaN or an Inf entry with
 * FL_EXIT_NUMERIC and the message "WHAT: matrix has non-finite entries" (before this, the eigensolvers and the
 * least-squares solver passed NaN to LAPACK, which returned NaN eigenvalues or a misleading "did not
 * converge"); an exactly singular and a numerically singular matrix (rank 1, condition ~1e16) are refused by
 * the LU with their own messages; an ill-conditioned but usable one (condition ~1e11) is solved with a warning.
 * The equations' frequency response (fl_frf_at) names the equations file and the flight condition.
 * fl_frf, solving the frequencies in parallel, reports the failure at the lowest frequency index.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "fl.h"
#include "fl_eqs.h"
#include "fl_linalg.h"

static fl_ctx quiet(void)
{
    fl_ctx c;
    fl_ctx_init(&c, "test");
    c.log = NULL;
    return c;
}

static void expect_nonfinite(fl_ctx *c, int rc, const char *what)
{
    if (rc != FL_EXIT_NUMERIC)
        fail_msg("%s: exit %d, '%s'", what, rc, c->errmsg ? c->errmsg : "(no message)");
    char want[128];
    snprintf(want, sizeof want, "%s: matrix has non-finite entries", what);
    assert_string_equal(c->errmsg, want);
    fl_ctx_done(c);
}

static void test_eigensolvers_refuse_nan_and_inf(void **state)
{
    (void)state;
    const double bad[2] = {NAN, INFINITY};
    for (int q = 0; q < 2; q++) {
        double a[4] = {2, 1, 1, 3}, b[4] = {1, 0, 0, 1}, w[2];
        double complex wc[2], vr[4];
        a[3] = bad[q];
        fl_ctx c = quiet();
        double s[4];
        memcpy(s, a, sizeof s);
        expect_nonfinite(&c, fl_eig_sym(&c, 2, s, w, "KHH"), "KHH");
        c = quiet();
        memcpy(s, a, sizeof s);
        expect_nonfinite(&c, fl_eig_sym_gen(&c, 2, s, b, w, "K, M of the a-set"), "K, M of the a-set");
        c = quiet();
        expect_nonfinite(&c, fl_eig_real(&c, 2, a, wc, vr, "state matrix at V = 100"), "state matrix at V = 100");
        double complex z[4] = {1, 0, 0, 1};
        z[1] = bad[q] + I;
        c = quiet();
        expect_nonfinite(&c, fl_eig_complex(&c, 2, z, wc, vr, "K method at k = 0.1"), "K method at k = 0.1");
        double complex h[4] = {1, 0, 0, 1};
        h[3] = bad[q];
        c = quiet();
        expect_nonfinite(&c, fl_eig_herm(&c, 2, h, w, "cross-spectral matrix"), "cross-spectral matrix");
        c = quiet();
        memcpy(s, a, sizeof s);
        expect_nonfinite(&c, fl_chol_real(&c, 2, s, "M"), "M");
        /* least squares: a bad entry in the matrix or in the right-hand side */
        double l[6] = {1, 1, 1, 0, 1, 2}, r[3] = {1, 2, 3};
        c = quiet();
        l[4] = bad[q];
        expect_nonfinite(&c, fl_lstsq_real(&c, 3, 2, l, 1, r, "RFA fit"), "RFA fit");
        double l2[6] = {1, 1, 1, 0, 1, 2};
        r[2] = bad[q];
        c = quiet();
        expect_nonfinite(&c, fl_lstsq_real(&c, 3, 2, l2, 1, r, "RFA fit"), "RFA fit");
        /* the LU factorizations (checked before this change too) */
        c = quiet();
        fl_lu lu;
        expect_nonfinite(&c, fl_lu_factor_real(&c, &lu, 2, a, "AJJ at M=0.5 k=0.1"), "AJJ at M=0.5 k=0.1");
        fl_lu_free(&lu);
    }
}

/* Least squares whose columns are dependent to round-off (column 2 = column 1 (1 + 1e-15)): dgels passes it (R's
 * diagonal is not zero); the condition estimate tells (below FL_RCOND_LSTSQ), and is about 1 for a well-posed fit
 * of y = 1 + 2 t through three exact points, which is solved to 1e-14. */
static void test_lstsq_ill_conditioned(void **state)
{
    (void)state;
    double a[6] = {1, 2, 3, 1 * (1 + 1e-15), 2 * (1 + 1e-15), 3 * (1 + 1e-15)}, b[3] = {1, 2, 3}, rc = 1;
    fl_ctx c = quiet();
    assert_int_equal(fl_lstsq_real_rcond(&c, 3, 2, a, 1, b, "RFA fit of QHH", &rc), FL_EXIT_OK);
    assert_true(rc < FL_RCOND_LSTSQ);
    double g[6] = {1, 1, 1, 0, 1, 2}, y[3] = {1, 3, 5};
    c = quiet();
    assert_int_equal(fl_lstsq_real_rcond(&c, 3, 2, g, 1, y, "fit", &rc), FL_EXIT_OK);
    assert_true(rc > 0.05 && fabs(y[0] - 1) < 1e-14 && fabs(y[1] - 2) < 1e-14);
}

/* The finite case still works: eigenvalues of [[2, 1], [1, 3]] are (5 -+ sqrt 5) / 2. */
static void test_eigensolver_finite_unchanged(void **state)
{
    (void)state;
    double a[4] = {2, 1, 1, 3}, w[2];
    fl_ctx c = quiet();
    assert_int_equal(fl_eig_sym(&c, 2, a, w, "A"), FL_EXIT_OK);
    assert_true(fabs(w[0] - (5 - sqrt(5)) / 2) < 1e-14 && fabs(w[1] - (5 + sqrt(5)) / 2) < 1e-14);
    fl_ctx_done(&c);
}

/* Exactly singular, numerically singular (condition ~ 1e16 > 1 / FL_RCOND_FAIL), ill-conditioned (~ 1e11:
 * solved, with a warning): the three answers of the condition estimate. */
static void test_lu_singular_and_ill_conditioned(void **state)
{
    (void)state;
    double b[2];
    fl_ctx c = quiet();
    double s0[4] = {1, 2, 2, 4};   /* rank 1 exactly */
    b[0] = 1, b[1] = 1;
    assert_int_equal(fl_solve_real(&c, 2, s0, 1, b, "MHH of x.flm"), FL_EXIT_NUMERIC);
    assert_non_null(strstr(c.errmsg, "MHH of x.flm: "));
    assert_non_null(strstr(c.errmsg, "singular"));
    fl_ctx_done(&c);
    c = quiet();
    double s1[4] = {1, 1, 1, 1 + 1e-16 * 4};   /* 1 + 4e-16 rounds to a neighbour of 1: condition ~ 1e16 */
    b[0] = 1, b[1] = 1;
    assert_int_equal(fl_solve_real(&c, 2, s1, 1, b, "KHH"), FL_EXIT_NUMERIC);
    assert_non_null(strstr(c.errmsg, "KHH: "));
    fl_ctx_done(&c);
    c = quiet();
    double s2[4] = {1, 1, 1, 1 + 1e-11};
    b[0] = 2, b[1] = 2 + 1e-11;    /* solution (1, 1) */
    assert_int_equal(fl_solve_real(&c, 2, s2, 1, b, "KHH"), FL_EXIT_OK);
    assert_int_equal(c.nwarn, 1);
    assert_non_null(strstr(c.warnmsg, "KHH: ill-conditioned matrix (condition estimate"));
    assert_true(fabs(b[0] - 1) < 1e-4 && fabs(b[1] - 1) < 1e-4);
    fl_ctx_done(&c);
}

/* fl_frf_at on a system with no mass, damping or stiffness: the message names the equations file, the Mach
 * number and the frequency. */
static void test_frf_message_names_file_and_condition(void **state)
{
    (void)state;
    fl_eqs e;
    memset(&e, 0, sizeof e);
    double zero = 0.0;
    double complex c3 = 1.0;
    e.path = "sdof.flm";
    e.n = 1;
    e.m = 1;
    e.m1 = e.m2 = e.m3 = &zero;
    e.mach = 0.3;
    e.vel = 100;
    e.refc = 2;
    e.aero.nr = e.aero.nc = 1;   /* an empty table: A = 0 */
    fl_ctx c = quiet();
    const double k0 = 0.0;
    const double complex *cp = &c3;
    assert_int_equal(fl_ktab_build(&c, &e.gust, 1, 0, 1, 1, &k0, NULL, NULL, &cp, false, true, 100.0, FL_INTERP_LINEAR,
                                   "C3"), FL_EXIT_OK);
    double complex h;
    int rc = fl_frf_at(&c, &e, 2 * M_PI, NULL, &h, NULL, NULL);
    if (rc != FL_EXIT_NUMERIC)
        fail_msg("exit %d, h = %g%+gi, '%s'", rc, creal(h), cimag(h), c.errmsg ? c.errmsg : "(no message)");
    assert_non_null(strstr(c.errmsg, "equations of sdof.flm at MACH = 0.3, f = 1 Hz (k = 0.0628319): "));
    fl_ktab_free(&e.gust);
    fl_ctx_done(&c);
}

/* fl_frf over a grid on which the undamped two-coordinate system is singular at two frequencies (0.2 Hz,
 * index 2, and 0.4 Hz, index 6, in the first two chunks of the schedule): whatever the number of threads, the error names the lower one, as a serial
 * loop would (the frequencies are solved in parallel with a dynamic schedule). */
static void test_frf_failure_is_the_lowest_frequency(void **state)
{
    (void)state;
    enum { NW = 64 };
    double om[NW];
    for (size_t j = 0; j < NW; j++)
        om[j] = 2 * M_PI * (0.1 + 0.05 * (double)j);
    /* column-major 2 x 2: K = diag(om2^2, om6^2), M = I, no damping: Z(om_j) has an exact zero pivot */
    double m1[4] = {om[2] * om[2], 0, 0, om[6] * om[6]}, m2[4] = {0}, m3[4] = {1, 0, 0, 1};
    double complex c3[2] = {1, 1};
    fl_eqs e;
    memset(&e, 0, sizeof e);
    e.path = "two.flm";
    e.n = 2;
    e.m = 1;
    e.m1 = m1;
    e.m2 = m2;
    e.m3 = m3;
    e.mach = 0.5;
    e.vel = 100;
    e.refc = 2;
    e.aero.nr = e.aero.nc = 2;
    fl_ctx c = quiet();
    const double k0 = 0.0;
    const double complex *cp = c3;
    assert_int_equal(fl_ktab_build(&c, &e.gust, 2, 0, 1, 1, &k0, NULL, NULL, &cp, false, true, 100.0, FL_INTERP_LINEAR,
                                   "C3"), FL_EXIT_OK);
    double complex *h = calloc(2 * NW, sizeof *h);
    assert_non_null(h);
    const int threads[] = {1, 2, 3, 4, 8};
    for (size_t t = 0; t < sizeof threads / sizeof *threads; t++)
        for (int rep = 0; rep < 40; rep++) {
            omp_set_num_threads(threads[t]);
            fl_ctx tc = quiet();
            assert_int_equal(fl_frf(&tc, &e, NW, om, h, NULL, NULL), FL_EXIT_NUMERIC);
            if (!strstr(tc.errmsg, "equations of two.flm at MACH = 0.5, f = 0.2 Hz"))
                fail_msg("%d threads: '%s'", threads[t], tc.errmsg);
            fl_ctx_done(&tc);
        }
    free(h);
    fl_ktab_free(&e.gust);
    fl_ctx_done(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eigensolvers_refuse_nan_and_inf),
        cmocka_unit_test(test_eigensolver_finite_unchanged),
        cmocka_unit_test(test_lstsq_ill_conditioned),
        cmocka_unit_test(test_lu_singular_and_ill_conditioned),
        cmocka_unit_test(test_frf_message_names_file_and_condition),
        cmocka_unit_test(test_frf_failure_is_the_lowest_frequency),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
