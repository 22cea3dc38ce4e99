/*
 * test_eqmod_ops.c - eqmod's script operations (eqmod/ops.c) on equations held in memory, for what the shell
 * tests cannot reach with files flmat writes: a sparse KHH (docs/equations-file.md 4: "sparse storage is
 * accepted by readers"). Found by tests/fuzz/fuzz_eqmod.c (finding E4): AXES BODY made KHH dense (freeing the
 * sparse one) and then read the old KHH's row count to find COORDS, a use after free (caught by the
 * AddressSanitizer pass of make test). Checked: AXES BODY on a free two-coordinate airplane with KHH stored
 * sparse succeeds, relabels plunge as w-body, gives COORDS the type code 6 and moves BHH(pitch row, plunge) =
 * MHH-column terms exactly as docs/eqmod.md 4a says: BHH(w-body) = MHH(plunge) column, KHH(pitch) += V BHH(t).
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "../../eqmod/eqmod.h"

static const char *const LAB[2] = {"plunge", "pitch"};

/* a 2 x 2 real matrix with the flight condition and the coordinate labels (KFREQ when k >= 0) */
static fl_matrix *mat(fl_ctx *c, const char *name, const double v[4], double k)
{
    fl_matrix *m = fl_matrix_new_dense(c, name, FL_REAL, 2, 2);
    assert_non_null(m);
    for (size_t e = 0; e < 4; e++)
        m->re[e] = v[e];
    assert_int_equal(fl_matrix_set_real(c, m, "VEL", 50.0) || fl_matrix_set_real(c, m, "REFC", 1.0) ||
                     fl_matrix_set_real(c, m, "Q", 1250.0) || fl_matrix_set_real(c, m, "RHO", 1.0) ||
                     fl_matrix_set_real(c, m, "MACH", 0.2) || (k >= 0 && fl_matrix_set_real(c, m, "KFREQ", k)), 0);
    for (size_t i = 0; i < 2; i++)
        assert_int_equal(fl_matrix_set_row_label(c, m, i, "%s", LAB[i]) || fl_matrix_set_col_label(c, m, i, "%s", LAB[i]), 0);
    return m;
}

static void test_axes_sparse_khh(void **state)
{
    (void)state;
    fl_ctx c;
    fl_ctx_init(&c, "test");
    c.log = NULL;
    fl_matfile *f = fl_matfile_new(&c, "eom", "eom", "0.1.0", 0, NULL);
    assert_non_null(f);
    static const double K[4] = {0, 0, 0, 80}, B[4] = {0.4, 0, 0, 0.2}, M[4] = {2, 0.1, 0.1, 1.5};
    static const double M4[4] = {0.3, -0.1, 29, -7.5}, M5[4] = {0.19, 0.05, 0.11, 0.28};
    fl_matrix *kd = mat(&c, "KHH", K, -1), *ks = fl_matrix_to_sparse(&c, kd);
    assert_non_null(ks);
    fl_matrix_free(kd);
    assert_int_equal(fl_matfile_add(&c, f, ks), 0);
    assert_int_equal(fl_matfile_add(&c, f, mat(&c, "BHH", B, -1)), 0);
    assert_int_equal(fl_matfile_add(&c, f, mat(&c, "MHH", M, -1)), 0);
    assert_int_equal(fl_matfile_add(&c, f, mat(&c, "M4", M4, 0.1)), 0);
    assert_int_equal(fl_matfile_add(&c, f, mat(&c, "M5", M5, 0.1)), 0);
    fl_matrix *co = fl_matrix_new_dense(&c, "COORDS", FL_REAL, 2, 2);
    assert_non_null(co);
    co->re[0] = co->re[1] = 1.0;
    assert_int_equal(fl_matrix_set_row_label(&c, co, 0, "plunge") || fl_matrix_set_row_label(&c, co, 1, "pitch"), 0);
    assert_int_equal(fl_matfile_add(&c, f, co), 0);
    fl_matfile *prov = fl_matfile_new(&c, "eom", "eqmod", "0.1.0", 0, NULL);
    eqmod_job j = {.eq = f, .eq_path = "eqs.flm", .script_path = "s.txt", .prov_eq = prov};
    int r = eqmod_run_script(&c, &j, "AXES BODY\n");
    assert_int_equal(r, FL_EXIT_OK);
    const fl_matrix *k = fl_matfile_find(f, "KHH", NULL), *b = fl_matfile_find(f, "BHH", NULL),
                    *cc = fl_matfile_find(f, "COORDS", NULL);
    assert_int_equal(k->storage, FL_DENSE);
    assert_string_equal(k->col_labels[0], "w-body");
    assert_string_equal(k->row_labels[0], "w-body");
    assert_true(creal(fl_matrix_get(cc, 0, 0)) == 6.0 && creal(fl_matrix_get(cc, 1, 0)) == 1.0);
    /* M1(u) = M2(t), M2(u) = M3(t): plunge had B(.,plunge) = (0.4, 0), M(.,plunge) = (2, 0.1); pitch = rr, c = 1:
     * M1(pitch) += V M2(t), M2(pitch) += V M3(t) */
    for (size_t i = 0; i < 2; i++) {
        assert_true(creal(fl_matrix_get(k, i, 0)) == B[i]);
        assert_true(creal(fl_matrix_get(b, i, 0)) == M[i]);
        assert_true(creal(fl_matrix_get(k, i, 1)) == K[2 + i] + 50.0 * B[i]);
        assert_true(creal(fl_matrix_get(b, i, 1)) == B[2 + i] + 50.0 * M[i]);
    }
    eqmod_job_free_inputs(&j);
    fl_matfile_free(f);
    fl_matfile_free(prov);
    fl_ctx_done(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axes_sparse_khh),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
