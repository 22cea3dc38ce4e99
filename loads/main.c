/*
 * loads - load equations by the summation of forces: AVD, PLDS, NPLDS, VBMT (DYLOFLEX's LOADS, issue #9)
 *
 * Reads the deck (load cards, grids, boxes), the modal file of interp (PHIG, MGG, modes at the boxes) and,
 * for aerodynamic loads, the AIC file of dublat and the equations of motion of eom; writes the load
 * equations LOAD = LM1 q + LM2 q' + LM3 q'' + LM4 q + LM5 q' + LC3 alpha_g (kind "loads", docs/loads.md).
 */
#include "fl.h"
#include "loads.h"

#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct options {
    fl_common_opts common;
    const char *deck;          /* bulk-data deck (first operand)                                      */
    const char *modal;         /* interp (or modes) file (second operand)                             */
    const char *aero;          /* dublat AIC file (third operand) or NULL                              */
    const char *eom;           /* equations of motion (fourth operand) or NULL                        */
    double balance_tol;        /* --balance-tol: relative tolerance of the generalized-force balance  */
    int argc;
    char **argv;
} options;

static const char help_text[] =
    "Usage: loads [options] DECK INTERP.flm [AERO.flm EOM.flm] -o LOADS.flm\n"
    "\n"
    "Forms the load equations by the summation of forces, in the form of the equations of motion:\n"
    "  LOAD = LM1 q + LM2 q' + LM3 q'' + LM4 q + LM5 q' + LC3 alpha_g   (per reduced frequency)\n"
    "AVD (AVDPNT: displacements, velocities, accelerations at grids or boxes), PLDS and NPLDS (aerodynamic and\n"
    "net panel loads of boxes), VBMT (MONPNT1 + MONCUT: shear, bending moment, torsion at load stations about\n"
    "any axis). INTERP.flm: interp's modal file. AERO.flm: dublat's AIC file (AJJ at the k of EOM.flm); EOM.flm:\n"
    "eom's equations (flight condition, coordinates, reduced frequencies). Without them only the structural\n"
    "matrices LM1..LM3 are written. The load list goes to stdout.\n"
    "\n"
    "      --balance-tol T   relative tolerance of the check that the box forces reproduce the equations'\n"
    "                        generalized forces QHH and C3 (default 1e-6)\n";

enum { OPT_BALTOL = FL_OPT_PROGRAM_BASE };

/* ---------------------------------------------------------------------------------------------------- */

typedef struct kres {
    double k;
    double *lm4, *lm5;           /* nl x n (lm5 NULL at k = 0 when it cannot be formed)            */
    double complex *lc3;         /* nl                                                             */
} kres;

typedef struct job {
    const options *opt;
    fl_deck *deck;
    fl_model *fm;
    fl_aerobox_set *boxes;
    fl_matfile *modal, *aero, *eom, *out;
    loads_model m;
    loads_defs d;
    loads_flight fc;
    bool have_fc;
    double *lm1, *lm2, *lm3;
    kres *kr;
    size_t nk;
    /* option 3: constant matrices */
    double *lm4qs, *lm5qs;
    double complex *lc3qs;
    size_t nc3qs;
    const fl_matrix *gustdelay;
} job;

static void job_free(job *j)
{
    for (size_t i = 0; i < j->nk; i++) {
        free(j->kr[i].lm4);
        free(j->kr[i].lm5);
        free(j->kr[i].lc3);
    }
    free(j->kr);
    free(j->lm1);
    free(j->lm2);
    free(j->lm3);
    free(j->lm4qs);
    free(j->lm5qs);
    free(j->lc3qs);
    loads_defs_free(&j->d);
    loads_model_free(&j->m);
    fl_matfile_free(j->modal);
    fl_matfile_free(j->aero);
    fl_matfile_free(j->eom);
    fl_matfile_free(j->out);
    fl_aerobox_free(j->boxes);
    fl_model_free(j->fm);
    fl_deck_free(j->deck);
}

static double maxabs_c(const double complex *a, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, cabs(a[i]));
    return m;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Equations of motion: flight condition and coordinates                                                 */

/* Reduced frequencies of the equations at the flight Mach number (those of M4 or QHH), sorted. */
static int eom_klist(fl_ctx *ctx, job *j, double **kout, size_t *nk)
{
    size_t cap = 0, n = 0;
    double *k = NULL;
    for (size_t i = 0; i < j->eom->nmats; i++) {
        const fl_matrix *a = j->eom->mats[i];
        double kk, mk;
        if ((strcmp(a->name, "M4") && strcmp(a->name, "QHH")) || !fl_matrix_get_real(a, "KFREQ", &kk) ||
            !fl_matrix_get_real(a, "MACH", &mk) || fabs(mk - j->fc.mach) > 1e-9 * fmax(1, fabs(mk)))
            continue;
        bool dup = false;
        for (size_t q = 0; q < n; q++)
            dup |= fabs(k[q] - kk) <= 1e-9 * fmax(kk, 1e-12);
        if (dup)
            continue;
        if (fl_grow(ctx, (void **)&k, &cap, n + 1, sizeof *k)) {
            free(k);
            return FL_EXIT_NOMEM;
        }
        k[n++] = kk;
    }
    for (size_t a = 1; a < n; a++)
        for (size_t b = a; b > 0 && k[b - 1] > k[b]; b--) {
            double t = k[b];
            k[b] = k[b - 1];
            k[b - 1] = t;
        }
    if (!n) {
        free(k);
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no M4 or QHH at MACH = %g", j->opt->eom, j->fc.mach);
    }
    *kout = k;
    *nk = n;
    return FL_EXIT_OK;
}

static char *sel_mk(fl_ctx *ctx, double mach, double k) { return fl_asprintf(ctx, "MACH=%.17g,KFREQ=%.17g", mach, k); }

/* AJJ of the aerodynamic file at (mach, k), dense complex (owned copy). */
static int get_ajj(fl_ctx *ctx, job *j, double k, double complex **out)
{
    char *sel = sel_mk(ctx, j->fc.mach, k);
    if (!sel)
        return FL_EXIT_NOMEM;
    const fl_matrix *a = fl_matfile_find(j->aero, "AJJ", sel);
    free(sel);
    if (!a)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no AJJ at MACH = %g, KFREQ = %g (the loads need the AIC at every "
                       "reduced frequency of the equations: run dublat without --gaf, or with --gaf --aic)", j->opt->aero,
                       j->fc.mach, k);
    size_t nb = j->m.nbox;
    if (a->nrows != nb || a->ncols != nb)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AJJ is %zu x %zu but the deck has %zu boxes", j->opt->aero, a->nrows,
                       a->ncols, nb);
    /* the same count of other boxes: the labels say so (dublat labels AJJ's rows and columns "box ID") */
    int rc;
    if (j->m.boxes && ((rc = fl_aerobox_check_labels(ctx, j->opt->aero, j->opt->deck, j->m.boxes, a, true)) ||
                       (rc = fl_aerobox_check_labels(ctx, j->opt->aero, j->opt->deck, j->m.boxes, a, false))))
        return rc;
    double complex *d = fl_malloc(ctx, nb * nb, sizeof *d);
    if (!d)
        return FL_EXIT_NOMEM;
    for (size_t c = 0; c < nb; c++)
        for (size_t r = 0; r < nb; r++)
            d[r + c * nb] = fl_matrix_get(a, r, c);
    *out = d;
    return FL_EXIT_OK;
}

/* Gust normalwash columns: one column (n_j . e_g with the penetration phase), or per box (diag) when
 * perbox. */
static void gust_columns(const job *j, const loads_gust *g, double omega, bool perbox, double complex *col)
{
    size_t nb = j->m.nbox;
    const int q = g->dir == 'L' ? 1 : 2;
    for (size_t b = 0; b < nb; b++) {
        const fl_aerobox *bx = &j->m.boxes->box[b];
        double complex ph = g->penetration && !perbox ? cexp(-I * omega * (bx->coll[0] - g->x0) / j->fc.vel) : 1.0;
        if (perbox) {
            for (size_t r = 0; r < nb; r++)
                col[r + b * nb] = r == b ? bx->normal[q] : 0;
        } else {
            col[b] = bx->normal[q] * ph;
        }
    }
}

/* The balance: PHIKD^T F / qbar against the equations' QHH (or -(M4 + i omega M5)/qbar) and C3. */
static int balance(fl_ctx *ctx, job *j, double k, const double complex *gen, const double complex *gc3)
{
    size_t n = j->m.n;
    double omega = 2 * k * j->fc.vel / j->fc.refc;
    char *sel = sel_mk(ctx, j->fc.mach, k);
    if (!sel)
        return FL_EXIT_NOMEM;
    const fl_matrix *q = fl_matfile_find(j->eom, "QHH", sel), *m4 = fl_matfile_find(j->eom, "M4", sel),
                    *m5 = fl_matfile_find(j->eom, "M5", sel), *c3 = fl_matfile_find(j->eom, "C3", sel);
    free(sel);
    double complex *ref = fl_malloc(ctx, n * n, sizeof *ref);
    if (!ref)
        return FL_EXIT_NOMEM;
    bool have = false;
    if (q && q->nrows == n && q->ncols == n) {
        for (size_t a = 0; a < n * n; a++)
            ref[a] = fl_matrix_get(q, a % n, a / n);
        have = true;
    } else if (m4 && m4->nrows == n && (m5 || omega == 0)) {
        for (size_t a = 0; a < n * n; a++)
            ref[a] = -(creal(fl_matrix_get(m4, a % n, a / n)) +
                       (m5 ? I * omega * creal(fl_matrix_get(m5, a % n, a / n)) : 0)) / j->fc.qbar;
        have = true;
    }
    int rc = FL_EXIT_OK;
    if (have && k > 0) {   /* at k = 0 eom drops the imaginary round-off of QHH: compare the real parts */
        double big = maxabs_c(ref, n * n), err = 0;
        for (size_t a = 0; a < n * n; a++)
            err = fmax(err, cabs(gen[a] - ref[a]));
        fl_debug(ctx, "k = %g: box forces reproduce QHH to %.2e (relative)", k, err / fmax(big, 1e-300));
        if (err > j->opt->balance_tol * big)
            rc = fl_fail(ctx, FL_EXIT_INPUT, "inconsistent aerodynamics: at k = %g the box forces of %s give generalized "
                         "forces that differ from the QHH of %s by %.3e of its largest term (tolerance %g): the AIC, the "
                         "modes at the boxes and the equations must come from the same deck and modal file", k,
                         j->opt->aero, j->opt->eom, err / fmax(big, 1e-300), j->opt->balance_tol);
    } else if (have) {
        double big = 0, err = 0;
        for (size_t a = 0; a < n * n; a++) {
            big = fmax(big, fabs(creal(ref[a])));
            err = fmax(err, fabs(creal(gen[a] - ref[a])));
        }
        if (err > j->opt->balance_tol * big)
            rc = fl_fail(ctx, FL_EXIT_INPUT, "inconsistent aerodynamics: at k = 0 the box forces of %s give generalized "
                         "forces that differ from QHH of %s by %.3e of its largest term", j->opt->aero, j->opt->eom,
                         err / fmax(big, 1e-300));
    }
    if (!rc && c3 && gc3 && c3->nrows == n) {
        for (size_t a = 0; a < n; a++)
            ref[a] = fl_matrix_get(c3, a, 0);
        double big = maxabs_c(ref, n), err = 0;
        for (size_t a = 0; a < n; a++)
            err = fmax(err, cabs(j->fc.qbar * gc3[a] - ref[a]));
        fl_debug(ctx, "k = %g: box gust forces reproduce C3 to %.2e (relative)", k, err / fmax(big, 1e-300));
        if (err > j->opt->balance_tol * big)
            rc = fl_fail(ctx, FL_EXIT_INPUT, "inconsistent gust: at k = %g the gust box forces give a generalized force "
                         "that differs from C3 of %s by %.3e of its largest term (penetration, gust direction or X0 "
                         "differ from eom's?)", k, j->opt->eom, err / fmax(big, 1e-300));
    }
    free(ref);
    return rc;
}

/* Fully unsteady (eom options 1 and 2): the AIC at every k. */
static int aero_unsteady(fl_ctx *ctx, job *j, const double *klist, size_t nk, const loads_gust *g)
{
    size_t nl = j->d.nrow, n = j->m.n, nb = j->m.nbox, nc = n + 1;
    double complex *f = fl_malloc(ctx, nb * nc, sizeof *f), *rows = fl_malloc(ctx, nl * nc, sizeof *rows),
                   *gen = fl_malloc(ctx, n * nc, sizeof *gen), *gcol = fl_malloc(ctx, nb, sizeof *gcol);
    if (!f || !rows || !gen || !gcol) {
        free(f);
        free(rows);
        free(gen);
        free(gcol);
        return FL_EXIT_NOMEM;
    }
    int rc = FL_EXIT_OK;
    fl_progress pr;
    fl_progress_start(&pr, ctx, "aerodynamic loads");
    for (size_t ik = 0; ik < nk && !rc; ik++) {
        double k = klist[ik], omega = 2 * k * j->fc.vel / j->fc.refc;
        double complex *ajj = NULL;
        char what[64];
        snprintf(what, sizeof what, "AJJ at MACH = %g, KFREQ = %g", j->fc.mach, k);
        if ((rc = get_ajj(ctx, j, k, &ajj)))
            break;
        gust_columns(j, g, omega, false, gcol);
        rc = loads_box_forces(ctx, &j->m, ajj, k, j->fc.refc, j->fc.qbar, gcol, 1, f, what);
        free(ajj);
        if (rc)
            break;
        loads_aero_rows(&j->m, &j->d, f, nc, rows);
        loads_generalized(&j->m, f, nc, j->fc.qbar, gen);
        if ((rc = balance(ctx, j, k, gen, &gen[n * n])))
            break;
        kres *r = &j->kr[ik];
        r->k = k;
        if (!(r->lm4 = fl_malloc(ctx, nl * n, sizeof *r->lm4)) || !(r->lm5 = fl_malloc(ctx, nl * n, sizeof *r->lm5)) ||
            !(r->lc3 = fl_malloc(ctx, nl, sizeof *r->lc3))) {
            rc = FL_EXIT_NOMEM;
            break;
        }
        for (size_t a = 0; a < nl * n; a++) {
            r->lm4[a] = creal(rows[a]);
            r->lm5[a] = omega > 0 ? cimag(rows[a]) / omega : 0;
        }
        for (size_t a = 0; a < nl; a++)
            r->lc3[a] = rows[nl * n + a];
        if (omega == 0) {   /* filled below from the first k > 0 (eom's rule) */
            free(r->lm5);
            r->lm5 = NULL;
        }
        fl_progress_update(&pr, (double)(ik + 1), (double)nk);
    }
    fl_progress_end(&pr);
    free(f);
    free(rows);
    free(gen);
    free(gcol);
    if (rc)
        return rc;
    /* k = 0: LM5 as the slope Im LA(k1) / omega1 of the first k1 > 0 (the same rule as eom) */
    for (size_t ik = 0; ik < nk; ik++) {
        if (j->kr[ik].lm5)
            continue;
        size_t q = 0;
        while (q < nk && j->kr[q].k <= 0)
            q++;
        if (q == nk) {
            fl_warn(ctx, "k = 0 is the only reduced frequency: LM5 cannot be formed and is omitted");
            continue;
        }
        if (!(j->kr[ik].lm5 = fl_malloc(ctx, nl * n, sizeof(double))))
            return FL_EXIT_NOMEM;
        memcpy(j->kr[ik].lm5, j->kr[q].lm5, nl * n * sizeof(double));
    }
    return FL_EXIT_OK;
}

/* Quasi-steady (eom option 3): the steady AIC, constant matrices and their frequency-domain equivalent. */
static int aero_quasisteady(fl_ctx *ctx, job *j, const double *klist, size_t nk, const loads_gust *g)
{
    size_t nl = j->d.nrow, n = j->m.n, nb = j->m.nbox;
    size_t ngc = g->penetration ? nb : 1, nc = 2 * n + ngc;
    loads_indicial wag, kus;
    int rc = loads_read_indicial(ctx, j->deck, &wag, &kus);
    if (rc)
        return rc;
    double complex *ajj = NULL;
    if ((rc = get_ajj(ctx, j, 0.0, &ajj)))
        return rc;
    double complex *f = fl_malloc(ctx, nb * nc, sizeof *f), *rows = fl_malloc(ctx, nl * nc, sizeof *rows),
                   *gen = fl_malloc(ctx, n * nc, sizeof *gen), *gcol = fl_malloc(ctx, nb * (n + ngc), sizeof *gcol);
    if (!f || !rows || !gen || !gcol) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    /* extra normalwash columns: -ZC / V (velocity), then the gust */
    for (size_t c = 0; c < n; c++)
        for (size_t b = 0; b < nb; b++)
            gcol[b + c * nb] = -j->m.phikc[b + c * nb] / j->fc.vel;
    if (g->penetration) {
        gust_columns(j, g, 0, true, &gcol[n * nb]);
    } else {
        gust_columns(j, g, 0, false, &gcol[n * nb]);
    }
    if ((rc = loads_box_forces(ctx, &j->m, ajj, 0.0, j->fc.refc, j->fc.qbar, gcol, n + ngc, f, "AJJ at k = 0")))
        goto done;
    loads_aero_rows(&j->m, &j->d, f, nc, rows);
    loads_generalized(&j->m, f, nc, j->fc.qbar, gen);
    /* balance with eom's constant matrices: M4QS = -gen(SC part) qbar, M5QS = -gen(ZC part) qbar, C3QS */
    const char *nm[3] = {"M4QS", "M5QS", "C3QS"};
    for (int t = 0; t < 3; t++) {
        const fl_matrix *a = fl_matfile_find(j->eom, nm[t], NULL);
        size_t ncol = t < 2 ? n : ngc;
        if (!a)
            continue;
        if (a->nrows != n || a->ncols != ncol) {
            rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: %s is %zu x %zu, expected %zu x %zu (gust penetration as in the deck?)",
                         j->opt->eom, nm[t], a->nrows, a->ncols, n, ncol);
            goto done;
        }
        double big = 0, err = 0, sg = t < 2 ? -1 : 1;
        for (size_t c = 0; c < ncol; c++)
            for (size_t r = 0; r < n; r++) {
                double complex v = fl_matrix_get(a, r, c), mine = sg * j->fc.qbar * gen[r + (t * n + c) * n];
                big = fmax(big, cabs(v));
                err = fmax(err, cabs(v - mine));
            }
        if (err > j->opt->balance_tol * big) {
            rc = fl_fail(ctx, FL_EXIT_INPUT, "inconsistent aerodynamics: the steady box forces give a %s that differs "
                         "from %s's by %.3e of its largest term", nm[t], j->opt->eom, err / fmax(big, 1e-300));
            goto done;
        }
    }
    if (!(j->lm4qs = fl_malloc(ctx, nl * n, sizeof *j->lm4qs)) || !(j->lm5qs = fl_malloc(ctx, nl * n, sizeof *j->lm5qs)) ||
        !(j->lc3qs = fl_malloc(ctx, nl * ngc, sizeof *j->lc3qs))) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    j->nc3qs = ngc;
    for (size_t a = 0; a < nl * n; a++) {
        j->lm4qs[a] = creal(rows[a]);
        j->lm5qs[a] = creal(rows[nl * n + a]);
    }
    for (size_t a = 0; a < nl * ngc; a++)
        j->lc3qs[a] = creal(rows[2 * nl * n + a]);
    const fl_matrix *gd = NULL;
    if (g->penetration) {
        gd = fl_matfile_find(j->eom, "GUSTDELAY", NULL);
        if (gd && gd->nrows != nb) {
            rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: GUSTDELAY has %zu rows, expected %zu boxes", j->opt->eom, gd->nrows, nb);
            goto done;
        }
        j->gustdelay = gd;
    }
    double sab = 0;
    for (size_t i = 0; i < wag.n; i++)
        sab += wag.a[i] / wag.b[i];
    for (size_t ik = 0; ik < nk; ik++) {
        double k = klist[ik], omega = 2 * k * j->fc.vel / j->fc.refc;
        kres *r = &j->kr[ik];
        r->k = k;
        if (!(r->lm4 = fl_malloc(ctx, nl * n, sizeof *r->lm4)) || !(r->lm5 = fl_malloc(ctx, nl * n, sizeof *r->lm5)) ||
            !(r->lc3 = fl_malloc(ctx, nl, sizeof *r->lc3))) {
            rc = FL_EXIT_NOMEM;
            goto done;
        }
        double complex w = loads_indicial_freq(&wag, k), kk = loads_indicial_freq(&kus, k);
        for (size_t a = 0; a < nl * n; a++) {
            double complex la = w * (j->lm4qs[a] + I * omega * j->lm5qs[a]);
            r->lm4[a] = creal(la);
            r->lm5[a] = omega > 0 ? cimag(la) / omega
                                  : wag.a0 * j->lm5qs[a] - (j->fc.refc / (2 * j->fc.vel)) * sab * j->lm4qs[a];
        }
        double complex *ph = fl_malloc(ctx, ngc, sizeof *ph), *gq = fl_malloc(ctx, n * (n + 1), sizeof *gq);
        if (!ph || !gq) {
            free(ph);
            free(gq);
            rc = FL_EXIT_NOMEM;
            goto done;
        }
        for (size_t b = 0; b < ngc; b++) {
            double tau = 0;
            if (g->penetration)
                tau = gd ? creal(fl_matrix_get(gd, b, 0)) : (j->m.boxes->box[b].coll[0] - g->x0) / j->fc.vel;
            ph[b] = cexp(-I * omega * tau);
        }
        for (size_t l = 0; l < nl; l++) {
            double complex s = 0;
            for (size_t b = 0; b < ngc; b++)
                s += j->lc3qs[l + b * nl] * ph[b];
            r->lc3[l] = kk * s;
        }
        /* the same frequency-domain equivalent on the generalized forces, against eom's QHH(k) and C3(k) */
        for (size_t a = 0; a < n * n; a++)
            gq[a] = w * (creal(gen[a]) + I * omega * creal(gen[n * n + a]));
        for (size_t h = 0; h < n; h++) {
            double complex s = 0;
            for (size_t b = 0; b < ngc; b++)
                s += creal(gen[h + (2 * n + b) * n]) * ph[b];
            gq[n * n + h] = kk * s;
        }
        rc = balance(ctx, j, k, gq, &gq[n * n]);
        free(ph);
        free(gq);
        if (rc)
            goto done;
    }
done:
    free(ajj);
    free(f);
    free(rows);
    free(gen);
    free(gcol);
    return rc;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Output                                                                                                */

static int put_attrs(fl_ctx *ctx, const job *j, fl_matrix *a, const double *k)
{
    int rc = FL_EXIT_OK;
    if (j->have_fc) {
        if ((rc = fl_matrix_set_real(ctx, a, "MACH", j->fc.mach)) || (rc = fl_matrix_set_real(ctx, a, "VEL", j->fc.vel)) ||
            (rc = fl_matrix_set_real(ctx, a, "RHO", j->fc.rho)) || (rc = fl_matrix_set_real(ctx, a, "Q", j->fc.qbar)) ||
            (rc = fl_matrix_set_real(ctx, a, "REFC", j->fc.refc)) || (rc = fl_matrix_set_int(ctx, a, "OPTION", j->fc.option)))
            return rc;
        if (j->fc.set && (rc = fl_matrix_set_str(ctx, a, "SET", j->fc.set)))
            return rc;
    }
    if (k)
        rc = fl_matrix_set_real(ctx, a, "KFREQ", *k);
    return rc;
}

static int add_matrix(fl_ctx *ctx, job *j, const char *name, fl_field fd, size_t ncol, const double *re,
                      const double complex *cx, const double *k, const char *col0)
{
    size_t nl = j->d.nrow;
    fl_matrix *a = fl_matrix_new_dense(ctx, name, fd, nl, ncol);
    if (!a)
        return FL_EXIT_NOMEM;
    int rc = FL_EXIT_OK;
    for (size_t c = 0; c < ncol; c++)
        for (size_t r = 0; r < nl; r++)
            fl_matrix_set(a, r, c, re ? re[r + c * nl] : cx[r + c * nl]);
    for (size_t r = 0; r < nl && !rc; r++)
        rc = fl_matrix_set_row_label(ctx, a, r, "%s", j->d.row[r].label);
    for (size_t c = 0; c < ncol && !rc; c++) {
        if (col0 && ncol == 1)
            rc = fl_matrix_set_col_label(ctx, a, c, "%s", col0);
        else if (col0)
            rc = fl_matrix_set_col_label(ctx, a, c, "box %lld", (long long)j->m.boxes->box[c].id);
        else
            rc = fl_matrix_set_col_label(ctx, a, c, "%s", j->m.coord[c]);
    }
    if (!rc)
        rc = put_attrs(ctx, j, a, k);
    if (rc) {
        fl_matrix_free(a);
        return rc;
    }
    return fl_matfile_add(ctx, j->out, a);
}

static void units_text(const loads_defs *d, const loads_row *r, char *buf, size_t len)
{
    size_t p = 0;
    buf[0] = 0;
    if (r->dimf)
        p += (size_t)snprintf(buf + p, len - p, "%s", d->units.force);
    if (r->diml && p < len)
        p += (size_t)snprintf(buf + p, len - p, "%s%s", p ? "*" : "", d->units.length);
    if (r->dimt && p < len)
        p += (size_t)snprintf(buf + p, len - p, "%s/%s%s", p ? "" : "1", d->units.time, r->dimt == -2 ? "^2" : "");
    if (!p)
        snprintf(buf, len, "rad");
    else if (r->module == LD_AVD && r->comp > 3 && p < len)
        snprintf(buf, len, "rad%s%s%s", r->dimt ? "/" : "", r->dimt ? d->units.time : "", r->dimt == -2 ? "^2" : "");
}

static int write_output(fl_ctx *ctx, job *j)
{
    size_t nl = j->d.nrow, n = j->m.n;
    int rc;
    if ((rc = add_matrix(ctx, j, "LM1", FL_REAL, n, j->lm1, NULL, NULL, NULL)) ||
        (rc = add_matrix(ctx, j, "LM2", FL_REAL, n, j->lm2, NULL, NULL, NULL)) ||
        (rc = add_matrix(ctx, j, "LM3", FL_REAL, n, j->lm3, NULL, NULL, NULL)))
        return rc;
    for (size_t ik = 0; ik < j->nk; ik++) {
        const kres *r = &j->kr[ik];
        if ((rc = add_matrix(ctx, j, "LM4", FL_REAL, n, r->lm4, NULL, &r->k, NULL)) ||
            (r->lm5 && (rc = add_matrix(ctx, j, "LM5", FL_REAL, n, r->lm5, NULL, &r->k, NULL))) ||
            (rc = add_matrix(ctx, j, "LC3", FL_COMPLEX, 1, NULL, r->lc3, &r->k, "gust angle")))
            return rc;
    }
    if (j->lm4qs) {
        if ((rc = add_matrix(ctx, j, "LM4QS", FL_REAL, n, j->lm4qs, NULL, NULL, NULL)) ||
            (rc = add_matrix(ctx, j, "LM5QS", FL_REAL, n, j->lm5qs, NULL, NULL, NULL)) ||
            (rc = add_matrix(ctx, j, "LC3QS", FL_COMPLEX, j->nc3qs, NULL, j->lc3qs, NULL, "gust angle")))
            return rc;
        if (j->gustdelay) {
            fl_matrix *gd = fl_matrix_copy(ctx, j->gustdelay, NULL);
            if (!gd || (rc = fl_matfile_add(ctx, j->out, gd)))
                return gd ? rc : FL_EXIT_NOMEM;
        }
    }
    /* LOADDEF: module, component, exponents of force, length, time */
    fl_matrix *def = fl_matrix_new_dense(ctx, "LOADDEF", FL_REAL, nl, 5);
    if (!def)
        return FL_EXIT_NOMEM;
    static const char *const cols[5] = {"module", "component", "force", "length", "time"};
    rc = FL_EXIT_OK;
    for (size_t c = 0; c < 5 && !rc; c++)
        rc = fl_matrix_set_col_label(ctx, def, c, "%s", cols[c]);
    for (size_t r = 0; r < nl && !rc; r++) {
        const loads_row *w = &j->d.row[r];
        fl_matrix_set(def, r, 0, w->module);
        fl_matrix_set(def, r, 1, w->comp);
        fl_matrix_set(def, r, 2, w->dimf);
        fl_matrix_set(def, r, 3, w->diml);
        fl_matrix_set(def, r, 4, w->dimt);
        rc = fl_matrix_set_row_label(ctx, def, r, "%s", w->label);
    }
    if (!rc && !(rc = fl_matrix_set_str(ctx, def, "MODULES", "1 AVD, 2 PLDS, 3 NPLDS, 4 VBMT")) &&
        !(rc = fl_matrix_set_str(ctx, def, "FORCE", j->d.units.force)) &&
        !(rc = fl_matrix_set_str(ctx, def, "LENGTH", j->d.units.length)))
        rc = fl_matrix_set_str(ctx, def, "TIME", j->d.units.time);
    if (rc) {
        fl_matrix_free(def);
        return rc;
    }
    if ((rc = fl_matfile_add(ctx, j->out, def)))
        return rc;
    return fl_matfile_write(ctx, j->out, j->opt->common.output);
}

static void print_list(const job *j)
{
    static const char *const mod[5] = {"", "AVD", "PLDS", "NPLDS", "VBMT"};
    printf("%5s  %-24s %-6s %s\n", "LOAD", "LABEL", "MODULE", "UNITS");
    for (size_t r = 0; r < j->d.nrow; r++) {
        char u[96];
        units_text(&j->d, &j->d.row[r], u, sizeof u);
        printf("%5zu  %-24s %-6s %s\n", r + 1, j->d.row[r].label, mod[j->d.row[r].module], u);
    }
}

/* ---------------------------------------------------------------------------------------------------- */

static int run(fl_ctx *ctx, const options *opt)
{
    job j = {.opt = opt};
    int rc;
    if ((rc = fl_deck_read(ctx, opt->deck, &j.deck)) || (rc = fl_model_read(ctx, j.deck, &j.fm)))
        goto out;
    if (fl_deck_count(j.deck, "CAERO1") && (rc = fl_aerobox_build(ctx, j.deck, j.fm, &j.boxes)))
        goto out;
    if (!(j.out = fl_matfile_new(ctx, "loads", "loads", FL_VERSION, opt->argc, opt->argv))) {
        rc = FL_EXIT_NOMEM;
        goto out;
    }
    if ((rc = fl_matfile_set_deck(ctx, j.out, opt->deck, j.deck->hash)) ||
        (rc = fl_matfile_read_upstream(ctx, opt->modal, NULL, j.deck->hash, j.out, &j.modal)))
        goto out;
    if ((rc = loads_check_modal_kind(ctx, j.modal, opt->modal)) || (rc = loads_model_build(ctx, j.modal, opt->modal, j.fm, j.boxes, &j.m)))
        goto out;
    if (opt->eom) {
        if ((rc = fl_matfile_read_upstream(ctx, opt->aero, NULL, j.deck->hash, j.out, &j.aero)) ||
            (rc = fl_matfile_read_upstream(ctx, opt->eom, NULL, j.deck->hash, j.out, &j.eom)))
            goto out;
        if ((rc = loads_check_aero_kind(ctx, j.aero, opt->aero)) ||
            (rc = loads_read_eom(ctx, j.eom, opt->eom, j.modal, opt->modal, &j.m, &j.fc)))
            goto out;
        j.have_fc = true;
    }
    if ((rc = loads_read_defs(ctx, j.deck, j.fm, &j.m, &j.d)))
        goto out;
    size_t nl = j.d.nrow, n = j.m.n;
    bool any_aero = false;
    for (size_t r = 0; r < nl; r++)
        any_aero |= j.d.row[r].baero != NULL;
    if (!(j.lm1 = fl_calloc(ctx, nl * n, sizeof *j.lm1)) || !(j.lm2 = fl_calloc(ctx, nl * n, sizeof *j.lm2)) ||
        !(j.lm3 = fl_calloc(ctx, nl * n, sizeof *j.lm3))) {
        rc = FL_EXIT_NOMEM;
        goto out;
    }
    if ((rc = loads_structural(ctx, &j.m, &j.d, j.lm1, j.lm2, j.lm3)))
        goto out;
    if (any_aero && !opt->eom) {
        rc = fl_fail(ctx, FL_EXIT_USAGE, "aerodynamic loads (PLDS, NPLDS, MONPNT1 with boxes) need AERO.flm and EOM.flm");
        goto out;
    }
    if (opt->eom) {
        if (!j.m.nbox || !j.m.phikd) {
            rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: no modes at the boxes (PHIKD, PHIKC, PHIKS) or no CAERO1 in the deck: "
                         "the aerodynamic loads need interp's modal file", opt->modal);
            goto out;
        }
        double *klist = NULL;
        if ((rc = eom_klist(ctx, &j, &klist, &j.nk)))
            goto out;
        if (!(j.kr = fl_calloc(ctx, j.nk, sizeof *j.kr))) {
            free(klist);
            rc = FL_EXIT_NOMEM;
            goto out;
        }
        loads_gust g;
        if (!(rc = loads_read_gust(ctx, j.deck, j.fc.option, j.fc.set, &g))) {
            if (j.fc.option == 3)
                rc = aero_quasisteady(ctx, &j, klist, j.nk, &g);
            else if (j.fc.option == 1 || j.fc.option == 2)
                rc = aero_unsteady(ctx, &j, klist, j.nk, &g);
            else
                rc = fl_fail(ctx, FL_EXIT_NOTIMPL, "%s: equations of option %d: loads handles options 1, 2 and 3",
                             opt->eom, j.fc.option);
        }
        free(klist);
        if (rc)
            goto out;
    }
    if ((rc = write_output(ctx, &j)))
        goto out;
    print_list(&j);
    fl_info(ctx, "%zu loads on %zu coordinates, %zu reduced frequencies -> %s", nl, n, j.nk, opt->common.output);
out:
    job_free(&j);
    return rc;
}

static int parse_options(fl_ctx *ctx, options *opt, int argc, char **argv)
{
    static const struct option longopts[] = {FL_COMMON_LONG, {"balance-tol", required_argument, NULL, OPT_BALTOL},
                                             {NULL, 0, NULL, 0}};
    int c;
    opterr = 0;
    opt->balance_tol = 1e-6;
    opt->argc = argc;
    opt->argv = argv;
    while ((c = getopt_long(argc, argv, ":" FL_COMMON_SHORT, longopts, NULL)) != -1) {
        if (fl_common_option(ctx, c, optarg, &opt->common, help_text))
            continue;
        if (c == OPT_BALTOL) {
            if (!fl_parse_real(optarg, &opt->balance_tol) || !(opt->balance_tol > 0))
                return fl_usage_error(ctx, "--balance-tol expects a positive number");
            continue;
        }
        if (c == ':')
            return fl_usage_error(ctx, "option requires an argument");
        return fl_usage_error(ctx, "unknown option");
    }
    if (opt->common.help || opt->common.version)
        return FL_EXIT_OK;
    int nop = argc - optind;
    if (nop != 2 && nop != 4)
        return fl_usage_error(ctx, "expected DECK INTERP.flm [AERO.flm EOM.flm] (see --help)");
    opt->deck = argv[optind];
    opt->modal = argv[optind + 1];
    if (nop == 4) {
        opt->aero = argv[optind + 2];
        opt->eom = argv[optind + 3];
    }
    if (!opt->common.output)
        return fl_usage_error(ctx, "-o LOADS.flm is required");
    return FL_EXIT_OK;
}

int main(int argc, char **argv)
{
    fl_ctx ctx;
    options opt = {0};
    fl_ctx_init(&ctx, "loads");
    int rc = parse_options(&ctx, &opt, argc, argv);
    if (rc == FL_EXIT_OK && !opt.common.help && !opt.common.version)
        rc = run(&ctx, &opt);
    fl_ctx_done(&ctx);
    return rc;
}
