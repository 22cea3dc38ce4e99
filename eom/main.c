/*
 * eom - equations of motion of the flexible airplane in generalized coordinates (DYLOFLEX's EOM)
 *
 *     M1 q + M2 q' + M3 q'' + M4 q + M5 q' = C3 alpha_g
 *
 * Reads the deck (flight condition, option, damping, gust and indicial-function cards; the CAERO1 boxes),
 * the modal file of interp (MHH, KHH, FREQ, MODETYPE and the modes at the boxes) and the aerodynamic file of
 * dublat (GAF option: QHH, QHJ, QHG; AIC option: AJJ), and writes the equations file (kind "eom",
 * docs/equations-file.md) read by qr, rha and ths. Formulation: docs/eom.md; man page docs/man/eom.1.
 */
#include "fl.h"
#include "fl_aerobox.h"
#include "eom.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct options {
    fl_common_opts common;
    const char *deck;          /* bulk-data deck (first operand)                                       */
    const char *modal;         /* interp (or modes) file (second operand)                              */
    const char *aero;          /* dublat-gaf or dublat-aic file (third operand)                        */
    double symtol;             /* --symmetry-tol: relative tolerance of the mode-set symmetry check     */
    int argc;
    char **argv;
} options;

enum { OPT_SYMTOL = FL_OPT_PROGRAM_BASE };

static const char help_text[] =
    "Usage: eom [options] DECK INTERP.flm AERO.flm -o EOM.flm\n"
    "\n"
    "Forms the equations of motion M1 q + M2 q' + M3 q'' + M4 q + M5 q' = C3 alpha_g of the flexible\n"
    "airplane for one flight condition: generalized stiffness, damping (TABDMP1) and mass from INTERP.flm,\n"
    "aerodynamic stiffness, damping and gust column at each reduced frequency from AERO.flm with one of\n"
    "four aerodynamic options (EOMOPT card):\n"
    "  1  doublet-lattice GAF (AERO.flm of dublat --gaf), fully unsteady\n"
    "  2  doublet-lattice AIC (AERO.flm of dublat), fully unsteady, gradual gust penetration\n"
    "  3  doublet-lattice AIC at k = 0, quasi-steady, Wagner/Kussner indicial functions, lag-state form\n"
    "  4  flexstab steady AIC (quasi-steady, as option 3; AERO.flm is flexstab's output)\n"
    "The flight condition comes from EOMFLT (or PARAM MACH, PARAM Q and AERO VELOCITY); see eom(1).\n"
    "\n"
    "Options:\n"
    "      --symmetry-tol=T  relative tolerance of the check that every mode is symmetric (SET SYM) or\n"
    "                        antisymmetric (SET ANTI) about the xz plane (default 1e-6)\n";

/* ---------------------------------------------------------------------------------------------------- */
/* Everything one run holds                                                                              */

typedef struct job {
    const options *opt;
    fl_deck *deck;
    fl_model *model;
    fl_aerobox_set *boxes;
    eom_setup setup;
    eom_cond cond;
    eom_coords co;
    eom_boxmodes bm;
    bool have_bm;
    fl_matfile *modal, *aero, *out;
    char modal_hash[FL_HASH_HEX];
    double *kf;                /* nk reduced frequencies of the output, increasing                       */
    size_t nk;
    double complex *qhh;       /* nk x (n x n)                                                           */
    double complex *c3;        /* nk x n (NULL entries when no gust column)                              */
    bool have_c3;
    const char *setname;       /* "SYM", "ANTI" or NULL                                                  */
} job;

static void job_free(job *j)
{
    fl_aerobox_free(j->boxes);
    fl_model_free(j->model);
    fl_deck_free(j->deck);
    eom_setup_free(&j->setup);
    eom_coords_free(&j->co);
    eom_boxmodes_free(&j->bm);
    fl_matfile_free(j->modal);
    fl_matfile_free(j->aero);
    fl_matfile_free(j->out);
    free(j->kf);
    free(j->qhh);
    free(j->c3);
}

/* A new matrix labelled by the coordinates (rows; columns too when ncols == n) with the flight condition. */
static fl_matrix *eom_matrix(fl_ctx *ctx, const job *j, const char *name, fl_field field, size_t ncols, double k,
                             bool with_k)
{
    size_t n = j->co.n;
    fl_matrix *m = fl_matrix_new_dense(ctx, name, field, n, ncols);
    if (!m)
        return NULL;
    int rc = FL_EXIT_OK;
    for (size_t i = 0; i < n && !rc; i++) {
        rc = fl_matrix_set_row_label(ctx, m, i, "%s", j->co.label[i]);
        if (!rc && ncols == n)
            rc = fl_matrix_set_col_label(ctx, m, i, "%s", j->co.label[i]);
    }
    /* the gust column (C3); not QHH of a one-coordinate system, which is n x n too */
    if (!rc && ncols == 1 && field == FL_COMPLEX && !strcmp(name, "C3"))
        rc = fl_matrix_set_col_label(ctx, m, 0, "gust angle");
    const eom_cond *c = &j->cond;
    if (!rc)
        rc = fl_matrix_set_real(ctx, m, "MACH", c->mach);
    if (!rc)
        rc = fl_matrix_set_real(ctx, m, "VEL", c->vel);
    if (!rc)
        rc = fl_matrix_set_real(ctx, m, "RHO", c->rho);
    if (!rc)
        rc = fl_matrix_set_real(ctx, m, "Q", c->qbar);
    if (!rc)
        rc = fl_matrix_set_real(ctx, m, "REFC", c->refc);
    if (!rc && c->has_alt)
        rc = fl_matrix_set_real(ctx, m, "ALT", c->alt);
    if (!rc && j->setname)
        rc = fl_matrix_set_str(ctx, m, "SET", j->setname);
    if (!rc)
        rc = fl_matrix_set_int(ctx, m, "OPTION", j->setup.option);
    if (!rc && with_k)
        rc = fl_matrix_set_real(ctx, m, "KFREQ", k);
    if (rc) {
        fl_matrix_free(m);
        return NULL;
    }
    return m;
}

static int add_real(fl_ctx *ctx, job *j, const char *name, size_t ncols, const double *v, double k, bool with_k)
{
    fl_matrix *m = eom_matrix(ctx, j, name, FL_REAL, ncols, k, with_k);
    if (!m)
        return ctx->status ? ctx->status : FL_EXIT_NOMEM;
    memcpy(m->re, v, j->co.n * ncols * sizeof *v);
    return fl_matfile_add(ctx, j->out, m);
}

static int add_complex(fl_ctx *ctx, job *j, const char *name, size_t ncols, const double complex *v, double k)
{
    fl_matrix *m = eom_matrix(ctx, j, name, FL_COMPLEX, ncols, k, true);
    if (!m)
        return ctx->status ? ctx->status : FL_EXIT_NOMEM;
    memcpy(m->cx, v, j->co.n * ncols * sizeof *v);
    return fl_matfile_add(ctx, j->out, m);
}

/* ---------------------------------------------------------------------------------------------------- */
/* Aerodynamic file: the matrices at the flight Mach number                                              */

/* The requested k range [KMIN, KMAX] must lie within the tabulated one. */
static int check_k_range(fl_ctx *ctx, const job *j)
{
    const eom_setup *s = &j->setup;
    if (s->kmax < 0)
        return FL_EXIT_OK;
    double lo = j->kf[0], hi = j->kf[j->nk - 1];
    if (lo > s->kmin * (1 + 1e-9) + 1e-12 || hi < s->kmax * (1 - 1e-9))
        return fl_card_fail(ctx, s->optcard, lo > s->kmin ? 6 : 7, lo > s->kmin ? "KMIN" : "KMAX",
                            "the reduced frequencies of %s at Mach %g (%g to %g, %zu values) do not cover the range asked "
                            "for, %g to %g", j->opt->aero, j->cond.mach, lo, hi, j->nk, s->kmin, s->kmax);
    return FL_EXIT_OK;
}

static const char *sel_of(char *buf, size_t len, double mach, double k)
{
    snprintf(buf, len, "MACH=%.17g,KFREQ=%.17g", mach, k);
    return buf;
}

/* Option 1: QHH and the gust column from dublat-gaf. */
static int option1(fl_ctx *ctx, job *j)
{
    size_t n = j->co.n, nb = j->boxes ? j->boxes->nbox : 0;
    int rc;
    char sel[96];
    double *ng = NULL;
    if (!j->setup.penetration) {
        if (nb == 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: no CAERO1 boxes: option 1 without gust penetration forms C3 from "
                           "QHJ and the box normals of the deck", j->opt->deck);
        if (!(ng = fl_malloc(ctx, nb, sizeof *ng)))
            return FL_EXIT_NOMEM;
        eom_gust_normal(j->boxes, j->setup.gustdir, ng);
    }
    j->have_c3 = true;
    for (size_t ik = 0; ik < j->nk; ik++) {
        double k = j->kf[ik];
        fl_matrix *q;
        if ((rc = fl_matfile_need(ctx, j->aero, j->opt->aero, "QHH", sel_of(sel, sizeof sel, j->cond.mach, k), &q)) ||
            (rc = eom_check_coord_labels(ctx, j->opt->aero, j->opt->modal, &j->co, q, true)))
            goto out;
        for (size_t c = 0; c < n; c++)
            for (size_t r = 0; r < n; r++)
                j->qhh[ik * n * n + r + c * n] = fl_matrix_get(q, r, c);
        double complex *g = j->c3 + ik * n;
        if (!j->setup.penetration) {
            fl_matrix *qhj;
            if ((rc = fl_matfile_need(ctx, j->aero, j->opt->aero, "QHJ", sel, &qhj)) ||
                (rc = eom_check_coord_labels(ctx, j->opt->aero, j->opt->modal, &j->co, qhj, false)) || (rc = fl_aerobox_check_labels(ctx, j->opt->aero, j->opt->deck, j->boxes, qhj, false)))
                goto out;
            for (size_t r = 0; r < n; r++) {
                double complex s = 0;
                for (size_t i = 0; i < nb; i++)
                    s += fl_matrix_get(qhj, r, i) * ng[i];
                g[r] = j->cond.qbar * s;
            }
        } else {
            fl_matrix *qhg;
            double x0d = 0;
            if ((rc = fl_matfile_need(ctx, j->aero, j->opt->aero, "QHG", sel, &qhg)) ||
                (rc = eom_check_coord_labels(ctx, j->opt->aero, j->opt->modal, &j->co, qhg, false)))
                goto out;
            if (qhg->ncols != 2) {
                rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: QHG at k = %g has %zu columns, expected 2 (vertical, lateral)",
                             j->opt->aero, k, qhg->ncols);
                goto out;
            }
            fl_matrix_get_real(qhg, "GUSTX0", &x0d);
            /* dublat's phase is referenced at its GUSTX0; move it to the deck's GUST X0 */
            double complex sh = cexp(-I * 2.0 * k / j->cond.refc * (x0d - j->setup.x0));
            for (size_t r = 0; r < n; r++)
                g[r] = j->cond.qbar * fl_matrix_get(qhg, r, j->setup.gustdir == 'L' ? 1 : 0) * sh;
        }
    }
    rc = FL_EXIT_OK;
out:
    free(ng);
    return rc;
}

/* The LU of AJJ at (Mach, k), with its box order checked. */
static int factor_ajj(fl_ctx *ctx, job *j, double k, fl_lu *lu)
{
    char sel[96], what[96];
    fl_matrix *a;
    int rc;
    if ((rc = fl_matfile_need(ctx, j->aero, j->opt->aero, "AJJ", sel_of(sel, sizeof sel, j->cond.mach, k), &a)) ||
        (rc = fl_aerobox_check_labels(ctx, j->opt->aero, j->opt->deck, j->boxes, a, true)) || (rc = fl_aerobox_check_labels(ctx, j->opt->aero, j->opt->deck, j->boxes, a, false)))
        return rc;
    if (a->field != FL_COMPLEX || a->storage != FL_DENSE)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AJJ at k = %g is not a dense complex matrix", j->opt->aero, k);
    snprintf(what, sizeof what, "AJJ at M=%g k=%g", j->cond.mach, k);
    return fl_lu_factor_complex(ctx, lu, a->nrows, a->cx, what);
}

/* Option 2: QHH and the gust column from AJJ and the modes at the boxes. */
static int option2(fl_ctx *ctx, job *j)
{
    size_t n = j->co.n, nb = j->boxes->nbox;
    double complex *qhj = fl_malloc(ctx, n * nb, sizeof *qhj);
    double *ng = fl_malloc(ctx, nb, sizeof *ng);
    int rc = FL_EXIT_NOMEM;
    if (!qhj || !ng)
        goto out;
    eom_gust_normal(j->boxes, j->setup.gustdir, ng);
    j->have_c3 = true;
    fl_progress pr;
    fl_progress_start(&pr, ctx, "AIC");
    for (size_t ik = 0; ik < j->nk; ik++) {
        fl_progress_update(&pr, (double)ik, (double)j->nk);
        fl_lu lu = {0};
        double k = j->kf[ik];
        if ((rc = factor_ajj(ctx, j, k, &lu)))
            break;
        rc = eom_qhj_from_aic(ctx, &lu, j->boxes, &j->bm, qhj);
        fl_lu_free(&lu);
        if (rc)
            break;
        eom_qhh_from_qhj(n, nb, qhj, &j->bm, k, j->cond.refc, j->qhh + ik * n * n);
        eom_gust_from_qhj(n, j->boxes, qhj, ng, k, j->cond.refc, j->setup.x0, j->setup.penetration, j->c3 + ik * n);
        for (size_t r = 0; r < n; r++)
            j->c3[ik * n + r] *= j->cond.qbar;
    }
    fl_progress_end(&pr);
out:
    free(qhj);
    free(ng);
    return rc;
}

/* Option 3: quasi-steady matrices from AJJ(k = 0), indicial functions, the frequency-domain equivalent at the
 * k list and the lag-state form; all written here. */
static int option3(fl_ctx *ctx, job *j)
{
    size_t n = j->co.n, nb = j->boxes->nbox, nn = n * n;
    eom_setup *s = &j->setup;
    eom_cond *c = &j->cond;
    if (j->kf[0] != 0.0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: option 3 needs AJJ at k = 0 (Mach %g); the smallest k is %g",
                       j->opt->aero, c->mach, j->kf[0]);
    size_t ng = s->penetration ? nb : 1;
    size_t L = s->wagner.n, ns = n * (2 + L), Lg = s->kussner.n;
    double complex *qhj = fl_malloc(ctx, n * nb, sizeof *qhj);
    double *ngv = fl_malloc(ctx, nb, sizeof *ngv), *m4qs = fl_malloc(ctx, nn, sizeof *m4qs),
           *m5qs = fl_malloc(ctx, nn, sizeof *m5qs), *c3qs = fl_malloc(ctx, n * nb, sizeof *c3qs),
           *c3g = fl_calloc(ctx, n * ng, sizeof *c3g), *tau = fl_malloc(ctx, ng, sizeof *tau),
           *a = fl_malloc(ctx, ns * ns, sizeof *a), *b = fl_malloc(ctx, ns * ng, sizeof *b),
           *m4 = fl_malloc(ctx, nn, sizeof *m4), *m5 = fl_malloc(ctx, nn, sizeof *m5);
    double complex *qk = fl_malloc(ctx, nn, sizeof *qk), *ck = fl_malloc(ctx, n, sizeof *ck);
    int rc = FL_EXIT_NOMEM;
    fl_lu lu = {0};
    if (!qhj || !ngv || !m4qs || !m5qs || !c3qs || !c3g || !tau || !a || !b || !m4 || !m5 || !qk || !ck)
        goto out;
    if ((rc = factor_ajj(ctx, j, 0.0, &lu)) || (rc = eom_qhj_from_aic(ctx, &lu, j->boxes, &j->bm, qhj)))
        goto out;
    eom_gust_normal(j->boxes, s->gustdir, ngv);
    eom_quasi_steady(n, nb, qhj, &j->bm, ngv, c, m4qs, m5qs, c3qs);
    for (size_t i = 0; i < nb; i++) {
        size_t col = s->penetration ? i : 0;
        for (size_t r = 0; r < n; r++)
            c3g[r + col * n] += c3qs[r + i * n];
        if (s->penetration)
            tau[i] = (j->boxes->box[i].coll[0] - s->x0) / c->vel;
    }
    if (!s->penetration)
        tau[0] = 0.0;
    /* the convolution form's constant matrices */
    if ((rc = add_real(ctx, j, "M4QS", n, m4qs, 0, false)) || (rc = add_real(ctx, j, "M5QS", n, m5qs, 0, false)))
        goto out;
    fl_matrix *m = eom_matrix(ctx, j, "C3QS", FL_REAL, ng, 0, false);
    if (!m) {
        rc = FL_EXIT_NOMEM;
        goto out;
    }
    memcpy(m->re, c3g, n * ng * sizeof *c3g);
    for (size_t i = 0; i < ng && !rc; i++)
        rc = s->penetration ? fl_matrix_set_col_label(ctx, m, i, "box %lld", (long long)j->boxes->box[i].id)
                            : fl_matrix_set_col_label(ctx, m, i, "gust angle");
    if (rc) {
        fl_matrix_free(m);
        goto out;
    }
    if ((rc = fl_matfile_add(ctx, j->out, m)))
        goto out;
    fl_matrix *d = fl_matrix_new_dense(ctx, "GUSTDELAY", FL_REAL, ng, 1);
    if (!d) {
        rc = FL_EXIT_NOMEM;
        goto out;
    }
    memcpy(d->re, tau, ng * sizeof *tau);
    for (size_t i = 0; i < ng && !rc; i++)
        rc = s->penetration ? fl_matrix_set_row_label(ctx, d, i, "box %lld", (long long)j->boxes->box[i].id)
                            : fl_matrix_set_row_label(ctx, d, i, "gust angle");
    if (rc || (rc = fl_matrix_set_col_label(ctx, d, 0, "delay")) || (rc = fl_matrix_set_str(ctx, d, "UNITS", "s")) ||
        (rc = fl_matrix_set_real(ctx, d, "X0", s->x0))) {
        fl_matrix_free(d);
        goto out;
    }
    if ((rc = fl_matfile_add(ctx, j->out, d)))
        goto out;
    /* lag-state form */
    if ((rc = eom_lag_state(ctx, &j->co, m4qs, m5qs, c3g, ng, &s->wagner, c, a, b)))
        goto out;
    fl_matrix *am = fl_matrix_new_dense(ctx, "ASTATE", FL_REAL, ns, ns), *bm = fl_matrix_new_dense(ctx, "BSTATE", FL_REAL, ns, ng);
    if (!am || !bm) {
        fl_matrix_free(am);
        fl_matrix_free(bm);
        rc = FL_EXIT_NOMEM;
        goto out;
    }
    memcpy(am->re, a, ns * ns * sizeof *a);
    memcpy(bm->re, b, ns * ng * sizeof *b);
    for (size_t blk = 0; blk < 2 + L && !rc; blk++)
        for (size_t i = 0; i < n && !rc; i++) {
            /* state labels: "LABEL", "LABEL rate", "LABEL lag l" (allocated to size: labels are free text) */
            char *lab = blk == 0 ? fl_asprintf(ctx, "%s", j->co.label[i])
                      : blk == 1 ? fl_asprintf(ctx, "%s rate", j->co.label[i])
                                 : fl_asprintf(ctx, "%s lag %zu", j->co.label[i], blk - 1);
            size_t r = blk * n + i;
            if (!lab)
                rc = FL_EXIT_NOMEM;
            if (!rc)
                rc = fl_matrix_set_row_label(ctx, am, r, "%s", lab);
            if (!rc)
                rc = fl_matrix_set_col_label(ctx, am, r, "%s", lab);
            if (!rc)
                rc = fl_matrix_set_row_label(ctx, bm, r, "%s", lab);
            free(lab);
        }
    for (size_t i = 0; i < ng && !rc; i++)
        rc = s->penetration ? fl_matrix_set_col_label(ctx, bm, i, "box %lld", (long long)j->boxes->box[i].id)
                            : fl_matrix_set_col_label(ctx, bm, i, "gust angle");
    fl_matrix *mats[2] = {am, bm};
    for (int q = 0; q < 2; q++) {
        if (!rc) {
            fl_matrix *x = mats[q];
            rc = fl_matrix_set_real(ctx, x, "MACH", c->mach);
            if (!rc)
                rc = fl_matrix_set_real(ctx, x, "VEL", c->vel);
            if (!rc)
                rc = fl_matrix_set_real(ctx, x, "RHO", c->rho);
            if (!rc)
                rc = fl_matrix_set_real(ctx, x, "Q", c->qbar);
            if (!rc)
                rc = fl_matrix_set_real(ctx, x, "REFC", c->refc);
            if (!rc && j->setname)
                rc = fl_matrix_set_str(ctx, x, "SET", j->setname);
        }
        if (rc)
            fl_matrix_free(mats[q]);
        else
            rc = fl_matfile_add(ctx, j->out, mats[q]);
    }
    if (rc)
        goto out;
    /* Kussner filter */
    {
        double fa[EOM_MAXLAG * EOM_MAXLAG], fb[EOM_MAXLAG], fc[EOM_MAXLAG], fd;
        eom_kussner_filter(&s->kussner, c, fa, fb, fc, &fd);
        const char *nm[4] = {"KUSSA", "KUSSB", "KUSSC", "KUSSD"};
        size_t rows[4] = {Lg, Lg, 1, 1}, cols[4] = {Lg, 1, Lg, 1};
        const double *src[4] = {fa, fb, fc, &fd};
        for (int q = 0; q < 4 && !rc; q++) {
            fl_matrix *x = fl_matrix_new_dense(ctx, nm[q], FL_REAL, rows[q], cols[q]);
            if (!x) {
                rc = FL_EXIT_NOMEM;
                break;
            }
            memcpy(x->re, src[q], rows[q] * cols[q] * sizeof *x->re);
            if ((rc = fl_matrix_set_real(ctx, x, "VEL", c->vel)) || (rc = fl_matrix_set_real(ctx, x, "REFC", c->refc))) {
                fl_matrix_free(x);
                break;
            }
            rc = fl_matfile_add(ctx, j->out, x);
        }
        if (rc)
            goto out;
    }
    /* frequency-domain equivalent at the k list */
    free(j->kf);
    free(j->qhh);
    free(j->c3);
    j->kf = NULL;
    j->qhh = NULL;
    j->c3 = NULL;
    j->nk = 0;
    for (size_t ik = 0; ik < s->nk && !rc; ik++) {
        double k = s->klist[ik];
        eom_option3_at_k(n, j->boxes, m4qs, m5qs, c3qs, s, c, k, qk, m4, m5, ck);
        if ((rc = add_complex(ctx, j, "QHH", n, qk, k)) || (rc = add_real(ctx, j, "M4", n, m4, k, true)) ||
            (rc = add_real(ctx, j, "M5", n, m5, k, true)) || (rc = add_complex(ctx, j, "C3", 1, ck, k)))
            break;
    }
out:
    fl_lu_free(&lu);
    free(qhj);
    free(ngv);
    free(m4qs);
    free(m5qs);
    free(c3qs);
    free(c3g);
    free(tau);
    free(a);
    free(b);
    free(m4);
    free(m5);
    free(qk);
    free(ck);
    return rc;
}

/* Write QHH, M4, M5, C3 of options 1 and 2 at every tabulated k. M5 at k = 0 from the slope of Im QHH at the
 * smallest positive k (Im QHH(0) = 0). */
static int write_unsteady(fl_ctx *ctx, job *j)
{
    size_t n = j->co.n, nn = n * n;
    double *m4 = fl_malloc(ctx, nn, sizeof *m4), *m5 = fl_malloc(ctx, nn, sizeof *m5), *slope = NULL;
    int rc = FL_EXIT_NOMEM;
    if (!m4 || !m5)
        goto out;
    if (j->kf[0] == 0.0) {
        if (j->nk < 2 || !(j->kf[1] > 0)) {
            fl_warn(ctx, "%s: only k = 0 at Mach %g: M5 (aerodynamic damping) is zero", j->opt->aero, j->cond.mach);
        } else {
            if (!(slope = fl_malloc(ctx, nn, sizeof *slope)))
                goto out;
            for (size_t i = 0; i < nn; i++)
                slope[i] = (cimag(j->qhh[nn + i]) - cimag(j->qhh[i])) / j->kf[1];
        }
    }
    rc = FL_EXIT_OK;
    for (size_t ik = 0; ik < j->nk && !rc; ik++) {
        double k = j->kf[ik];
        double complex *q = j->qhh + ik * nn;
        if (k == 0.0)
            for (size_t i = 0; i < nn; i++)
                q[i] = creal(q[i]);   /* steady: real (any imaginary round-off of the AIC dropped) */
        eom_m4m5(n, q, k, &j->cond, slope, m4, m5);
        if ((rc = add_complex(ctx, j, "QHH", n, q, k)) || (rc = add_real(ctx, j, "M4", n, m4, k, true)) ||
            (rc = add_real(ctx, j, "M5", n, m5, k, true)))
            break;
        if (j->have_c3)
            rc = add_complex(ctx, j, "C3", 1, j->c3 + ik * n, k);
    }
out:
    free(m4);
    free(m5);
    free(slope);
    return rc;
}

/* The set (SYM/ANTI) and gust direction; the symmetry checks. */
static int resolve_set(fl_ctx *ctx, job *j)
{
    eom_setup *s = &j->setup;
    int64_t symxz = 0;
    bool have_sym = false;
    for (size_t i = 0; i < j->aero->nmats && !have_sym; i++)
        have_sym = fl_matrix_get_int(j->aero->mats[i], "SYMXZ", &symxz);
    if (s->set == EOM_SET_NONE && have_sym && symxz != 0)
        s->set = symxz > 0 ? EOM_SET_SYM : EOM_SET_ANTI;
    if (s->set != EOM_SET_NONE && have_sym && symxz != 0 && symxz != s->set)
        return fl_card_fail(ctx, s->optcard, 2, "SET", "%s requested but %s was computed with SYMXZ = %lld (%s)",
                            s->set > 0 ? "SYM" : "ANTI", j->opt->aero, (long long)symxz,
                            symxz > 0 ? "symmetric" : "antisymmetric");
    j->setname = s->set == EOM_SET_SYM ? "SYM" : s->set == EOM_SET_ANTI ? "ANTI" : NULL;
    if (!s->gustdir)
        s->gustdir = s->set == EOM_SET_ANTI ? 'L' : 'V';
    if (s->set == EOM_SET_SYM && s->gustdir == 'L')
        fl_warn(ctx, "a lateral gust on the symmetric set: its forces vanish on a symmetric airplane");
    if (s->set == EOM_SET_ANTI && s->gustdir == 'V')
        fl_warn(ctx, "a vertical gust on the antisymmetric set: its forces vanish on a symmetric airplane");
    if (s->set != EOM_SET_NONE && (!have_sym || symxz == 0)) {
        /* a full model: every mode must have the requested symmetry */
        if (!j->have_bm) {
            fl_warn(ctx, "%s: no modes at the boxes: the symmetry of the mode set is not checked", j->opt->modal);
            return FL_EXIT_OK;
        }
        return eom_check_symmetry(ctx, j->boxes, &j->bm, &j->co, s->set, j->opt->symtol);
    }
    return FL_EXIT_OK;
}

/* Rigid-body coordinates: their generalized masses must equal the airplane's mass and inertia from MGG. */
static int check_rigid_mass(fl_ctx *ctx, job *j)
{
    const fl_matrix *mgg = fl_matfile_find(j->modal, "MGG", NULL);
    const fl_matrix *phig = fl_matfile_find(j->modal, "PHIG", NULL);
    if (!j->setup.nrb)
        return FL_EXIT_OK;
    if (!mgg || !phig) {
        fl_warn(ctx, "%s: no MGG/PHIG: the generalized masses of the rigid-body coordinates are not checked", j->opt->modal);
        return FL_EXIT_OK;
    }
    size_t ng = mgg->nrows / 6;
    double *xg = fl_calloc(ctx, 3 * ng + 1, sizeof *xg);
    if (!xg)
        return FL_EXIT_NOMEM;
    int rc = FL_EXIT_OK;
    for (size_t g = 0; g < ng && !rc; g++) {
        int64_t gid;
        const char *l = mgg->row_labels ? mgg->row_labels[6 * g] : NULL;
        char gs[32] = "";
        if (l && !strncmp(l, "grid ", 5))
            sscanf(l + 5, "%31s", gs);
        if (!l || !fl_parse_int(gs, &gid)) {
            rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: MGG row %zu is labelled '%s', expected 'grid G T1'", j->opt->modal,
                         6 * g + 1, l ? l : "(none)");
            break;
        }
        const fl_grid *gr = fl_model_grid(j->model, gid);
        if (!gr) {
            fl_warn(ctx, "%s: grid %lld of MGG is not in the deck: the rigid-body masses are not checked", j->opt->modal,
                    (long long)gid);
            free(xg);
            return FL_EXIT_OK;
        }
        memcpy(xg + 3 * g, gr->xb, 3 * sizeof *xg);
    }
    static const int dof[6] = {0, 1, 2, 3, 4, 5};   /* surge..yaw -> T1 T2 T3 R1 R2 R3 of the aero axes */
    for (size_t r = 0; r < j->setup.nrb && !rc; r++) {
        const eom_rb *rb = &j->setup.rb[r];
        double x0[3], mr[36];
        fl_aerobox_point_to_basic(j->boxes, rb->x, x0);
        if ((rc = eom_rigid_mass(ctx, mgg, xg, x0, mr)))
            break;
        /* the aero axes' direction of this coordinate in basic */
        double e[3] = {0, 0, 0}, eb[3];
        e[dof[rb->type] % 3] = 1.0;
        fl_aerobox_vector_to_basic(j->boxes, e, eb);
        size_t off = rb->type >= 3 ? 3 : 0;
        double want = 0;
        for (int p = 0; p < 3; p++)
            for (int q = 0; q < 3; q++)
                want += eb[p] * mr[(off + (size_t)p) + 6 * (off + (size_t)q)] * eb[q];
        size_t i = 0;
        while (i < j->co.n && j->co.rbtype[i] != rb->type)
            i++;
        double got = j->co.mhh[i + i * j->co.n];
        if (fabs(got - want) > 1e-6 * fabs(want))
            rc = fl_card_fail(ctx, rb->card, 1, "MODE", "the generalized mass of %s (mode %lld) is %.10g but the "
                              "airplane's %s about (%g, %g, %g) from MGG is %.10g: is mode %lld a unit %s?",
                              j->co.label[i], (long long)rb->mode, got, off ? "moment of inertia" : "mass", rb->x[0],
                              rb->x[1], rb->x[2], want, (long long)rb->mode, j->co.label[i]);
        else
            fl_info(ctx, "%s: generalized mass %.10g = the airplane's %s from MGG", j->co.label[i], got,
                    off ? "moment of inertia" : "mass");
    }
    free(xg);
    return rc;
}

/* STABDER or STABDERM of the aerodynamic file at the flight Mach number (the first TRIM there), or NULL. */
static const fl_matrix *stab_table(const job *j, const char *name)
{
    for (size_t i = 0; i < j->aero->nmats; i++) {
        const fl_matrix *m = j->aero->mats[i];
        double mach;
        if (!strcmp(m->name, name) && fl_matrix_get_real(m, "MACH", &mach) && fabs(mach - j->cond.mach) <= 1e-6)
            return m;
    }
    return NULL;
}

/* One entry of a flexstab table by labels; false when absent. */
static bool stab_entry(const fl_matrix *m, const char *row, const char *col, double *v)
{
    long r = fl_matrix_find_row(m, row), c = fl_matrix_find_col(m, col);
    if (r < 0 || c < 0)
        return false;
    *v = creal(fl_matrix_get(m, (size_t)r, (size_t)c));
    return true;
}

/* Forward-speed aerodynamics of a SURGE coordinate (docs/eom.md 4.1): damping entries of the surge column of M2,
 * also written alone as SPEEDB. The Mach derivatives at trim come from the EOMSPD card or, for option 4, from
 * flexstab's STABDERM (trimmed by angle of attack: dC/dM = alpha0 dC_alpha/dM, alpha0 = CL0 / CL_alpha). */
static int speed_terms(fl_ctx *ctx, job *j)
{
    size_t n = j->co.n;
    long u = -1, p = -1;
    for (size_t i = 0; i < n; i++) {
        if (j->co.rbtype[i] == EOM_RB_SURGE)
            u = (long)i;
        if (j->co.rbtype[i] == EOM_RB_PITCH)
            p = (long)i;
    }
    const eom_setup *s = &j->setup;
    if (u < 0) {
        if (s->spdcard)
            fl_warn(ctx, "%s:%d: EOMSPD without a SURGE coordinate (EOMRB): ignored", s->spdcard->file, s->spdcard->line[0]);
        return FL_EXIT_OK;
    }
    int64_t symxz = 0;
    for (size_t i = 0; i < j->aero->nmats && !symxz; i++)
        fl_matrix_get_int(j->aero->mats[i], "SYMXZ", &symxz);
    double f = symxz ? 2.0 : 1.0;   /* REFS and flexstab's coefficients are of the complete airplane */
    const fl_matrix *sd = s->option == 4 ? stab_table(j, "STABDER") : NULL;
    const fl_matrix *sm = s->option == 4 ? stab_table(j, "STABDERM") : NULL;
    double refs = s->spd_refs, dcdm[3] = {0, 0, 0};
    if (!(refs > 0) && sd && !fl_matrix_get_real(sd, "REFS", &refs))
        refs = 0;
    double w = j->co.mhh[(size_t)u + (size_t)u * n] * s->grav;
    if (!(s->grav > 0))
        fl_warn(ctx, "no GRAV card: the lift of a speed change (2 W/V on plunge) is omitted");
    bool need_s = s->spd_cd > 0 || s->spd_given[0] || s->spd_given[1] || s->spd_given[2] || sm;
    if (need_s && !(refs > 0)) {
        if (!s->spdcard)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: STABDERM without STABDER REFS at Mach %g: give the reference area "
                           "on an EOMSPD card (REFS)", j->opt->aero, j->cond.mach);
        return fl_card_fail(ctx, s->spdcard, 2, "REFS", "the forward-speed forces need the reference area: give EOMSPD "
                            "REFS (or use flexstab's file, option 4, whose STABDER has REFS)");
    }
    double qs = j->cond.qbar * refs / f;
    if (sm && !(s->spd_given[0] && s->spd_given[1])) {
        double cla, cma, dcla, dcma, xref = 0, refc_fs = j->cond.refc;
        if (!sd || !stab_entry(sd, "CL", "ANGLEA", &cla) || !stab_entry(sd, "Cm", "ANGLEA", &cma) ||
            !stab_entry(sm, "CL", "ANGLEA", &dcla) || !stab_entry(sm, "Cm", "ANGLEA", &dcma) || !(fabs(cla) > 0))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: STABDERM/STABDER at Mach %g lack CL, Cm of ANGLEA: the Mach "
                           "derivatives of the speed mode cannot be formed", j->opt->aero, j->cond.mach);
        (void)cma;
        fl_matrix_get_real(sd, "XREF", &xref);
        fl_matrix_get_real(sd, "REFC", &refc_fs);
        double cl0 = f * w / (j->cond.qbar * refs), alpha0 = cl0 / cla;
        double xp = xref;
        for (size_t r = 0; r < s->nrb; r++)
            if (s->rb[r].type == EOM_RB_PITCH)
                xp = s->rb[r].x[0];
        double dcl = alpha0 * dcla;
        /* about the pitch coordinate's point, on eom's REFC: Cm_P = Cm_ref - (x_ref - x_P)/c CL */
        double dcm = (alpha0 * dcma - (xref - xp) / refc_fs * dcl) * refc_fs / j->cond.refc;
        if (!s->spd_given[0])
            dcdm[0] = dcl;
        if (!s->spd_given[1])
            dcdm[1] = dcm;
        fl_info(ctx, "%s: STABDERM at Mach %g: trim CL %g, alpha0 %g rad, dCL/dM %g, dCm/dM %g (about x = %g)",
                j->opt->aero, j->cond.mach, cl0, alpha0, dcl, dcm, xp);
    }
    for (int q = 0; q < 3; q++)
        if (s->spd_given[q])
            dcdm[q] = s->spd_dcdm[q];
    if (!s->spdcard || fl_card_blank(s->spdcard, 1))
        fl_info(ctx, "no drag coefficient given (EOMSPD CD): the drag of a speed change is zero");
    if (p < 0 && dcdm[1] != 0)
        fl_warn(ctx, "a pitching moment of speed (dCm/dM) without a PITCH coordinate: omitted");
    double *b = fl_calloc(ctx, n * n, sizeof *b), *k = fl_calloc(ctx, n * n, sizeof *k);
    int rc = FL_EXIT_NOMEM;
    if (b && k) {
        int nt = eom_speed_terms(&j->co, &j->cond, s->grav, qs, s->spd_cd, dcdm, b, k);
        for (size_t i = 0; i < n * n; i++) {
            j->co.bhh[i] += b[i];
            j->co.khh[i] += k[i];
        }
        fl_info(ctx, "%d forward-speed and lift-rotation terms in BHH, KHH (W %g, q S %g, CD %g, dC/dM %g %g %g)", nt, w,
                qs * f, s->spd_cd, dcdm[0], dcdm[1], dcdm[2]);
        if (!(rc = add_real(ctx, j, "SPEEDB", n, b, 0, false)))
            rc = add_real(ctx, j, "SPEEDK", n, k, 0, false);
    }
    free(b);
    free(k);
    return rc;
}

static int run(fl_ctx *ctx, const options *opt)
{
    job j = {.opt = opt};
    int rc;
    if ((rc = fl_deck_read(ctx, opt->deck, &j.deck)) || (rc = fl_model_read(ctx, j.deck, &j.model)) ||
        (rc = eom_setup_read(ctx, j.deck, j.model, &j.setup, &j.cond)))
        goto done;
    if (fl_deck_count(j.deck, "CAERO1") > 0) {
        if ((rc = fl_aerobox_build(ctx, j.deck, j.model, &j.boxes)))
            goto done;
    } else if (j.setup.option != 1) {
        rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: no CAERO1 card: option %d needs the doublet-lattice boxes", opt->deck,
                     j.setup.option);
        goto done;
    }
    if (!(j.out = fl_matfile_new(ctx, "eom", "eom", FL_VERSION, opt->argc, opt->argv))) {
        rc = ctx->status ? ctx->status : FL_EXIT_NOMEM;
        goto done;
    }
    if ((rc = fl_matfile_set_deck(ctx, j.out, opt->deck, j.deck->hash)))
        goto done;
    /* modal file */
    if ((rc = fl_matfile_read_upstream(ctx, opt->modal, NULL, j.deck->hash, j.out, &j.modal)))
        goto done;
    if ((rc = eom_check_modal_kind(ctx, j.modal, opt->modal)))
        goto done;
    memcpy(j.modal_hash, j.out->up[j.out->nup - 1].hash, FL_HASH_HEX);
    /* aero file */
    if ((rc = fl_matfile_read_upstream(ctx, opt->aero, NULL, j.deck->hash, j.out, &j.aero)) ||
        (rc = eom_check_aero_kind(ctx, j.aero, opt->aero, j.setup.option)))
        goto done;
    if ((rc = eom_coords_read(ctx, j.modal, opt->modal, j.deck, &j.setup, &j.co)))
        goto done;
    size_t n = j.co.n;
    /* provenance: a GAF file must come from this modal file (dublat --gaf records the modes file it read) */
    if (j.setup.option == 1) {
        bool found = false;
        for (size_t i = 0; i < j.aero->nup; i++)
            found |= !strcmp(j.aero->up[i].hash, j.modal_hash);
        if (!found) {
            if (ctx->strict) {
                rc = fl_fail(ctx, FL_EXIT_INPUT, "%s was not computed from the modes of %s (its upstream files do not "
                             "include it); refused with --strict", opt->aero, opt->modal);
                goto done;
            }
            fl_warn(ctx, "%s was not computed from the modes of %s (its upstream files do not include it): the "
                    "coordinates are matched by their labels only", opt->aero, opt->modal);
        }
    }
    if (j.boxes && (fl_matfile_find(j.modal, "PHIKD", NULL) || fl_matfile_find(j.modal, "PHIJ", NULL))) {
        if ((rc = eom_boxmodes_read(ctx, j.modal, opt->modal, j.boxes, &j.co, &j.bm)))
            goto done;
        j.have_bm = true;
        size_t nmoved = 0;
        if (j.setup.option != 1 &&
            (rc = eom_force_points(ctx, j.aero, opt->aero, j.cond.mach, j.boxes, &j.bm, &nmoved)))
            goto done;
        if (nmoved)
            fl_info(ctx, "%s: %zu boxes carry their force off the doublet line (SKJ): their work displacement is taken "
                    "there (WC + SC (x_f - x_coll))", opt->aero, nmoved);
    } else if (j.setup.option != 1) {
        rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: no modes at the boxes (PHIKD/PHIKC/PHIKS or PHIJ): option %d needs them",
                     opt->modal, j.setup.option);
        goto done;
    }
    if ((rc = resolve_set(ctx, &j)) || (rc = check_rigid_mass(ctx, &j)))
        goto done;
    /* structural matrices */
    if (j.setup.have_damp)
        eom_damping(&j.setup.damp, n, j.co.freq, j.co.mhh, j.co.bhh);
    if (j.setup.grav > 0) {
        int nt = eom_gravity(&j.co, j.setup.grav, j.co.khh);
        fl_info(ctx, "%d gravity term%s (GRAV g = %g)", nt, nt == 1 ? "" : "s", j.setup.grav);
    } else {
        for (size_t i = 0; i < n; i++)
            if (j.co.rbtype[i] == EOM_RB_ROLL || (j.co.rbtype[i] == EOM_RB_PITCH && j.setup.set == EOM_SET_SYM)) {
                bool trans = false;
                for (size_t q = 0; q < n; q++)
                    trans |= j.co.rbtype[q] == EOM_RB_SURGE || j.co.rbtype[q] == EOM_RB_SIDE;
                if (trans)
                    fl_warn(ctx, "no GRAV card: the gravity terms of the rigid-body coordinates are omitted");
                break;
            }
    }
    if ((rc = speed_terms(ctx, &j)))
        goto done;
    if ((rc = add_real(ctx, &j, "KHH", n, j.co.khh, 0, false)) || (rc = add_real(ctx, &j, "BHH", n, j.co.bhh, 0, false)) ||
        (rc = add_real(ctx, &j, "MHH", n, j.co.mhh, 0, false)))
        goto done;
    {
        /* coordinate types and frequencies (for downstream programs and people) */
        double *ct = fl_calloc(ctx, 2 * n, sizeof *ct);
        if (!ct) {
            rc = FL_EXIT_NOMEM;
            goto done;
        }
        for (size_t i = 0; i < n; i++) {
            ct[i] = j.co.type[i];
            ct[i + n] = j.co.freq[i];
        }
        fl_matrix *m = eom_matrix(ctx, &j, "COORDS", FL_REAL, 2, 0, false);
        if (!m) {
            free(ct);
            rc = FL_EXIT_NOMEM;
            goto done;
        }
        memcpy(m->re, ct, 2 * n * sizeof *ct);
        free(ct);
        if ((rc = fl_matrix_set_col_label(ctx, m, 0, "TYPE")) || (rc = fl_matrix_set_col_label(ctx, m, 1, "HZ")) ||
            (rc = fl_matrix_set_str(ctx, m, "CODES", "0 elastic, 1 rigid body, 2 control surface, 3 polynomial")) ||
            (rc = fl_matfile_add(ctx, j.out, m)))
            goto done;
    }
    /* aerodynamic matrices */
    if ((rc = eom_aero_klist(ctx, j.aero, opt->aero, j.setup.option == 1 ? "QHH" : "AJJ", &j.cond, &j.kf, &j.nk)) ||
        (rc = check_k_range(ctx, &j)))
        goto done;
    if (!(j.qhh = fl_calloc(ctx, j.nk * n * n, sizeof *j.qhh)) || !(j.c3 = fl_calloc(ctx, j.nk * n, sizeof *j.c3))) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    if (j.setup.option == 1)
        rc = option1(ctx, &j);
    else if (j.setup.option == 2)
        rc = option2(ctx, &j);
    else
        rc = option3(ctx, &j);
    if (rc)
        goto done;
    if (j.setup.option < 3 && (rc = write_unsteady(ctx, &j)))
        goto done;
    fl_info(ctx, "option %d, %zu coordinates, Mach %g, V %g, rho %g, q %g, %zu reduced frequencies", j.setup.option, n,
            j.cond.mach, j.cond.vel, j.cond.rho, j.cond.qbar, j.setup.option >= 3 ? j.setup.nk : j.nk);
    rc = fl_matfile_write(ctx, j.out, opt->common.output);
done:
    job_free(&j);
    return rc;
}

static int parse_options(fl_ctx *ctx, options *opt, int argc, char **argv)
{
    static const struct option longopts[] = {FL_COMMON_LONG, {"symmetry-tol", required_argument, NULL, OPT_SYMTOL},
                                             {NULL, 0, NULL, 0}};
    int c;
    opt->argc = argc;
    opt->argv = argv;
    opt->symtol = 1e-6;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":" FL_COMMON_SHORT, longopts, NULL)) != -1) {
        if (fl_common_option(ctx, c, optarg, &opt->common, help_text))
            continue;
        if (c == OPT_SYMTOL) {
            char *end;
            opt->symtol = strtod(optarg, &end);
            if (end == optarg || *end || !(opt->symtol > 0) || !isfinite(opt->symtol))
                return fl_fail(ctx, FL_EXIT_USAGE, "--symmetry-tol: expected a positive number, got '%s'", optarg);
            continue;
        }
        if (c == ':')
            return fl_usage_error(ctx, "option requires an argument");
        return fl_usage_error(ctx, "unknown option");
    }
    if (opt->common.help || opt->common.version)
        return FL_EXIT_OK;
    if (argc - optind != 3)
        return fl_fail(ctx, FL_EXIT_USAGE, "expected DECK INTERP.flm AERO.flm (%d operand%s given; see eom --help)",
                       argc - optind, argc - optind == 1 ? "" : "s");
    opt->deck = argv[optind];
    opt->modal = argv[optind + 1];
    opt->aero = argv[optind + 2];
    if (!opt->common.output)
        return fl_fail(ctx, FL_EXIT_USAGE, "no output file: give -o FILE");
    return FL_EXIT_OK;
}

int main(int argc, char **argv)
{
    fl_ctx ctx;
    options opt = {0};
    fl_ctx_init(&ctx, "eom");
    int rc = parse_options(&ctx, &opt, argc, argv);
    if (rc == FL_EXIT_OK && !opt.common.help && !opt.common.version)
        rc = run(&ctx, &opt);
    fl_ctx_done(&ctx);
    return rc;
}
