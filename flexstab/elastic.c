/*
 * elastic.c - quasi-static elastic derivatives and divergence (see elastic.h).
 */
#include "elastic.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int fs_modes_alloc(fl_ctx *ctx, size_t n, size_t h, fs_modes *m)
{
    memset(m, 0, sizeof *m);
    m->n = n;
    m->h = h;
    m->wd = fl_calloc(ctx, n * h, sizeof *m->wd);
    m->wc = fl_calloc(ctx, n * h, sizeof *m->wc);
    m->s = fl_calloc(ctx, n * h, sizeof *m->s);
    m->zf = fl_calloc(ctx, n * h, sizeof *m->zf);
    m->khh = fl_calloc(ctx, h * h, sizeof *m->khh);
    if (!m->wd || !m->wc || !m->s || !m->zf || !m->khh) {
        fs_modes_free(m);
        return FL_EXIT_NOMEM;
    }
    return FL_EXIT_OK;
}

void fs_modes_set_mach(const fl_aerobox_set *b, double mach, fs_modes *m)
{
    size_t n = m->n;
    m->mach = mach;
    for (size_t k = 0; k < m->h; k++)
        for (size_t j = 0; j < n; j++)
            m->zf[j + k * n] = mach < 1.0 ? m->wd[j + k * n]
                                          : m->wc[j + k * n] + m->s[j + k * n] * (b->box[j].ref[0] - b->box[j].coll[0]);
}

static int rows_by_box(fl_ctx *ctx, const fl_matrix *x, const char *path, const fl_aerobox_set *b, size_t h,
                       double *dst)
{
    size_t n = b->nbox;
    if (x->ncols != h)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s has %zu columns, PHIKD %zu", path, x->name, x->ncols, h);
    if (!x->row_labels)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s has no row labels (\"box ID\" expected)", path, x->name);
    for (size_t j = 0; j < n; j++) {
        char lab[40];
        snprintf(lab, sizeof lab, "box %lld", (long long)b->box[j].id);
        long r = fl_matrix_find_row(x, lab);
        if (r < 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s has no row \"%s\"", path, x->name, lab);
        for (size_t k = 0; k < h; k++)
            dst[j + k * n] = creal(fl_matrix_get(x, (size_t)r, k));
    }
    return FL_EXIT_OK;
}

int fs_modes_from_interp(fl_ctx *ctx, const fl_matrix *kd, const fl_matrix *kc, const fl_matrix *ks,
                         const fl_matrix *khh, const fl_matrix *mhh, const char *path, const fl_aerobox_set *b,
                         fs_modes *m)
{
    memset(m, 0, sizeof *m);
    size_t n = b->nbox, h = kd->ncols;
    int rc;
    if (h == 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: PHIKD has no mode", path);
    if (khh->nrows != h || khh->ncols != h)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: KHH is %zu x %zu, PHIKD has %zu modes", path, khh->nrows, khh->ncols, h);
    /* the same modes in the same order: PHIKC, PHIKS and the rows of KHH (and MHH) labelled as PHIKD's columns */
    const fl_matrix *same[4] = {kc, ks, khh, mhh};
    for (int t = 0; t < 4; t++) {
        if (!same[t] || same[t]->ncols != h || (t >= 2 && same[t]->nrows != h))
            continue;      /* sizes are checked below */
        char *const *lab = t < 2 ? same[t]->col_labels : same[t]->row_labels;
        long j = fl_labels_differ(kd->col_labels, lab, h);
        if (j >= 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s %s %ld is '%s' but PHIKD column %ld is '%s': the modes differ "
                           "(inconsistent generalized coordinates)", path, same[t]->name, t < 2 ? "column" : "row", j + 1,
                           lab[j] ? lab[j] : "(none)", j + 1, kd->col_labels[j] ? kd->col_labels[j] : "(none)");
    }
    if ((rc = fs_modes_alloc(ctx, n, h, m)) != FL_EXIT_OK)
        return rc;
    m->path = path;
    if ((rc = rows_by_box(ctx, kd, path, b, h, m->wd)) || (rc = rows_by_box(ctx, kc, path, b, h, m->wc)) ||
        (rc = rows_by_box(ctx, ks, path, b, h, m->s))) {
        fs_modes_free(m);
        return rc;
    }
    for (size_t i = 0; i < h; i++)
        for (size_t k = 0; k < h; k++)
            m->khh[i + k * h] = creal(fl_matrix_get(khh, i, k));
    if (mhh) {
        if (mhh->nrows != h || mhh->ncols != h) {
            fs_modes_free(m);
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH is %zu x %zu, PHIKD has %zu modes", path, mhh->nrows, mhh->ncols, h);
        }
        if (!(m->mhh = fl_malloc(ctx, h * h, sizeof *m->mhh))) {
            fs_modes_free(m);
            return FL_EXIT_NOMEM;
        }
        for (size_t i = 0; i < h; i++)
            for (size_t k = 0; k < h; k++)
                m->mhh[i + k * h] = creal(fl_matrix_get(mhh, i, k));
    }
    return FL_EXIT_OK;
}

void fs_modes_free(fs_modes *m)
{
    free(m->wd);
    free(m->wc);
    free(m->zf);
    free(m->s);
    free(m->khh);
    free(m->mhh);
    memset(m, 0, sizeof *m);
}

/* The smallest q = 1/lambda over the real positive eigenvalues lambda (m) of a q-pencil; INFINITY when none. */
static double smallest_positive_q(const double complex *ev, size_t m)
{
    double q = INFINITY;
    for (size_t i = 0; i < m; i++)
        if (creal(ev[i]) > 0 && fabs(cimag(ev[i])) <= 1e-8 * cabs(ev[i]))
            q = fmin(q, 1.0 / creal(ev[i]));
    return q;
}

/* Generalized forces / q of pressures dcp (n x ncol): out (h x ncol) = zf^T diag(area) dcp. */
static void modal_forces(const fs_modes *mo, const fs_model *md, const double *dcp, size_t ncol, double *out)
{
    size_t n = md->n, h = mo->h;
    for (size_t i = 0; i < h; i++)
        for (size_t k = 0; k < ncol; k++) {
            double s = 0;
            for (size_t j = 0; j < n; j++)
                s += mo->zf[j + i * n] * md->box[j].area * dcp[j + k * n];
            out[i + k * h] = s;
        }
}

/* Free-free structures (docs/flexstab.md, "Free-free"): the rigid-body modes R (zero rows and columns of KHH)
 * move with the mean axes (their displacement is the flight state, not an unknown); their accelerations
 * M_RR a_R = q (Q_RE eta_E + Q_Rx x) load the elastic modes E through the coupling masses M_ER (inertia relief):
 *   (K_EE - q (Q_EE - M_ER M_RR^-1 Q_RE)) eta_E = q (Q_Ex - M_ER M_RR^-1 Q_Rx) x.
 * Reduces e (full h modes on entry) to the elastic modes in place; nothing to do without rigid-body modes. */
/* The label of an elastic solve, which a failure message starts with: the modes file, the Mach number, the
 * dynamic pressure when there is one (q >= 0), and what is solved (issue 17). Owned by the caller. */
static char *elastic_label(fl_ctx *ctx, const fs_elastic_sys *e, double q, const char *what)
{
    if (q >= 0)
        return fl_asprintf(ctx, "elastic system of %s at MACH = %g, Q = %g: %s", e->path ? e->path : "the modes",
                           e->mach, q, what);
    return fl_asprintf(ctx, "elastic system of %s at MACH = %g: %s", e->path ? e->path : "the modes", e->mach, what);
}

/* fl_solve_real with the label of elastic_label. */
static int elastic_solve_real(fl_ctx *ctx, const fs_elastic_sys *e, double q, size_t n, double *a, size_t nrhs,
                              double *b, const char *what)
{
    char *label = elastic_label(ctx, e, q, what);
    if (!label)
        return FL_EXIT_NOMEM;
    int rc = fl_solve_real(ctx, n, a, nrhs, b, label);
    free(label);
    return rc;
}

/* fl_eig_real with the label of elastic_label. */
static int elastic_eig_real(fl_ctx *ctx, const fs_elastic_sys *e, size_t n, double *a, double complex *ev,
                            const char *what)
{
    char *label = elastic_label(ctx, e, -1, what);
    if (!label)
        return FL_EXIT_NOMEM;
    int rc = fl_eig_real(ctx, n, a, ev, NULL, label);
    free(label);
    return rc;
}

static int inertia_relief(fl_ctx *ctx, const fs_modes *mo, fs_elastic_sys *e)
{
    size_t n = e->n, h = e->h, ncol = e->ncol, nr = 0, ne = 0;
    double kmax = 0;
    for (size_t i = 0; i < h * h; i++)
        kmax = fmax(kmax, fabs(mo->khh[i]));
    size_t *r = fl_malloc(ctx, h, sizeof *r), *el = fl_malloc(ctx, h, sizeof *el);
    double *mrr = NULL, *g = NULL, *p = NULL, *qee = NULL, *qex = NULL, *kee = NULL;
    int rc = FL_EXIT_NOMEM;
    if (!r || !el)
        goto done;
    for (size_t i = 0; i < h; i++) {
        bool rigid = true;
        for (size_t j = 0; j < h && rigid; j++)
            rigid = fabs(mo->khh[i + j * h]) <= 1e-9 * kmax && fabs(mo->khh[j + i * h]) <= 1e-9 * kmax;
        if (rigid)
            r[nr++] = i;
        else
            el[ne++] = i;
    }
    rc = FL_EXIT_OK;
    if (nr == 0)
        goto done;
    if (ne == 0) {
        rc = fl_fail(ctx, FL_EXIT_INPUT, "KHH is zero: no elastic mode, the elastic derivatives are the rigid ones");
        goto done;
    }
    if (!mo->mhh) {
        rc = fl_fail(ctx, FL_EXIT_INPUT, "%zu rigid-body mode(s) (zero rows of KHH, the first mode %zu): the free-free "
                     "(inertia relief) derivatives need the generalized mass MHH in the modes file", nr, r[0] + 1);
        goto done;
    }
    size_t m = ne + ncol;
    mrr = fl_malloc(ctx, nr * nr, sizeof *mrr);
    g = fl_malloc(ctx, nr * m, sizeof *g);
    p = fl_malloc(ctx, n * ne, sizeof *p);
    qee = fl_malloc(ctx, ne * ne, sizeof *qee);
    qex = fl_malloc(ctx, ne * ncol, sizeof *qex);
    kee = fl_malloc(ctx, ne * ne, sizeof *kee);
    rc = FL_EXIT_NOMEM;
    if (!mrr || !g || !p || !qee || !qex || !kee)
        goto done;
    for (size_t a = 0; a < nr; a++) {
        for (size_t b = 0; b < nr; b++)
            mrr[a + b * nr] = mo->mhh[r[a] + r[b] * h];
        for (size_t b = 0; b < ne; b++)
            g[a + b * nr] = e->qhh[r[a] + el[b] * h];
        for (size_t k = 0; k < ncol; k++)
            g[a + (ne + k) * nr] = e->qhx[r[a] + k * h];
    }
    if ((rc = elastic_solve_real(ctx, e, -1, nr, mrr, m, g, "MHH of the rigid-body modes")) != FL_EXIT_OK)
        goto done;
    for (size_t a = 0; a < ne; a++) {
        size_t i = el[a];
        for (size_t b = 0; b < ne; b++) {
            double s = e->qhh[i + el[b] * h];
            for (size_t c = 0; c < nr; c++)
                s -= mo->mhh[i + r[c] * h] * g[c + b * nr];
            qee[a + b * ne] = s;
            kee[a + b * ne] = mo->khh[i + el[b] * h];
        }
        for (size_t k = 0; k < ncol; k++) {
            double s = e->qhx[i + k * h];
            for (size_t c = 0; c < nr; c++)
                s -= mo->mhh[i + r[c] * h] * g[c + (ne + k) * nr];
            qex[a + k * ne] = s;
        }
    }
    for (size_t b = 0; b < ne; b++)
        memcpy(p + b * n, e->p + el[b] * n, n * sizeof *p);
    free(e->p);
    free(e->qhh);
    free(e->qhx);
    free(e->khh);
    e->p = p;
    e->qhh = qee;
    e->qhx = qex;
    e->khh = kee;
    p = qee = qex = kee = NULL;
    e->h = ne;
    e->nrigid = nr;
    rc = FL_EXIT_OK;
done:
    free(r);
    free(el);
    free(mrr);
    free(g);
    free(p);
    free(qee);
    free(qex);
    free(kee);
    return rc;
}

int fs_elastic_prepare(fl_ctx *ctx, const fs_model *md, const fs_modes *mo, const fl_lu *lu, size_t ncol,
                       const double *w, fs_elastic_sys *e)
{
    size_t n = md->n, h = mo->h;
    int rc;
    memset(e, 0, sizeof *e);
    e->n = n;
    e->h = h;
    e->ncol = ncol;
    e->path = mo->path;
    e->mach = mo->mach;
    e->p = fl_malloc(ctx, n * h, sizeof *e->p);
    e->dcp0 = fl_malloc(ctx, n * ncol, sizeof *e->dcp0);
    e->qhh = fl_malloc(ctx, h * h, sizeof *e->qhh);
    e->qhx = fl_malloc(ctx, h * ncol, sizeof *e->qhx);
    e->khh = fl_malloc(ctx, h * h, sizeof *e->khh);
    double *kinv = fl_malloc(ctx, h * h, sizeof *kinv);
    double complex *ev = fl_malloc(ctx, h, sizeof *ev);
    if (!e->p || !e->dcp0 || !e->qhh || !e->qhx || !e->khh || !kinv || !ev) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    memcpy(e->khh, mo->khh, h * h * sizeof *e->khh);
    for (size_t i = 0; i < n * h; i++)
        e->p[i] = -mo->s[i];
    if ((rc = fl_lu_solve_real(ctx, lu, false, h, e->p)) != FL_EXIT_OK)
        goto done;
    memcpy(e->dcp0, w, n * ncol * sizeof *e->dcp0);
    if ((rc = fl_lu_solve_real(ctx, lu, false, ncol, e->dcp0)) != FL_EXIT_OK)
        goto done;
    modal_forces(mo, md, e->p, h, e->qhh);
    modal_forces(mo, md, e->dcp0, ncol, e->qhx);
    if ((rc = inertia_relief(ctx, mo, e)) != FL_EXIT_OK)
        goto done;
    h = e->h;
    /* divergence: eigenvalues of K^-1 Qhh */
    memcpy(kinv, e->qhh, h * h * sizeof *kinv);
    if ((rc = elastic_solve_real(ctx, e, -1, h, e->khh, h, kinv, "KHH of the elastic modes")) != FL_EXIT_OK)
        goto done;
    if ((rc = elastic_eig_real(ctx, e, h, kinv, ev, "K^-1 Qhh")) != FL_EXIT_OK)
        goto done;
    e->qdiv = smallest_positive_q(ev, h);
    rc = FL_EXIT_OK;
done:
    free(kinv);
    free(ev);
    if (rc != FL_EXIT_OK)
        fs_elastic_sys_free(e);
    return rc;
}

void fs_elastic_sys_free(fs_elastic_sys *e)
{
    free(e->p);
    free(e->dcp0);
    free(e->qhh);
    free(e->qhx);
    free(e->khh);
    memset(e, 0, sizeof *e);
}

int fs_elastic_solve(fl_ctx *ctx, const fs_elastic_sys *e, double q, double *dcp)
{
    size_t n = e->n, h = e->h, ncol = e->ncol;
    double *a = fl_malloc(ctx, h * h, sizeof *a), *eta = fl_malloc(ctx, h * ncol, sizeof *eta);
    int rc = FL_EXIT_NOMEM;
    if (!a || !eta)
        goto done;
    for (size_t i = 0; i < h * h; i++)
        a[i] = e->khh[i] - q * e->qhh[i];
    for (size_t i = 0; i < h * ncol; i++)
        eta[i] = q * e->qhx[i];
    if ((rc = elastic_solve_real(ctx, e, q, h, a, ncol, eta, "K - q Qhh (at or beyond divergence?)")) != FL_EXIT_OK)
        goto done;
    memcpy(dcp, e->dcp0, n * ncol * sizeof *dcp);
    for (size_t k = 0; k < ncol; k++)
        for (size_t i = 0; i < h; i++)
            for (size_t j = 0; j < n; j++)
                dcp[j + k * n] += e->p[j + i * n] * eta[i + k * h];
    rc = FL_EXIT_OK;
done:
    free(a);
    free(eta);
    return rc;
}

int fs_elastic(fl_ctx *ctx, const fs_model *md, const fs_modes *mo, const fl_lu *lu, double q, size_t ncol,
               const double *w, double *dcp, double *qdiv)
{
    fs_elastic_sys e;
    int rc = fs_elastic_prepare(ctx, md, mo, lu, ncol, w, &e);
    if (rc != FL_EXIT_OK)
        return rc;
    *qdiv = e.qdiv;
    rc = fs_elastic_solve(ctx, &e, q, dcp);
    fs_elastic_sys_free(&e);
    return rc;
}

int fs_reversal(fl_ctx *ctx, const fs_elastic_sys *e, size_t col, double c_rigid, const double *c_eta, double *qrev)
{
    size_t h = e->h, m = h + 1;
    *qrev = INFINITY;
    if (c_rigid == 0)
        return FL_EXIT_OK;
    /* c + q c_eta^T (K - q Qhh)^-1 Qhx = 0  <=>  det(A - q B) = 0 with the bordered
     * A = [K 0; c_eta^T c], B = [Qhh Qhx; 0 0] (Schur complement: det(A - qB) = det(K - q Qhh) f(q)) */
    double *a = fl_calloc(ctx, m * m, sizeof *a), *b = fl_calloc(ctx, m * m, sizeof *b);
    double complex *ev = fl_malloc(ctx, m, sizeof *ev);
    int rc = FL_EXIT_NOMEM;
    if (!a || !b || !ev)
        goto done;
    for (size_t i = 0; i < h; i++) {
        for (size_t k = 0; k < h; k++) {
            a[i + k * m] = e->khh[i + k * h];
            b[i + k * m] = e->qhh[i + k * h];
        }
        a[h + i * m] = c_eta[i];
        b[i + h * m] = e->qhx[i + col * h];
    }
    a[h + h * m] = c_rigid;
    if ((rc = elastic_solve_real(ctx, e, -1, m, a, m, b, "bordered KHH (control reversal)")) != FL_EXIT_OK)
        goto done;
    if ((rc = elastic_eig_real(ctx, e, m, b, ev, "A^-1 B (control reversal)")) != FL_EXIT_OK)
        goto done;
    *qrev = smallest_positive_q(ev, m);
    rc = FL_EXIT_OK;
done:
    free(a);
    free(b);
    free(ev);
    return rc;
}
