/*
 * fl_matrix.c - the in-memory matrix (see fl_matrix.h): creation, copies, labels, typed attributes,
 * element access, finite and sparse-structure checks, dense/sparse conversion.
 */
#define _GNU_SOURCE
#include "fl_matrix.h"
#include "fl_alloc.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* A matrix with its name and shape and no arrays. */
static fl_matrix *matrix_shell(fl_ctx *ctx, const char *name, fl_field field, fl_storage storage, size_t nrows,
                               size_t ncols)
{
    if (!name || !*name) {
        fl_fail(ctx, FL_EXIT_INTERNAL, "a matrix needs a non-empty name");
        return NULL;
    }
    if (field != FL_REAL && field != FL_COMPLEX) {
        fl_fail(ctx, FL_EXIT_INTERNAL, "matrix %s: invalid field %d", name, (int)field);
        return NULL;
    }
    /* rows and columns must also fit the file's i64 indices */
    if (nrows > (size_t)INT64_MAX || ncols > (size_t)INT64_MAX - 1) {
        fl_fail(ctx, FL_EXIT_NOMEM, "matrix %s: size %zu x %zu too large", name, nrows, ncols);
        return NULL;
    }
    fl_matrix *m = fl_calloc(ctx, 1, sizeof *m);
    if (!m)
        return NULL;
    m->name = fl_strdup(ctx, name);
    if (!m->name) {
        free(m);
        return NULL;
    }
    m->field = field;
    m->storage = storage;
    m->nrows = nrows;
    m->ncols = ncols;
    return m;
}

/* Allocate the value array (re or cx) for n values. */
static int alloc_values(fl_ctx *ctx, fl_matrix *m, size_t n)
{
    if (m->field == FL_REAL)
        m->re = fl_calloc(ctx, n, sizeof *m->re);
    else
        m->cx = fl_calloc(ctx, n, sizeof *m->cx);
    return (m->re || m->cx) ? FL_EXIT_OK : FL_EXIT_NOMEM;
}

fl_matrix *fl_matrix_new_dense(fl_ctx *ctx, const char *name, fl_field field, size_t nrows, size_t ncols)
{
    size_t n;
    if (!fl_mul_ok(nrows, ncols, &n)) {
        fl_fail(ctx, FL_EXIT_NOMEM, "matrix %s: size %zu x %zu overflows", name ? name : "?", nrows, ncols);
        return NULL;
    }
    fl_matrix *m = matrix_shell(ctx, name, field, FL_DENSE, nrows, ncols);
    if (!m)
        return NULL;
    if (alloc_values(ctx, m, n)) {
        fl_matrix_free(m);
        return NULL;
    }
    return m;
}

fl_matrix *fl_matrix_new_sparse(fl_ctx *ctx, const char *name, fl_field field, size_t nrows, size_t ncols,
                                size_t nnz)
{
    fl_matrix *m = matrix_shell(ctx, name, field, FL_SPARSE, nrows, ncols);
    if (!m)
        return NULL;
    m->nnz = nnz;
    m->colptr = fl_calloc(ctx, ncols + 1, sizeof *m->colptr);
    m->rowidx = m->colptr ? fl_calloc(ctx, nnz, sizeof *m->rowidx) : NULL;
    if (!m->rowidx || alloc_values(ctx, m, nnz)) {
        fl_matrix_free(m);
        return NULL;
    }
    return m;
}

static void free_labels(char **l, size_t n)
{
    if (!l)
        return;
    for (size_t i = 0; i < n; i++)
        free(l[i]);
    free(l);
}

static void free_attrs(fl_attr *a, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        free(a[i].key);
        free(a[i].s);
    }
    free(a);
}

void fl_matrix_free(fl_matrix *m)
{
    if (!m)
        return;
    free(m->name);
    free(m->re);
    free(m->cx);
    free(m->colptr);
    free(m->rowidx);
    free_labels(m->row_labels, m->nrows);
    free_labels(m->col_labels, m->ncols);
    free_attrs(m->attrs, m->nattrs);
    free(m);
}

/* Number of stored values: m*n dense, nnz sparse. */
static size_t nvalues(const fl_matrix *m)
{
    return m->storage == FL_DENSE ? m->nrows * m->ncols : m->nnz;
}

static char **copy_labels(fl_ctx *ctx, char *const *src, size_t n, int *err)
{
    *err = FL_EXIT_OK;
    if (!src)
        return NULL;
    char **l = fl_calloc(ctx, n, sizeof *l);
    if (!l) {
        *err = FL_EXIT_NOMEM;
        return NULL;
    }
    for (size_t i = 0; i < n; i++)
        if (src[i] && !(l[i] = fl_strdup(ctx, src[i]))) {
            free_labels(l, n);
            *err = FL_EXIT_NOMEM;
            return NULL;
        }
    return l;
}

fl_matrix *fl_matrix_copy(fl_ctx *ctx, const fl_matrix *m, const char *name)
{
    fl_matrix *c = matrix_shell(ctx, name ? name : m->name, m->field, m->storage, m->nrows, m->ncols);
    if (!c)
        return NULL;
    size_t nv = nvalues(m);
    c->nnz = m->nnz;
    if (alloc_values(ctx, c, nv))
        goto fail;
    if (m->field == FL_REAL)
        memcpy(c->re, m->re, nv * sizeof *c->re);
    else
        memcpy(c->cx, m->cx, nv * sizeof *c->cx);
    if (m->storage == FL_SPARSE) {
        c->colptr = fl_malloc(ctx, m->ncols + 1, sizeof *c->colptr);
        c->rowidx = c->colptr ? fl_malloc(ctx, m->nnz, sizeof *c->rowidx) : NULL;
        if (!c->rowidx)
            goto fail;
        memcpy(c->colptr, m->colptr, (m->ncols + 1) * sizeof *c->colptr);
        memcpy(c->rowidx, m->rowidx, m->nnz * sizeof *c->rowidx);
    }
    int err;
    c->row_labels = copy_labels(ctx, m->row_labels, m->nrows, &err);
    if (err)
        goto fail;
    c->col_labels = copy_labels(ctx, m->col_labels, m->ncols, &err);
    if (err)
        goto fail;
    if (fl_matrix_copy_attrs(ctx, c, m))
        goto fail;
    return c;
fail:
    fl_matrix_free(c);
    return NULL;
}

int fl_matrix_rename(fl_ctx *ctx, fl_matrix *m, const char *name)
{
    if (!name || !*name)
        return fl_fail(ctx, FL_EXIT_INTERNAL, "matrix %s: a matrix needs a non-empty name", m->name);
    char *s = fl_strdup(ctx, name);
    if (!s)
        return FL_EXIT_NOMEM;
    free(m->name);
    m->name = s;
    return FL_EXIT_OK;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Labels                                                                                                */

static int set_label(fl_ctx *ctx, fl_matrix *m, char ***labels, size_t n, size_t i, const char *what,
                     const char *fmt, va_list ap)
{
    if (i >= n)
        return fl_fail(ctx, FL_EXIT_INTERNAL, "matrix %s: %s label index %zu out of range (%zu)", m->name, what,
                       i, n);
    char *s = NULL;
    if (vasprintf(&s, fmt, ap) < 0)
        return fl_fail(ctx, FL_EXIT_NOMEM, "out of memory formatting a label");
    if (!*labels) {
        *labels = fl_calloc(ctx, n, sizeof **labels);
        if (!*labels) {
            free(s);
            return FL_EXIT_NOMEM;
        }
    }
    free((*labels)[i]);
    (*labels)[i] = s;
    return FL_EXIT_OK;
}

int fl_matrix_set_row_label(fl_ctx *ctx, fl_matrix *m, size_t i, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = set_label(ctx, m, &m->row_labels, m->nrows, i, "row", fmt, ap);
    va_end(ap);
    return r;
}

int fl_matrix_set_col_label(fl_ctx *ctx, fl_matrix *m, size_t j, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int r = set_label(ctx, m, &m->col_labels, m->ncols, j, "column", fmt, ap);
    va_end(ap);
    return r;
}

static int copy_label_set(fl_ctx *ctx, char ***dst, size_t ndst, char *const *src, size_t nsrc,
                          const char *dname, const char *sname, const char *what)
{
    if (ndst != nsrc)
        return fl_fail(ctx, FL_EXIT_INTERNAL, "cannot copy %s labels of %s (%zu) to %s (%zu)", what, sname, nsrc,
                       dname, ndst);
    int err;
    char **l = copy_labels(ctx, src, nsrc, &err);
    if (err)
        return err;
    free_labels(*dst, ndst);
    *dst = l;
    return FL_EXIT_OK;
}

int fl_matrix_copy_row_labels(fl_ctx *ctx, fl_matrix *dst, const fl_matrix *src)
{
    return copy_label_set(ctx, &dst->row_labels, dst->nrows, src->row_labels, src->nrows, dst->name, src->name,
                          "row");
}

int fl_matrix_copy_col_labels(fl_ctx *ctx, fl_matrix *dst, const fl_matrix *src)
{
    return copy_label_set(ctx, &dst->col_labels, dst->ncols, src->col_labels, src->ncols, dst->name, src->name,
                          "column");
}

static long find_label(char *const *l, size_t n, const char *label)
{
    if (!l || !label)
        return -1;
    for (size_t i = 0; i < n; i++)
        if (l[i] && strcmp(l[i], label) == 0)
            return (long)i;
    return -1;
}

long fl_matrix_find_row(const fl_matrix *m, const char *label) { return find_label(m->row_labels, m->nrows, label); }
long fl_matrix_find_col(const fl_matrix *m, const char *label) { return find_label(m->col_labels, m->ncols, label); }

long fl_labels_differ(char *const *a, char *const *b, size_t n)
{
    if (!a || !b)
        return -1;
    for (size_t i = 0; i < n; i++)
        if ((a[i] == NULL) != (b[i] == NULL) || (a[i] && strcmp(a[i], b[i]) != 0))
            return (long)i;
    return -1;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Attributes                                                                                            */

/* Keys must survive the selection syntax KEY=VALUE,KEY=VALUE (docs/format.md 4.2). */
static bool key_ok(const char *key)
{
    if (!key || !*key)
        return false;
    for (const unsigned char *p = (const unsigned char *)key; *p; p++)
        if (*p <= ' ' || *p >= 127 || *p == '=' || *p == ',')
            return false;
    return true;
}

const fl_attr *fl_matrix_attr(const fl_matrix *m, const char *key)
{
    for (size_t i = 0; i < m->nattrs; i++)
        if (strcmp(m->attrs[i].key, key) == 0)
            return &m->attrs[i];
    return NULL;
}

/* The attribute slot for key: the existing one (value cleared) or a new one at the end. */
static int attr_slot(fl_ctx *ctx, fl_matrix *m, const char *key, fl_attr **out)
{
    *out = NULL;
    if (!key_ok(key))
        return fl_fail(ctx, FL_EXIT_INPUT, "matrix %s: invalid attribute key '%s' (printable, no space, '=' or ',')",
                       m->name, key ? key : "(null)");
    for (size_t i = 0; i < m->nattrs; i++)
        if (strcmp(m->attrs[i].key, key) == 0) {
            free(m->attrs[i].s);
            m->attrs[i].s = NULL;
            *out = &m->attrs[i];
            return FL_EXIT_OK;
        }
    char *k = fl_strdup(ctx, key);
    if (!k)
        return FL_EXIT_NOMEM;
    fl_attr *a = fl_realloc(ctx, m->attrs, m->nattrs + 1, sizeof *a);
    if (!a) {
        free(k);
        return FL_EXIT_NOMEM;
    }
    m->attrs = a;
    a = &m->attrs[m->nattrs++];
    memset(a, 0, sizeof *a);
    a->key = k;
    *out = a;
    return FL_EXIT_OK;
}

int fl_matrix_set_int(fl_ctx *ctx, fl_matrix *m, const char *key, int64_t v)
{
    fl_attr *a;
    int r = attr_slot(ctx, m, key, &a);
    if (r)
        return r;
    a->type = FL_ATTR_INT;
    a->i = v;
    a->r = 0.0;
    return FL_EXIT_OK;
}

int fl_matrix_set_real(fl_ctx *ctx, fl_matrix *m, const char *key, double v)
{
    if (!isfinite(v))
        return fl_fail(ctx, FL_EXIT_NUMERIC, "matrix %s: attribute %s is not finite", m->name, key);
    fl_attr *a;
    int r = attr_slot(ctx, m, key, &a);
    if (r)
        return r;
    a->type = FL_ATTR_REAL;
    a->r = v;
    a->i = 0;
    return FL_EXIT_OK;
}

int fl_matrix_set_str(fl_ctx *ctx, fl_matrix *m, const char *key, const char *v)
{
    if (!v)
        return fl_fail(ctx, FL_EXIT_INTERNAL, "matrix %s: attribute %s: NULL string", m->name, key);
    char *s = fl_strdup(ctx, v);
    if (!s)
        return FL_EXIT_NOMEM;
    fl_attr *a;
    int r = attr_slot(ctx, m, key, &a);
    if (r) {
        free(s);
        return r;
    }
    a->type = FL_ATTR_STR;
    a->s = s;
    a->i = 0;
    a->r = 0.0;
    return FL_EXIT_OK;
}

bool fl_matrix_get_int(const fl_matrix *m, const char *key, int64_t *v)
{
    const fl_attr *a = fl_matrix_attr(m, key);
    if (!a || a->type != FL_ATTR_INT)
        return false;
    *v = a->i;
    return true;
}

bool fl_matrix_get_real(const fl_matrix *m, const char *key, double *v)
{
    const fl_attr *a = fl_matrix_attr(m, key);
    if (!a)
        return false;
    if (a->type == FL_ATTR_REAL)
        *v = a->r;
    else if (a->type == FL_ATTR_INT)
        *v = (double)a->i;
    else
        return false;
    return true;
}

const char *fl_matrix_get_str(const fl_matrix *m, const char *key)
{
    const fl_attr *a = fl_matrix_attr(m, key);
    return a && a->type == FL_ATTR_STR ? a->s : NULL;
}

int fl_matrix_copy_attrs(fl_ctx *ctx, fl_matrix *dst, const fl_matrix *src)
{
    if (dst == src)
        return FL_EXIT_OK;
    for (size_t i = 0; i < src->nattrs; i++) {
        const fl_attr *a = &src->attrs[i];
        int r = a->type == FL_ATTR_INT    ? fl_matrix_set_int(ctx, dst, a->key, a->i)
                : a->type == FL_ATTR_REAL ? fl_matrix_set_real(ctx, dst, a->key, a->r)
                                          : fl_matrix_set_str(ctx, dst, a->key, a->s ? a->s : "");
        if (r)
            return r;
    }
    return FL_EXIT_OK;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Elements                                                                                              */

/* Position k of (i, j) in a sparse matrix, or -1 when not stored. */
static long long sparse_pos(const fl_matrix *m, size_t i, size_t j)
{
    int64_t lo = m->colptr[j], hi = m->colptr[j + 1] - 1;
    while (lo <= hi) {
        int64_t mid = lo + (hi - lo) / 2;
        if (m->rowidx[mid] == (int64_t)i)
            return mid;
        if (m->rowidx[mid] < (int64_t)i)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

double complex fl_matrix_get(const fl_matrix *m, size_t i, size_t j)
{
    if (i >= m->nrows || j >= m->ncols)
        return 0.0;
    size_t k;
    if (m->storage == FL_DENSE) {
        k = i + j * m->nrows;
    } else {
        long long p = sparse_pos(m, i, j);
        if (p < 0)
            return 0.0;
        k = (size_t)p;
    }
    return m->field == FL_REAL ? (double complex)m->re[k] : m->cx[k];
}

void fl_matrix_set(fl_matrix *m, size_t i, size_t j, double complex v)
{
    if (m->storage != FL_DENSE || i >= m->nrows || j >= m->ncols)
        return;
    size_t k = i + j * m->nrows;
    if (m->field == FL_REAL)
        m->re[k] = creal(v);
    else
        m->cx[k] = v;
}

bool fl_matrix_find_nonfinite(const fl_matrix *m, size_t *i, size_t *j)
{
    size_t nv = nvalues(m);
    for (size_t k = 0; k < nv; k++) {
        bool ok = m->field == FL_REAL ? isfinite(m->re[k]) : isfinite(creal(m->cx[k])) && isfinite(cimag(m->cx[k]));
        if (ok)
            continue;
        if (m->storage == FL_DENSE) {
            *i = k % m->nrows;
            *j = k / m->nrows;
        } else {
            /* the column holding position k: colptr is monotone, so search it (structure assumed valid) */
            size_t lo = 0, hi = m->ncols;
            while (hi - lo > 1) {
                size_t mid = lo + (hi - lo) / 2;
                if ((size_t)m->colptr[mid] <= k)
                    lo = mid;
                else
                    hi = mid;
            }
            *i = (size_t)m->rowidx[k];
            *j = lo;
        }
        return true;
    }
    return false;
}

int fl_matrix_check_finite(fl_ctx *ctx, const fl_matrix *m)
{
    size_t i, j;
    if (fl_matrix_find_nonfinite(m, &i, &j)) {
        double complex v = fl_matrix_get(m, i, j);
        if (m->field == FL_REAL)
            return fl_fail(ctx, FL_EXIT_NUMERIC, "matrix %s: element (%zu, %zu) is %g", m->name, i + 1, j + 1,
                           creal(v));
        return fl_fail(ctx, FL_EXIT_NUMERIC, "matrix %s: element (%zu, %zu) is (%g, %g)", m->name, i + 1, j + 1,
                       creal(v), cimag(v));
    }
    for (size_t k = 0; k < m->nattrs; k++)
        if (m->attrs[k].type == FL_ATTR_REAL && !isfinite(m->attrs[k].r))
            return fl_fail(ctx, FL_EXIT_NUMERIC, "matrix %s: attribute %s is %g", m->name, m->attrs[k].key,
                           m->attrs[k].r);
    return FL_EXIT_OK;
}

int fl_matrix_check_sparse(fl_ctx *ctx, const fl_matrix *m)
{
    if (m->storage != FL_SPARSE)
        return FL_EXIT_OK;
    if (!m->colptr || (m->nnz && !m->rowidx))
        return fl_fail(ctx, FL_EXIT_INPUT, "matrix %s: sparse matrix without index arrays", m->name);
    if (m->colptr[0] != 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "matrix %s: colptr[0] = %lld, must be 0", m->name,
                       (long long)m->colptr[0]);
    for (size_t j = 0; j < m->ncols; j++) {
        int64_t a = m->colptr[j], b = m->colptr[j + 1];
        if (b < a || (uint64_t)b > (uint64_t)m->nnz)
            return fl_fail(ctx, FL_EXIT_INPUT,
                           "matrix %s: column %zu: colptr %lld..%lld not monotone or beyond nnz = %zu", m->name,
                           j + 1, (long long)a, (long long)b, m->nnz);
        for (int64_t k = a; k < b; k++) {
            int64_t r = m->rowidx[k];
            if (r < 0 || (uint64_t)r >= (uint64_t)m->nrows)
                return fl_fail(ctx, FL_EXIT_INPUT, "matrix %s: column %zu: row index %lld out of range 0..%zu",
                               m->name, j + 1, (long long)r, m->nrows - (m->nrows > 0));
            if (k > a && r <= m->rowidx[k - 1])
                return fl_fail(ctx, FL_EXIT_INPUT,
                               "matrix %s: column %zu: row indices not strictly increasing (%lld after %lld)",
                               m->name, j + 1, (long long)r, (long long)m->rowidx[k - 1]);
        }
    }
    if ((uint64_t)m->colptr[m->ncols] != (uint64_t)m->nnz)
        return fl_fail(ctx, FL_EXIT_INPUT, "matrix %s: colptr[%zu] = %lld differs from nnz = %zu", m->name, m->ncols,
                       (long long)m->colptr[m->ncols], m->nnz);
    return FL_EXIT_OK;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Conversions                                                                                           */

/* Copy name-independent decoration (labels, attributes) from m to c. */
static int copy_decoration(fl_ctx *ctx, fl_matrix *c, const fl_matrix *m)
{
    int r;
    if ((r = fl_matrix_copy_row_labels(ctx, c, m)) || (r = fl_matrix_copy_col_labels(ctx, c, m)) ||
        (r = fl_matrix_copy_attrs(ctx, c, m)))
        return r;
    return FL_EXIT_OK;
}

fl_matrix *fl_matrix_to_dense(fl_ctx *ctx, const fl_matrix *m)
{
    if (m->storage == FL_DENSE)
        return fl_matrix_copy(ctx, m, NULL);
    fl_matrix *d = fl_matrix_new_dense(ctx, m->name, m->field, m->nrows, m->ncols);
    if (!d)
        return NULL;
    for (size_t j = 0; j < m->ncols; j++)
        for (int64_t k = m->colptr[j]; k < m->colptr[j + 1]; k++) {
            size_t p = (size_t)m->rowidx[k] + j * m->nrows;
            if (m->field == FL_REAL)
                d->re[p] = m->re[k];
            else
                d->cx[p] = m->cx[k];
        }
    if (copy_decoration(ctx, d, m)) {
        fl_matrix_free(d);
        return NULL;
    }
    return d;
}

fl_matrix *fl_matrix_to_sparse(fl_ctx *ctx, const fl_matrix *m)
{
    if (m->storage == FL_SPARSE)
        return fl_matrix_copy(ctx, m, NULL);
    size_t nv = m->nrows * m->ncols, nnz = 0;
    for (size_t k = 0; k < nv; k++)
        nnz += m->field == FL_REAL ? m->re[k] != 0.0 : m->cx[k] != 0.0;
    fl_matrix *s = fl_matrix_new_sparse(ctx, m->name, m->field, m->nrows, m->ncols, nnz);
    if (!s)
        return NULL;
    size_t p = 0;
    for (size_t j = 0; j < m->ncols; j++) {
        for (size_t i = 0; i < m->nrows; i++) {
            size_t k = i + j * m->nrows;
            if (m->field == FL_REAL ? m->re[k] != 0.0 : m->cx[k] != 0.0) {
                s->rowidx[p] = (int64_t)i;
                if (m->field == FL_REAL)
                    s->re[p] = m->re[k];
                else
                    s->cx[p] = m->cx[k];
                p++;
            }
        }
        s->colptr[j + 1] = (int64_t)p;
    }
    if (copy_decoration(ctx, s, m)) {
        fl_matrix_free(s);
        return NULL;
    }
    return s;
}

size_t fl_matrix_bytes(const fl_matrix *m)
{
    size_t v = m->field == FL_REAL ? sizeof(double) : sizeof(double complex);
    size_t b = nvalues(m) * v;
    if (m->storage == FL_SPARSE)
        b += (m->ncols + 1 + m->nnz) * sizeof(int64_t);
    return b;
}

int fl_matrix_copy_real(fl_ctx *ctx, const fl_matrix *m, double **out)
{
    size_t nn;
    if (!fl_mul_ok(m->nrows, m->ncols, &nn))
        return fl_fail(ctx, FL_EXIT_NOMEM, "matrix %s is too large (%zu x %zu)", m->name, m->nrows, m->ncols);
    double *d = fl_malloc(ctx, nn ? nn : 1, sizeof *d);
    if (!d)
        return FL_EXIT_NOMEM;
    for (size_t j = 0; j < m->ncols; j++)
        for (size_t i = 0; i < m->nrows; i++)
            d[i + j * m->nrows] = creal(fl_matrix_get(m, i, j));
    *out = d;
    return FL_EXIT_OK;
}

int fl_matrix_copy_complex(fl_ctx *ctx, const fl_matrix *m, double complex **out)
{
    size_t nn;
    if (!fl_mul_ok(m->nrows, m->ncols, &nn))
        return fl_fail(ctx, FL_EXIT_NOMEM, "matrix %s is too large (%zu x %zu)", m->name, m->nrows, m->ncols);
    double complex *d = fl_malloc(ctx, nn ? nn : 1, sizeof *d);
    if (!d)
        return FL_EXIT_NOMEM;
    for (size_t j = 0; j < m->ncols; j++)
        for (size_t i = 0; i < m->nrows; i++)
            d[i + j * m->nrows] = fl_matrix_get(m, i, j);
    *out = d;
    return FL_EXIT_OK;
}
