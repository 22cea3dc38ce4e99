/*
 * test_matrix.c - the in-memory matrix (fl_matrix.h): creation, element access, labels, attributes,
 * copies, dense/sparse conversion, finite checks and sparse structure checks.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fl_matrix.h"

static fl_ctx quiet_ctx(void)
{
    fl_ctx c;
    fl_ctx_init(&c, "test");
    c.log = NULL;
    return c;
}

/* 3 x 4 real sparse: column 0 rows {0, 2}, column 1 empty, column 2 row {1}, column 3 rows {0, 1, 2}. */
static fl_matrix *sample_sparse(fl_ctx *ctx, fl_field field)
{
    fl_matrix *s = fl_matrix_new_sparse(ctx, "SKJ", field, 3, 4, 6);
    assert_non_null(s);
    int64_t cp[] = {0, 2, 2, 3, 6}, ri[] = {0, 2, 1, 0, 1, 2};
    memcpy(s->colptr, cp, sizeof cp);
    memcpy(s->rowidx, ri, sizeof ri);
    for (size_t k = 0; k < 6; k++) {
        if (field == FL_REAL)
            s->re[k] = (double)(k + 1);
        else
            s->cx[k] = (double)(k + 1) - (double)k * I;
    }
    return s;
}

static void test_dense_basics(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    fl_matrix *m = fl_matrix_new_dense(&ctx, "MHH", FL_REAL, 3, 2);
    assert_non_null(m);
    assert_string_equal(m->name, "MHH");
    assert_int_equal(m->nrows, 3);
    assert_int_equal(m->ncols, 2);
    assert_null(m->cx);
    for (size_t k = 0; k < 6; k++)
        assert_true(m->re[k] == 0.0);
    fl_matrix_set(m, 2, 1, 5.0 + 7.0 * I);  /* imaginary part ignored for a real matrix */
    assert_true(m->re[2 + 1 * 3] == 5.0);  /* column major */
    assert_true(fl_matrix_get(m, 2, 1) == 5.0);
    assert_true(fl_matrix_get(m, 5, 5) == 0.0);
    assert_int_equal(fl_matrix_bytes(m), 6 * sizeof(double));

    fl_matrix *c = fl_matrix_new_dense(&ctx, "QHH", FL_COMPLEX, 2, 2);
    fl_matrix_set(c, 1, 0, 1.0 - 2.0 * I);
    assert_true(fl_matrix_get(c, 1, 0) == 1.0 - 2.0 * I);
    assert_true(c->cx[1] == 1.0 - 2.0 * I);
    assert_int_equal(fl_matrix_bytes(c), 4 * sizeof(double complex));

    assert_int_equal(fl_matrix_rename(&ctx, c, "QKK"), 0);
    assert_string_equal(c->name, "QKK");
    assert_int_equal(fl_matrix_rename(&ctx, c, ""), FL_EXIT_INTERNAL);
    assert_string_equal(c->name, "QKK");

    /* empty and impossible sizes */
    fl_matrix *e = fl_matrix_new_dense(&ctx, "E", FL_REAL, 0, 0);
    assert_non_null(e);
    assert_int_equal(fl_matrix_check_finite(&ctx, e), 0);
    fl_ctx c2 = quiet_ctx();
    assert_null(fl_matrix_new_dense(&c2, "BIG", FL_REAL, SIZE_MAX / 2, 4));
    assert_int_equal(c2.status, FL_EXIT_NOMEM);
    fl_ctx_done(&c2);
    assert_null(fl_matrix_new_dense(&ctx, NULL, FL_REAL, 1, 1));
    assert_null(fl_matrix_new_dense(&ctx, "", FL_REAL, 1, 1));
    fl_matrix_free(e);
    fl_matrix_free(m);
    fl_matrix_free(c);
    fl_matrix_free(NULL);
    fl_ctx_done(&ctx);
}

static void test_sparse_access(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    fl_matrix *s = sample_sparse(&ctx, FL_REAL);
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), 0);
    double want[3][4] = {{1, 0, 0, 4}, {0, 0, 3, 5}, {2, 0, 0, 6}};
    for (size_t i = 0; i < 3; i++)
        for (size_t j = 0; j < 4; j++)
            assert_true(fl_matrix_get(s, i, j) == want[i][j]);
    assert_int_equal(fl_matrix_bytes(s), 6 * 8 + (5 + 6) * 8);
    /* fl_matrix_set does not touch a sparse matrix */
    fl_matrix_set(s, 1, 1, 9.0);
    assert_true(fl_matrix_get(s, 1, 1) == 0.0);
    /* new sparse: empty structure */
    fl_matrix *z = fl_matrix_new_sparse(&ctx, "Z", FL_COMPLEX, 5, 3, 0);
    assert_non_null(z);
    assert_int_equal(fl_matrix_check_sparse(&ctx, z), 0);
    assert_true(fl_matrix_get(z, 4, 2) == 0.0);
    fl_matrix_free(z);
    fl_matrix_free(s);
    fl_ctx_done(&ctx);
}

static void test_check_sparse(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    fl_matrix *s = sample_sparse(&ctx, FL_REAL);
    s->colptr[0] = 1;
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), FL_EXIT_INPUT);
    assert_string_equal(ctx.errmsg, "matrix SKJ: colptr[0] = 1, must be 0");
    s->colptr[0] = 0;
    s->colptr[2] = 1;
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), FL_EXIT_INPUT);
    assert_string_equal(ctx.errmsg, "matrix SKJ: column 2: colptr 2..1 not monotone or beyond nnz = 6");
    s->colptr[2] = 2;
    s->rowidx[1] = 3;
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), FL_EXIT_INPUT);
    assert_string_equal(ctx.errmsg, "matrix SKJ: column 1: row index 3 out of range 0..2");
    s->rowidx[1] = 2;
    s->rowidx[4] = 0;
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), FL_EXIT_INPUT);
    assert_string_equal(ctx.errmsg, "matrix SKJ: column 4: row indices not strictly increasing (0 after 0)");
    s->rowidx[4] = 1;
    s->colptr[4] = 5;
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), FL_EXIT_INPUT);
    assert_string_equal(ctx.errmsg, "matrix SKJ: colptr[4] = 5 differs from nnz = 6");
    s->colptr[4] = 7;
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), FL_EXIT_INPUT);
    s->colptr[4] = 6;
    assert_int_equal(fl_matrix_check_sparse(&ctx, s), 0);
    /* a dense matrix passes trivially */
    fl_matrix *d = fl_matrix_new_dense(&ctx, "D", FL_REAL, 2, 2);
    assert_int_equal(fl_matrix_check_sparse(&ctx, d), 0);
    fl_matrix_free(d);
    fl_matrix_free(s);
    fl_ctx_done(&ctx);
}

static void test_labels(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    fl_matrix *m = fl_matrix_new_dense(&ctx, "PHIG", FL_REAL, 3, 2);
    assert_null(m->row_labels);
    assert_int_equal(fl_matrix_set_row_label(&ctx, m, 1, "grid %d T%d", 1001, 3), 0);
    assert_non_null(m->row_labels);
    assert_null(m->row_labels[0]);
    assert_string_equal(m->row_labels[1], "grid 1001 T3");
    assert_int_equal(fl_matrix_set_row_label(&ctx, m, 1, "grid %d T%d", 1001, 4), 0);  /* replaces */
    assert_string_equal(m->row_labels[1], "grid 1001 T4");
    assert_int_equal(fl_matrix_set_row_label(&ctx, m, 3, "x"), FL_EXIT_INTERNAL);
    assert_int_equal(fl_matrix_set_col_label(&ctx, m, 0, "mode %d", 1), 0);
    assert_int_equal(fl_matrix_set_col_label(&ctx, m, 1, "mode %d", 2), 0);
    assert_int_equal(fl_matrix_set_col_label(&ctx, m, 2, "mode 3"), FL_EXIT_INTERNAL);
    /* a long label is never truncated */
    char big[600];
    memset(big, 'L', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    assert_int_equal(fl_matrix_set_row_label(&ctx, m, 2, "%s", big), 0);
    assert_string_equal(m->row_labels[2], big);

    assert_int_equal(fl_matrix_find_row(m, "grid 1001 T4"), 1);
    assert_int_equal(fl_matrix_find_row(m, "grid 1001 T3"), -1);
    assert_int_equal(fl_matrix_find_col(m, "mode 2"), 1);
    assert_int_equal(fl_matrix_find_col(m, NULL), -1);

    fl_matrix *n = fl_matrix_new_dense(&ctx, "KHH", FL_REAL, 2, 3);
    assert_int_equal(fl_matrix_find_row(n, "mode 1"), -1);
    assert_int_equal(fl_matrix_copy_row_labels(&ctx, n, m), FL_EXIT_INTERNAL);  /* 2 vs 3 rows */
    assert_int_equal(fl_matrix_copy_col_labels(&ctx, n, m), FL_EXIT_INTERNAL);
    fl_matrix *p = fl_matrix_new_dense(&ctx, "P", FL_COMPLEX, 3, 2);
    assert_int_equal(fl_matrix_copy_row_labels(&ctx, p, m), 0);
    assert_int_equal(fl_matrix_copy_col_labels(&ctx, p, m), 0);
    assert_string_equal(p->col_labels[1], "mode 2");
    assert_null(p->row_labels[0]);
    assert_ptr_not_equal(p->row_labels[1], m->row_labels[1]);   /* deep copy */
    /* copying from an unlabelled matrix removes labels */
    fl_matrix *q = fl_matrix_new_dense(&ctx, "Q", FL_REAL, 3, 2);
    assert_int_equal(fl_matrix_copy_row_labels(&ctx, p, q), 0);
    assert_null(p->row_labels);
    fl_matrix_free(q);
    fl_matrix_free(p);
    fl_matrix_free(n);
    fl_matrix_free(m);
    fl_ctx_done(&ctx);
}

static void test_attributes(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    fl_matrix *m = fl_matrix_new_dense(&ctx, "QHH", FL_COMPLEX, 1, 1);
    assert_int_equal(fl_matrix_set_real(&ctx, m, "MACH", 0.62), 0);
    assert_int_equal(fl_matrix_set_int(&ctx, m, "SYMXZ", 1), 0);
    assert_int_equal(fl_matrix_set_str(&ctx, m, "UNITS", "SI"), 0);
    assert_int_equal(m->nattrs, 3);
    double r;
    int64_t i;
    assert_true(fl_matrix_get_real(m, "MACH", &r) && r == 0.62);
    assert_true(fl_matrix_get_real(m, "SYMXZ", &r) && r == 1.0);  /* INT converts */
    assert_false(fl_matrix_get_int(m, "MACH", &i));                /* REAL does not */
    assert_true(fl_matrix_get_int(m, "SYMXZ", &i) && i == 1);
    assert_false(fl_matrix_get_real(m, "UNITS", &r));
    assert_string_equal(fl_matrix_get_str(m, "UNITS"), "SI");
    assert_null(fl_matrix_get_str(m, "MACH"));
    assert_null(fl_matrix_attr(m, "RHO"));
    assert_false(fl_matrix_get_real(m, "RHO", &r));
    /* replacing keeps one attribute per key, also across types */
    assert_int_equal(fl_matrix_set_real(&ctx, m, "MACH", 0.8), 0);
    assert_int_equal(fl_matrix_set_str(&ctx, m, "SYMXZ", "anti"), 0);
    assert_int_equal(fl_matrix_set_int(&ctx, m, "UNITS", 7), 0);
    assert_int_equal(m->nattrs, 3);
    assert_true(fl_matrix_get_real(m, "MACH", &r) && r == 0.8);
    assert_string_equal(fl_matrix_get_str(m, "SYMXZ"), "anti");
    assert_true(fl_matrix_get_int(m, "UNITS", &i) && i == 7);
    assert_int_equal(fl_matrix_attr(m, "UNITS")->type, FL_ATTR_INT);
    /* refused: keys that would break "KEY=VALUE,..." selections, non-finite reals */
    assert_int_equal(fl_matrix_set_int(&ctx, m, "A=B", 1), FL_EXIT_INPUT);
    assert_int_equal(fl_matrix_set_int(&ctx, m, "A,B", 1), FL_EXIT_INPUT);
    assert_int_equal(fl_matrix_set_int(&ctx, m, "A B", 1), FL_EXIT_INPUT);
    assert_int_equal(fl_matrix_set_int(&ctx, m, "", 1), FL_EXIT_INPUT);
    assert_int_equal(fl_matrix_set_real(&ctx, m, "Q", NAN), FL_EXIT_NUMERIC);
    assert_int_equal(fl_matrix_set_real(&ctx, m, "Q", INFINITY), FL_EXIT_NUMERIC);
    assert_string_equal(ctx.errmsg, "matrix QHH: attribute Q is not finite");
    assert_int_equal(m->nattrs, 3);
    /* copy_attrs replaces same keys and adds the others */
    fl_matrix *n = fl_matrix_new_dense(&ctx, "QHJ", FL_COMPLEX, 1, 1);
    assert_int_equal(fl_matrix_set_real(&ctx, n, "MACH", 0.1), 0);
    assert_int_equal(fl_matrix_set_real(&ctx, n, "KFREQ", 0.5), 0);
    assert_int_equal(fl_matrix_copy_attrs(&ctx, n, m), 0);
    assert_int_equal(n->nattrs, 4);
    assert_true(fl_matrix_get_real(n, "MACH", &r) && r == 0.8);
    assert_true(fl_matrix_get_real(n, "KFREQ", &r) && r == 0.5);
    assert_string_equal(fl_matrix_get_str(n, "SYMXZ"), "anti");
    assert_int_equal(fl_matrix_copy_attrs(&ctx, n, n), 0);
    assert_int_equal(n->nattrs, 4);
    fl_matrix_free(n);
    fl_matrix_free(m);
    fl_ctx_done(&ctx);
}

static void test_copy(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    fl_matrix *s = sample_sparse(&ctx, FL_COMPLEX);
    assert_int_equal(fl_matrix_set_col_label(&ctx, s, 3, "WR1 MX"), 0);
    assert_int_equal(fl_matrix_set_real(&ctx, s, "KFREQ", 0.25), 0);
    fl_matrix *c = fl_matrix_copy(&ctx, s, "SKJ2");
    assert_non_null(c);
    assert_string_equal(c->name, "SKJ2");
    assert_int_equal(c->storage, FL_SPARSE);
    assert_int_equal(c->nnz, 6);
    assert_memory_equal(c->colptr, s->colptr, 5 * sizeof(int64_t));
    assert_memory_equal(c->cx, s->cx, 6 * sizeof(double complex));
    assert_ptr_not_equal(c->cx, s->cx);
    assert_string_equal(c->col_labels[3], "WR1 MX");
    assert_null(c->row_labels);
    double r;
    assert_true(fl_matrix_get_real(c, "KFREQ", &r) && r == 0.25);
    /* the copy is independent */
    c->cx[0] = 99.0;
    assert_true(s->cx[0] == 1.0);
    fl_matrix *d = fl_matrix_copy(&ctx, s, NULL);
    assert_string_equal(d->name, "SKJ");
    fl_matrix_free(d);
    fl_matrix_free(c);
    fl_matrix_free(s);
    fl_ctx_done(&ctx);
}

static void test_conversions(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    for (int f = 0; f < 2; f++) {
        fl_matrix *s = sample_sparse(&ctx, (fl_field)f);
        assert_int_equal(fl_matrix_set_row_label(&ctx, s, 2, "box 3"), 0);
        assert_int_equal(fl_matrix_set_int(&ctx, s, "N", 4), 0);
        fl_matrix *d = fl_matrix_to_dense(&ctx, s);
        assert_non_null(d);
        assert_int_equal(d->storage, FL_DENSE);
        for (size_t i = 0; i < 3; i++)
            for (size_t j = 0; j < 4; j++)
                assert_true(fl_matrix_get(d, i, j) == fl_matrix_get(s, i, j));
        assert_string_equal(d->row_labels[2], "box 3");
        assert_non_null(fl_matrix_attr(d, "N"));
        /* and back: identical structure (the sample stores no zeros) */
        fl_matrix *t = fl_matrix_to_sparse(&ctx, d);
        assert_non_null(t);
        assert_int_equal(fl_matrix_check_sparse(&ctx, t), 0);
        assert_int_equal(t->nnz, 6);
        assert_memory_equal(t->colptr, s->colptr, 5 * sizeof(int64_t));
        assert_memory_equal(t->rowidx, s->rowidx, 6 * sizeof(int64_t));
        if (f == FL_REAL)
            assert_memory_equal(t->re, s->re, 6 * sizeof(double));
        else
            assert_memory_equal(t->cx, s->cx, 6 * sizeof(double complex));
        assert_string_equal(t->row_labels[2], "box 3");
        /* dense -> dense is a copy */
        fl_matrix *e = fl_matrix_to_dense(&ctx, d);
        assert_memory_equal(f == FL_REAL ? (void *)e->re : (void *)e->cx, f == FL_REAL ? (void *)d->re : (void *)d->cx,
                            12 * (f == FL_REAL ? sizeof(double) : sizeof(double complex)));
        fl_matrix_free(e);
        fl_matrix_free(t);
        fl_matrix_free(d);
        fl_matrix_free(s);
    }
    /* complex entries with only an imaginary part are not zeros */
    fl_matrix *d = fl_matrix_new_dense(&ctx, "C", FL_COMPLEX, 2, 1);
    d->cx[1] = 1e-300 * I;
    fl_matrix *s = fl_matrix_to_sparse(&ctx, d);
    assert_int_equal(s->nnz, 1);
    assert_int_equal(s->rowidx[0], 1);
    fl_matrix_free(s);
    fl_matrix_free(d);
    fl_ctx_done(&ctx);
}

static void test_finite(void **state)
{
    (void)state;
    fl_ctx ctx = quiet_ctx();
    size_t i, j;
    fl_matrix *m = fl_matrix_new_dense(&ctx, "AJJ", FL_REAL, 4, 3);
    assert_false(fl_matrix_find_nonfinite(m, &i, &j));
    assert_int_equal(fl_matrix_check_finite(&ctx, m), 0);
    m->re[2 + 4 * 2] = -INFINITY;
    m->re[3 + 4 * 2] = NAN;
    assert_true(fl_matrix_find_nonfinite(m, &i, &j));
    assert_int_equal(i, 2);
    assert_int_equal(j, 2);
    assert_int_equal(fl_matrix_check_finite(&ctx, m), FL_EXIT_NUMERIC);
    assert_string_equal(ctx.errmsg, "matrix AJJ: element (3, 3) is -inf");
    fl_matrix_free(m);

    fl_matrix *s = sample_sparse(&ctx, FL_COMPLEX);
    assert_false(fl_matrix_find_nonfinite(s, &i, &j));
    s->cx[4] = CMPLX(1.0, NAN);     /* column 3, row 1 */
    assert_true(fl_matrix_find_nonfinite(s, &i, &j));
    assert_int_equal(i, 1);
    assert_int_equal(j, 3);
    assert_int_equal(fl_matrix_check_finite(&ctx, s), FL_EXIT_NUMERIC);
    assert_string_equal(ctx.errmsg, "matrix SKJ: element (2, 4) is (1, nan)");
    s->cx[4] = 1.0;
    s->cx[2] = INFINITY;           /* column 2 (column 1 empty), row 1 */
    assert_true(fl_matrix_find_nonfinite(s, &i, &j));
    assert_int_equal(i, 1);
    assert_int_equal(j, 2);
    s->cx[2] = 0.0;
    s->attrs = NULL;
    assert_int_equal(fl_matrix_set_real(&ctx, s, "Q", 1.0), 0);
    s->attrs[0].r = NAN;           /* set behind the setter's back */
    assert_int_equal(fl_matrix_check_finite(&ctx, s), FL_EXIT_NUMERIC);
    assert_string_equal(ctx.errmsg, "matrix SKJ: attribute Q is nan");
    fl_matrix_free(s);
    fl_ctx_done(&ctx);
}

/* fl_labels_differ: the first differing pair where both lists exist; NULL entries differ from labels. */
static void test_labels_differ(void **state)
{
    (void)state;
    char *a[] = {"mode 3", "mode 4", "mode 5"}, *b[] = {"mode 3", "mode 4", "mode 5"};
    char *c[] = {"mode 3", "mode 5", "mode 4"}, *d[] = {"mode 3", NULL, "mode 5"};
    assert_int_equal(fl_labels_differ(a, b, 3), -1);
    assert_int_equal(fl_labels_differ(a, c, 3), 1);
    assert_int_equal(fl_labels_differ(c, a, 2), 1);
    assert_int_equal(fl_labels_differ(a, d, 3), 1);
    assert_int_equal(fl_labels_differ(d, d, 3), -1);     /* unlabelled in both: nothing to compare */
    assert_int_equal(fl_labels_differ(a, NULL, 3), -1);  /* one matrix unlabelled: nothing to compare */
    assert_int_equal(fl_labels_differ(a, c, 1), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dense_basics), cmocka_unit_test(test_sparse_access), cmocka_unit_test(test_check_sparse),
        cmocka_unit_test(test_labels),       cmocka_unit_test(test_attributes),    cmocka_unit_test(test_copy),
        cmocka_unit_test(test_conversions),  cmocka_unit_test(test_finite),      cmocka_unit_test(test_labels_differ),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
