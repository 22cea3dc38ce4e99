/*
 * fl_eqs.c - read and check the equations of motion (kind "eom"/"eqmod") and the load equations (kind
 * "loads"/"eqmod"), and build the interpolation tables in k: the one reader of rha and ths.
 *
 * Equations (docs/equations-file.md): KHH = M1, BHH = M2 (optional, zero), MHH = M3, real n x n, rows and
 * columns labelled by the generalized coordinates; per tabulated k (attributes KFREQ, MACH): M4, M5 real
 * n x n (or QHH complex, M4 + i omega M5 = -Q QHH), C3 complex n x m per unit gust angle (m = 1) or per unit
 * control input (RHS = CONTROL, after eqmod's right-hand-side swap, one column per input). Every matrix
 * carries MACH, VEL, RHO, Q, REFC (and SET).
 * Load equations (docs/rha.md, "Load equations"): LM1, LM2, LM3 real nl x n; per k LM4, LM5 real nl x n and
 * LC3 complex nl x m; optional LOAD1G real nl x 1; rows labelled by load, columns by coordinate.
 */
#include "fl_eqs.h"
#include "fl_alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void free_labels(char **l, size_t n)
{
    for (size_t i = 0; l && i < n; i++)
        free(l[i]);
    free(l);
}

void fl_eqs_free(fl_eqs *e)
{
    if (!e)
        return;
    free_labels(e->labels, e->n);
    free(e->m1);
    free(e->m2);
    free(e->m3);
    fl_ktab_free(&e->aero);
    fl_ktab_free(&e->gust);
    free_labels(e->rhs_labels, e->m);
    free_labels(e->load_labels, e->nl);
    free(e->l1);
    free(e->l2);
    free(e->l3);
    fl_ktab_free(&e->laero);
    fl_ktab_free(&e->lgust);
    if (e->lag) {
        free(e->lag->a);
        free(e->lag->b);
        free(e->lag->ka);
        free(e->lag->kb);
        free(e->lag->kc);
        free(e->lag->delay);
        free(e->lag);
    }
    free(e->load1g);
    free(e);
}

static double *dup_real(fl_ctx *ctx, const double *src, size_t n, bool *fail)
{
    if (!src)
        return NULL;
    double *d = fl_malloc(ctx, n, sizeof *d);
    if (!d) {
        *fail = true;
        return NULL;
    }
    memcpy(d, src, n * sizeof *d);
    return d;
}

static char **make_labels(fl_ctx *ctx, size_t n, const char *const *labels, const char *fmt)
{
    char **l = fl_calloc(ctx, n, sizeof *l);
    if (!l)
        return NULL;
    for (size_t i = 0; i < n; i++) {
        l[i] = labels && labels[i] ? fl_strdup(ctx, labels[i]) : fl_asprintf(ctx, fmt, i + 1);
        if (!l[i]) {
            free_labels(l, n);
            return NULL;
        }
    }
    return l;
}

/* Tables from per-k data: the aerodynamic matrices at the k where M4/M5 are given, the right-hand side at the k
 * where C3 is given (eom may omit C3 at some k). */
static int build_tab(fl_ctx *ctx, fl_ktab *ta, fl_ktab *tc, size_t nr, size_t nc, size_t ncol, size_t nk,
                     const fl_kdata *kd, double omega_of_k, fl_interp method, const char *what)
{
    double *ka = fl_malloc(ctx, nk ? nk : 1, sizeof *ka), *kc = fl_malloc(ctx, nk ? nk : 1, sizeof *kc);
    const double **m4 = fl_calloc(ctx, nk ? nk : 1, sizeof *m4);
    const double **m5 = fl_calloc(ctx, nk ? nk : 1, sizeof *m5);
    const double complex **c = fl_calloc(ctx, nk ? nk : 1, sizeof *c);
    int r = FL_EXIT_NOMEM;
    if (ka && kc && m4 && m5 && c) {
        size_t na = 0, ncc = 0;
        for (size_t i = 0; i < nk; i++) {
            if (kd[i].m4 || kd[i].m5) {
                ka[na] = kd[i].k;
                m4[na] = kd[i].m4;
                m5[na] = kd[i].m5;
                na++;
            }
            if (kd[i].c3) {
                kc[ncc] = kd[i].k;
                c[ncc] = kd[i].c3;
                ncc++;
            }
        }
        r = fl_ktab_build(ctx, ta, nr, nc, ncol, na, ka, (const double *const *)m4, (const double *const *)m5, NULL,
                          na > 0, false, omega_of_k, method, what);
        if (!r)
            r = fl_ktab_build(ctx, tc, nr, nc, ncol, ncc, kc, NULL, NULL, (const double complex *const *)c, false,
                              ncc > 0, omega_of_k, method, what);
    }
    free(ka);
    free(kc);
    free(m4);
    free(m5);
    free(c);
    return r;
}

fl_eqs *fl_eqs_new(fl_ctx *ctx, size_t n, size_t m, const char *const *labels, const double *m1, const double *m2,
                   const double *m3, double mach, double vel, double rho, double refc, size_t nk, const fl_kdata *kd,
                   fl_interp method)
{
    fl_eqs *e = fl_calloc(ctx, 1, sizeof *e);
    if (!e)
        return NULL;
    bool fail = false;
    e->path = "(memory)";
    e->n = n;
    e->mach = mach;
    e->vel = vel;
    e->rho = rho;
    e->qbar = 0.5 * rho * vel * vel;
    e->refc = refc;
    e->labels = make_labels(ctx, n, labels, "q%zu");
    e->m = m;
    e->rhs_labels = make_labels(ctx, m, NULL, m == 1 ? "gust angle" : "input %zu");
    e->m1 = m1 ? dup_real(ctx, m1, n * n, &fail) : fl_calloc(ctx, n * n, sizeof(double));
    e->m2 = m2 ? dup_real(ctx, m2, n * n, &fail) : fl_calloc(ctx, n * n, sizeof(double));
    e->m3 = m3 ? dup_real(ctx, m3, n * n, &fail) : fl_calloc(ctx, n * n, sizeof(double));
    if (fail || !e->labels || !e->rhs_labels || !e->m1 || !e->m2 || !e->m3 ||
        build_tab(ctx, &e->aero, &e->gust, n, n, m, nk, kd, 2.0 * vel / refc, method, e->path)) {
        fl_eqs_free(e);
        return NULL;
    }
    return e;
}

int fl_eqs_set_loads(fl_ctx *ctx, fl_eqs *e, size_t nl, const char *const *labels, const double *l1,
                      const double *l2, const double *l3, size_t nk, const fl_kdata *kd, fl_interp method)
{
    bool fail = false;
    e->nl = nl;
    e->load_labels = make_labels(ctx, nl, labels, "load %zu");
    e->l1 = dup_real(ctx, l1, nl * e->n, &fail);
    e->l2 = dup_real(ctx, l2, nl * e->n, &fail);
    e->l3 = dup_real(ctx, l3, nl * e->n, &fail);
    if (fail || !e->load_labels)
        return FL_EXIT_NOMEM;
    return build_tab(ctx, &e->laero, &e->lgust, nl, e->n, e->m, nk, kd, 2.0 * e->vel / e->refc, method,
                     "load equations");
}

void fl_eqs_krange(const fl_eqs *e, double *kmin, double *kmax)
{
    double lo = INFINITY, hi = -INFINITY;
    const fl_ktab *t[4] = {&e->aero, &e->gust, &e->laero, &e->lgust};
    for (int i = 0; i < 4; i++)
        if (t[i]->nk) {
            lo = fmin(lo, t[i]->k[0]);
            hi = fmax(hi, t[i]->k[t[i]->nk - 1]);
        }
    *kmin = isfinite(lo) ? lo : 0.0;
    *kmax = isfinite(hi) ? hi : 0.0;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Reading                                                                                               */

typedef struct cond {
    double mach, vel, rho, qbar, refc;
    const char *set;
    const char *path;        /* the equations file (whose KHH defines the generalized coordinates)         */
} cond;

static int need_real(fl_ctx *ctx, const char *path, const fl_matrix *m, const char *key, double *v)
{
    if (!fl_matrix_get_real(m, key, v))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no %s attribute (docs/equations-file.md)", path,
                       m->name, key);
    if (!isfinite(*v))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s: %s is not finite", path, m->name, key);
    return FL_EXIT_OK;
}

static bool same(double a, double b) { return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b)) + 1e-300; }

/* Flight condition attributes of m must equal c (MACH compared by the caller where it selects). */
static int check_cond(fl_ctx *ctx, const char *path, const fl_matrix *m, const cond *c)
{
    static const char *const keys[] = {"VEL", "RHO", "Q", "REFC"};
    const double vals[] = {c->vel, c->rho, c->qbar, c->refc};
    for (size_t i = 0; i < 4; i++) {
        double v;
        int r = need_real(ctx, path, m, keys[i], &v);
        if (r)
            return r;
        if (!same(v, vals[i]))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has %s = %.10g but the equations of motion have %.10g: "
                           "one flight condition for equations and loads", path, m->name, keys[i], v, vals[i]);
    }
    const char *set = fl_matrix_get_str(m, "SET");
    if (set && c->set && strcmp(set, c->set) != 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has SET = %s but KHH has SET = %s", path, m->name, set,
                       c->set);
    return FL_EXIT_OK;
}

/* Check size, field and the labels of m: columns (when cols_are_coords) equal the coordinate labels; rows
 * equal rowlab (when not NULL). */
static int check_shape(fl_ctx *ctx, const char *path, const fl_matrix *m, size_t nr, size_t nc, bool want_complex,
                       bool complex_ok, char *const *rowlab, char *const *coords, bool cols_are_coords,
                       const char *coords_path)
{
    /* a load file over another coordinate set: say so, naming both files */
    bool other = coords_path && strcmp(path, coords_path) != 0;
    if (other && cols_are_coords && m->ncols != nc)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has %zu columns, but the equations of motion %s have %zu "
                       "generalized coordinates: inconsistent generalized coordinates (load equations of other "
                       "equations?)", path, m->name, m->ncols, coords_path, nc);
    if (m->nrows != nr || m->ncols != nc)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s is %zu x %zu, expected %zu x %zu", path, m->name, m->nrows,
                       m->ncols, nr, nc);
    if (m->field == FL_COMPLEX && !want_complex && !complex_ok)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s is complex, expected real", path, m->name);
    for (size_t i = 0; rowlab && i < nr; i++) {
        const char *l = m->row_labels ? m->row_labels[i] : NULL;
        if (!l || strcmp(l, rowlab[i]) != 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s row %zu is labelled '%s', expected '%s' (rows are the "
                           "same in every matrix of the set)", path, m->name, i + 1, l ? l : "(none)", rowlab[i]);
    }
    for (size_t j = 0; cols_are_coords && j < nc; j++) {
        const char *l = m->col_labels ? m->col_labels[j] : NULL;
        if (!l || strcmp(l, coords[j]) != 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s column %zu is labelled '%s', the equations of motion%s%s "
                           "have '%s': the generalized coordinates must be the same in every matrix", path, m->name,
                           j + 1, l ? l : "(none)", other ? " " : "", other ? coords_path : "", coords[j]);
    }
    return FL_EXIT_OK;
}

typedef struct kset {
    double k;
    double *m4, *m5;
    double complex *q, *c;
} kset;

typedef struct kcoll {
    kset *s;
    size_t n;
} kcoll;

static void kcoll_free(kcoll *kc)
{
    for (size_t i = 0; i < kc->n; i++) {
        free(kc->s[i].m4);
        free(kc->s[i].m5);
        free(kc->s[i].q);
        free(kc->s[i].c);
    }
    free(kc->s);
    kc->s = NULL;
    kc->n = 0;
}

static kset *kcoll_at(fl_ctx *ctx, kcoll *kc, double k)
{
    for (size_t i = 0; i < kc->n; i++)
        if (fabs(kc->s[i].k - k) <= 1e-9 * fmax(k, 1e-12))
            return &kc->s[i];
    kset *s = fl_realloc(ctx, kc->s, kc->n + 1, sizeof *s);
    if (!s)
        return NULL;
    kc->s = s;
    memset(&s[kc->n], 0, sizeof *s);
    s[kc->n].k = k;
    return &s[kc->n++];
}

/*
 * Collect the per-k matrices named a4, a5, aq (QHH-like, may be NULL), ac of one set (nr rows) at Mach
 * number c->mach. rowlab: expected row labels (NULL: coordinates). *ncol: columns of ac (0 on entry: taken from
 * the first ac found). Returns the collection.
 */
static int collect_k(fl_ctx *ctx, const fl_matfile *f, const char *path, const cond *c, size_t nr, size_t n,
                     char *const *rowlab, char *const *coords, const char *a4, const char *a5, const char *aq,
                     const char *ac, size_t *ncol, kcoll *kc, size_t *nother_mach)
{
    *nother_mach = 0;
    for (size_t im = 0; im < f->nmats; im++) {
        const fl_matrix *m = f->mats[im];
        int which = !strcmp(m->name, a4) ? 1 : !strcmp(m->name, a5) ? 2 : (aq && !strcmp(m->name, aq)) ? 3
                  : !strcmp(m->name, ac) ? 4 : 0;
        if (!which)
            continue;
        double k, mk;
        int r;
        if ((r = need_real(ctx, path, m, "KFREQ", &k)) || (r = need_real(ctx, path, m, "MACH", &mk)))
            return r;
        if (!(k >= 0))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s (record %zu) has KFREQ = %g < 0", path, m->name, im + 1,
                           k);
        if (!same(mk, c->mach)) {
            (*nother_mach)++;
            continue;
        }
        if (which == 4 && *ncol == 0) {
            if (m->ncols == 0)
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no columns (right-hand side)", path, m->name);
            *ncol = m->ncols;
        }
        if ((r = check_cond(ctx, path, m, c)) ||
            (r = check_shape(ctx, path, m, nr, which == 4 ? *ncol : n, which >= 3, which >= 3,
                             rowlab ? rowlab : coords, coords, which != 4, c->path)))
            return r;
        kset *s = kcoll_at(ctx, kc, k);
        if (!s)
            return FL_EXIT_NOMEM;
        void *have = which == 1 ? (void *)s->m4 : which == 2 ? (void *)s->m5 : which == 3 ? (void *)s->q : (void *)s->c;
        if (have)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: two %s matrices at MACH = %g, KFREQ = %g", path, m->name, mk, k);
        r = which == 1 ? fl_matrix_copy_real(ctx, m, &s->m4) : which == 2 ? fl_matrix_copy_real(ctx, m, &s->m5)
          : which == 3 ? fl_matrix_copy_complex(ctx, m, &s->q) : fl_matrix_copy_complex(ctx, m, &s->c);
        if (r)
            return r;
    }
    /* Complete M4/M5 from QHH where needed; check M4/M5 are present where any aero is. */
    for (size_t i = 0; i < kc->n; i++) {
        kset *s = &kc->s[i];
        double omega = 2.0 * s->k * c->vel / c->refc;
        if (s->q && (!s->m4 || (!s->m5 && omega > 0))) {
            double *m4 = s->m4 ? NULL : fl_malloc(ctx, nr * n, sizeof *m4);
            double *m5 = (s->m5 || omega == 0) ? NULL : fl_malloc(ctx, nr * n, sizeof *m5);
            if ((!s->m4 && !m4) || (!s->m5 && omega > 0 && !m5)) {
                free(m4);
                free(m5);
                return FL_EXIT_NOMEM;
            }
            for (size_t j = 0; j < nr * n; j++) {
                if (m4)
                    m4[j] = -c->qbar * creal(s->q[j]);
                if (m5)
                    m5[j] = -c->qbar * cimag(s->q[j]) / omega;
            }
            if (m4)
                s->m4 = m4;
            if (m5)
                s->m5 = m5;
        }
        if ((s->m4 || s->m5) && (!s->m4 || (!s->m5 && omega > 0)))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: at KFREQ = %g there is %s but no %s (and no %s to form it)", path,
                           s->k, s->m4 ? a4 : a5, s->m4 ? a5 : a4, aq ? aq : "QHH");
    }
    return FL_EXIT_OK;
}

static int tab_from_coll(fl_ctx *ctx, fl_ktab *t, fl_ktab *tg, size_t nr, size_t n, size_t ncol, const kcoll *kc,
                         double omega_of_k, fl_interp method, const char *what)
{
    fl_kdata *kd = fl_calloc(ctx, kc->n ? kc->n : 1, sizeof *kd);
    if (!kd)
        return FL_EXIT_NOMEM;
    for (size_t i = 0; i < kc->n; i++) {
        kd[i].k = kc->s[i].k;
        kd[i].m4 = kc->s[i].m4;
        kd[i].m5 = kc->s[i].m5;
        kd[i].c3 = kc->s[i].c;
    }
    int r = build_tab(ctx, t, tg, nr, n, ncol, kc->n, kd, omega_of_k, method, what);
    free(kd);
    return r;
}

/* The load equations found in file f (path): LM1..LM5, LC3, LOAD1G. *found false when f has none. */
static int read_loads(fl_ctx *ctx, fl_eqs *e, const fl_matfile *f, const char *path, const cond *c,
                      fl_interp method, bool *found)
{
    static const char *const names[] = {"LM1", "LM2", "LM3", "LM4", "LM5", "LC3", "LOAD1G"};
    const fl_matrix *first = NULL;
    for (size_t im = 0; im < f->nmats && !first; im++)
        for (size_t t = 0; t < 7; t++)
            if (!strcmp(f->mats[im]->name, names[t])) {
                first = f->mats[im];
                break;
            }
    *found = first != NULL;
    if (!first)
        return FL_EXIT_OK;
    size_t nl = first->nrows, n = e->n;
    if (nl == 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no rows (no loads)", path, first->name);
    if (!first->row_labels)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no row labels: every load is labelled (e.g. 'WR1 MX')",
                       path, first->name);
    e->load_labels = fl_calloc(ctx, nl, sizeof *e->load_labels);
    if (!e->load_labels)
        return FL_EXIT_NOMEM;
    e->nl = nl;
    for (size_t i = 0; i < nl; i++) {
        const char *l = first->row_labels[i];
        if (!l || !*l)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s row %zu has no label", path, first->name, i + 1);
        for (size_t j = 0; j < i; j++)
            if (!strcmp(e->load_labels[j], l))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s rows %zu and %zu have the same label '%s'", path,
                               first->name, j + 1, i + 1, l);
        if (!(e->load_labels[i] = fl_strdup(ctx, l)))
            return FL_EXIT_NOMEM;
    }
    double **dst[3] = {&e->l1, &e->l2, &e->l3};
    for (int t = 0; t < 3; t++) {
        const fl_matrix *m = fl_matfile_find(f, names[t], NULL);
        if (!m)
            continue;
        double mk;
        int r;
        if ((r = need_real(ctx, path, m, "MACH", &mk)) || (r = check_cond(ctx, path, m, c)) ||
            (r = check_shape(ctx, path, m, nl, n, false, false, e->load_labels, e->labels, true, c->path)) ||
            (r = fl_matrix_copy_real(ctx, m, dst[t])))
            return r;
    }
    const fl_matrix *g = fl_matfile_find(f, "LOAD1G", NULL);
    if (g) {
        int r;
        if ((r = check_shape(ctx, path, g, nl, 1, false, false, e->load_labels, e->labels, false, c->path)) ||
            (r = fl_matrix_copy_real(ctx, g, &e->load1g)))
            return r;
    }
    kcoll kc = {0};
    size_t nother;
    size_t ncol = e->m;
    int r = collect_k(ctx, f, path, c, nl, n, e->load_labels, e->labels, "LM4", "LM5", NULL, "LC3", &ncol, &kc,
                      &nother);
    if (!r && nother)
        fl_info(ctx, "%s: %zu load matrices at another Mach number than %g ignored", path, nother, c->mach);
    if (!r)
        r = tab_from_coll(ctx, &e->laero, &e->lgust, nl, n, e->m, &kc, 2.0 * c->vel / c->refc, method, path);
    kcoll_free(&kc);
    return r;
}

/* Warn when a right-hand-side column turns by more than 45 degrees between adjacent knots (gust penetration
 * delays e^{-i omega x / V}): element-wise interpolation of Re and Im is then unreliable. */
static void check_phase(fl_ctx *ctx, const fl_ktab *t, const char *path, const char *name)
{
    if (!t->has_c || t->nk < 2)
        return;
    size_t nr = t->nr * t->ncol, m = t->m;
    double big = 0, worst = 0, ka = 0, kb = 0;
    for (size_t i = 0; i < t->nk; i++)
        for (size_t j = 0; j < nr; j++)
            big = fmax(big, hypot(t->y[j + i * m], t->y[nr + j + i * m]));
    for (size_t i = 0; i + 1 < t->nk; i++)
        for (size_t j = 0; j < nr; j++) {
            double complex a = t->y[j + i * m] + I * t->y[nr + j + i * m];
            double complex b = t->y[j + (i + 1) * m] + I * t->y[nr + j + (i + 1) * m];
            if (cabs(a) < 1e-3 * big || cabs(b) < 1e-3 * big)
                continue;
            double d = fabs(carg(b / a));
            if (d > worst) {
                worst = d;
                ka = t->k[i];
                kb = t->k[i + 1];
            }
        }
    if (worst > M_PI / 4)
        fl_warn(ctx, "%s: %s turns by %.0f degrees between k = %g and %g (gust penetration phase?): interpolating "
                "its real and imaginary parts there is unreliable; tabulate more reduced frequencies", path, name,
                worst * 180 / M_PI, ka, kb);
}

/* eom's lag-state form (ASTATE, BSTATE, KUSSA..KUSSD, GUSTDELAY) when f has ASTATE: e->lag, else NULL. */
static int read_lagstate(fl_ctx *ctx, fl_eqs *e, const fl_matfile *f, const char *path)
{
    const fl_matrix *as = fl_matfile_find(f, "ASTATE", NULL);
    if (!as)
        return FL_EXIT_OK;
    const fl_matrix *bs = fl_matfile_find(f, "BSTATE", NULL), *gd = fl_matfile_find(f, "GUSTDELAY", NULL);
    const fl_matrix *ka = fl_matfile_find(f, "KUSSA", NULL), *kb = fl_matfile_find(f, "KUSSB", NULL),
                    *kc = fl_matfile_find(f, "KUSSC", NULL), *kd = fl_matfile_find(f, "KUSSD", NULL);
    size_t ns = as->nrows, n = e->n;
    if (as->ncols != ns || ns < 2 * n || as->field != FL_REAL)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: ASTATE is %zu x %zu, expected real square with at least 2n = %zu states",
                       path, as->nrows, as->ncols, 2 * n);
    for (size_t i = 0; i < n; i++)
        if (!as->row_labels || !as->row_labels[i] || strcmp(as->row_labels[i], e->labels[i]) != 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: ASTATE row %zu is labelled '%s', expected the coordinate '%s' (the "
                           "first n states are the coordinates)", path, i + 1,
                           as->row_labels && as->row_labels[i] ? as->row_labels[i] : "(none)", e->labels[i]);
    if (!bs || bs->nrows != ns || bs->ncols == 0 || bs->field != FL_REAL)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: ASTATE without a real BSTATE of %zu rows (the gust inputs)", path, ns);
    size_t ng = bs->ncols, nf = ka ? ka->nrows : 0;
    if (gd && (gd->nrows != ng || gd->ncols != 1))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: GUSTDELAY is %zu x %zu, expected %zu x 1 (one delay per BSTATE column)",
                       path, gd->nrows, gd->ncols, ng);
    if (ka && (ka->ncols != nf || !kb || kb->nrows != nf || kb->ncols != 1 || !kc || kc->nrows != 1 ||
               kc->ncols != nf || !kd || kd->nrows != 1 || kd->ncols != 1))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: the Kussner filter KUSSA (%zu x %zu), KUSSB, KUSSC, KUSSD has "
                       "inconsistent sizes (L x L, L x 1, 1 x L, 1 x 1)", path, ka->nrows, ka->ncols);
    fl_lagstate *l = fl_calloc(ctx, 1, sizeof *l);
    if (!l)
        return FL_EXIT_NOMEM;
    e->lag = l;
    l->ns = ns;
    l->ng = ng;
    l->nf = nf;
    l->kd = kd ? creal(fl_matrix_get(kd, 0, 0)) : 1.0;
    int r;
    if ((r = fl_matrix_copy_real(ctx, as, &l->a)) || (r = fl_matrix_copy_real(ctx, bs, &l->b)))
        return r;
    if (nf && ((r = fl_matrix_copy_real(ctx, ka, &l->ka)) || (r = fl_matrix_copy_real(ctx, kb, &l->kb)) || (r = fl_matrix_copy_real(ctx, kc, &l->kc))))
        return r;
    if (!(l->delay = fl_calloc(ctx, ng, sizeof *l->delay)))
        return FL_EXIT_NOMEM;
    for (size_t i = 0; gd && i < ng; i++)
        l->delay[i] = creal(fl_matrix_get(gd, i, 0));
    return FL_EXIT_OK;
}

int fl_eqs_read(fl_ctx *ctx, const char *path, const char *load_path, fl_interp method, const char *deck_hash,
                 fl_matfile *into, fl_eqs **out)
{
    *out = NULL;
    fl_matfile *f = NULL, *lf = NULL;
    fl_eqs *e = NULL;
    kcoll kc = {0};
    int r = fl_matfile_read_upstream(ctx, path, NULL, deck_hash, into, &f);
    if (r)
        return r;
    if (!f->kind || (strcmp(f->kind, "eom") != 0 && strcmp(f->kind, "eqmod") != 0)) {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: is a '%s' file (made by %s), expected equations of motion ('eom' or "
                    "'eqmod')", path, f->kind ? f->kind : "(no kind)", f->program ? f->program : "?");
        goto out;
    }
    const fl_matrix *kh = fl_matfile_find(f, "KHH", NULL), *mh = fl_matfile_find(f, "MHH", NULL),
                    *bh = fl_matfile_find(f, "BHH", NULL);
    if (!kh || !mh) {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: no matrix %s (generalized %s, M%s)", path, kh ? "MHH" : "KHH",
                    kh ? "mass" : "stiffness", kh ? "3" : "1");
        goto out;
    }
    if (kh->nrows != kh->ncols || kh->nrows == 0) {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: KHH is %zu x %zu, expected square and not empty", path, kh->nrows,
                    kh->ncols);
        goto out;
    }
    size_t n = kh->nrows;
    cond c = {.path = path};
    if ((r = need_real(ctx, path, kh, "MACH", &c.mach)) || (r = need_real(ctx, path, kh, "VEL", &c.vel)) ||
        (r = need_real(ctx, path, kh, "RHO", &c.rho)) || (r = need_real(ctx, path, kh, "Q", &c.qbar)) ||
        (r = need_real(ctx, path, kh, "REFC", &c.refc)))
        goto out;
    if (!(c.vel > 0) || !(c.refc > 0) || c.rho < 0 || c.mach < 0) {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: KHH: VEL = %g, RHO = %g, REFC = %g, MACH = %g: VEL and REFC must be "
                    "positive, RHO and MACH not negative", path, c.vel, c.rho, c.refc, c.mach);
        goto out;
    }
    if (fabs(c.qbar - 0.5 * c.rho * c.vel * c.vel) > 1e-6 * fmax(c.qbar, 1e-300)) {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: KHH: Q = %.10g differs from RHO VEL^2 / 2 = %.10g", path, c.qbar,
                    0.5 * c.rho * c.vel * c.vel);
        goto out;
    }
    c.set = fl_matrix_get_str(kh, "SET");
    for (size_t i = 0; i < n; i++) {
        const char *l = kh->row_labels ? kh->row_labels[i] : NULL;
        if (!l || !*l) {
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: KHH row %zu has no label (every generalized coordinate is labelled)",
                        path, i + 1);
            goto out;
        }
        for (size_t j = 0; j < i; j++)
            if (!strcmp(kh->row_labels[j], l)) {
                r = fl_fail(ctx, FL_EXIT_INPUT, "%s: KHH rows %zu and %zu have the same label '%s'", path, j + 1, i + 1,
                            l);
                goto out;
            }
    }
    e = fl_calloc(ctx, 1, sizeof *e);
    if (!e || !(e->labels = make_labels(ctx, n, (const char *const *)kh->row_labels, "q%zu"))) {
        r = FL_EXIT_NOMEM;
        goto out;
    }
    e->n = n;
    e->path = path;
    e->mach = c.mach;
    e->vel = c.vel;
    e->rho = c.rho;
    e->qbar = c.qbar;
    e->refc = c.refc;
    if (c.set)
        snprintf(e->set, sizeof e->set, "%s", c.set);
    const fl_matrix *mats[3] = {kh, bh, mh};
    double **dst[3] = {&e->m1, &e->m2, &e->m3};
    for (int t = 0; t < 3; t++) {
        if (!mats[t]) {
            if (!(e->m2 = fl_calloc(ctx, n * n, sizeof *e->m2))) {
                r = FL_EXIT_NOMEM;
                goto out;
            }
            continue;
        }
        double mk;
        if ((r = need_real(ctx, path, mats[t], "MACH", &mk)) || (r = check_cond(ctx, path, mats[t], &c)) ||
            (r = check_shape(ctx, path, mats[t], n, n, false, false, e->labels, e->labels, true, path)) ||
            (r = fl_matrix_copy_real(ctx, mats[t], dst[t])))
            goto out;
    }
    size_t nother, ncol = 0;
    if ((r = collect_k(ctx, f, path, &c, n, n, NULL, e->labels, "M4", "M5", "QHH", "C3", &ncol, &kc, &nother)))
        goto out;
    if (nother)
        fl_info(ctx, "%s: %zu matrices at another Mach number than the flight condition's %g ignored", path, nother,
                c.mach);
    bool any_c = false;
    for (size_t i = 0; i < kc.n; i++)
        any_c |= kc.s[i].c != NULL;
    if (!any_c) {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: no gust column C3 at MACH = %g: rha needs the right-hand side of the "
                    "equations (the gust column, or the control input column after eqmod)", path, c.mach);
        goto out;
    }
    /* RHS kind: C3 attribute RHS = GUST (default) or CONTROL (eqmod right-hand-side swap); column labels. */
    e->m = ncol;
    for (size_t im = 0; im < f->nmats; im++) {
        const fl_matrix *m = f->mats[im];
        double mk;
        if (strcmp(m->name, "C3") != 0 || !fl_matrix_get_real(m, "MACH", &mk) || !same(mk, c.mach))
            continue;
        const char *rhs = fl_matrix_get_str(m, "RHS");
        if (rhs && strcmp(rhs, "GUST") != 0 && strcmp(rhs, "CONTROL") != 0) {
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: C3 has RHS = '%s', expected GUST or CONTROL", path, rhs);
            goto out;
        }
        e->rhs_control = rhs && !strcmp(rhs, "CONTROL");
        if (!(e->rhs_labels = make_labels(ctx, ncol, (const char *const *)m->col_labels, "input %zu"))) {
            r = FL_EXIT_NOMEM;
            goto out;
        }
        break;
    }
    if ((r = tab_from_coll(ctx, &e->aero, &e->gust, n, n, ncol, &kc, 2.0 * c.vel / c.refc, method, path)))
        goto out;
    check_phase(ctx, &e->gust, path, "C3");
    if ((r = read_lagstate(ctx, e, f, path)))
        goto out;
    /* Load equations: from load_path, else from the equations file itself. */
    bool found = false;
    if (load_path) {
        if ((r = fl_matfile_read_upstream(ctx, load_path, NULL, deck_hash, into, &lf)))
            goto out;
        if (!lf->kind || (strcmp(lf->kind, "loads") != 0 && strcmp(lf->kind, "eqmod") != 0)) {
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: is a '%s' file (made by %s), expected load equations ('loads' or "
                        "'eqmod')", load_path, lf->kind ? lf->kind : "(no kind)", lf->program ? lf->program : "?");
            goto out;
        }
        if ((r = read_loads(ctx, e, lf, load_path, &c, method, &found)))
            goto out;
        if (!found) {
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: no load equations (matrices LM1..LM5, LC3)", load_path);
            goto out;
        }
        e->load_path = load_path;
    } else {
        if ((r = read_loads(ctx, e, f, path, &c, method, &found)))
            goto out;
        e->load_path = found ? path : NULL;
    }
    if (e->nl)
        check_phase(ctx, &e->lgust, e->load_path, "LC3");
    *out = e;
    e = NULL;
out:
    kcoll_free(&kc);
    fl_eqs_free(e);
    fl_matfile_free(f);
    fl_matfile_free(lf);
    return r;
}
