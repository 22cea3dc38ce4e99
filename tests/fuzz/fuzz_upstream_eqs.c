/*
 * fuzz_upstream_eqs.c - libFuzzer target for the programs' readers of equations files (kind eom / eqmod) and
 * load-equation files (kind loads): what rha, ths, qr and eqmod do with the matrices once fl_matfile.c has
 * read the file (docs/robustness.md section 1).
 *
 * Input (fuzz_upstream_files in fuzz_common.h): a control byte, an equations file, optionally a second file
 * (the load equations), which starts at the first magic number after the first file's start.
 *   bit 0     recompute the checksums of both files before reading (fuzz_fix_crcs)
 *   bits 1-2  interpolation in k of fl_eqs_read: 0 and 3 spline, 1 linear, 2 Roger RFA (rha --interp)
 *   bit 3     with a second file: it is the load file of fl_eqs_read (rha EOM LOADS); else the load equations
 *             are taken from the equations file, as rha and ths do without one
 *   bits 4-5  the eqmod script run on the pair (DYNPRES; ADDCOORD + BACKUP + SET; SCALE; AXES BODY)
 * Readers: fl_eqs_read (libcommon; rha) and ths_sys_read (ths), then one frequency response (ths_frf: the
 * tabulated form or the lag-state form) and the roots (ths_roots); qr_eom_read (qr); eqmod's reading as in
 * eqmod/main.c (fl_matfile_read_upstream of kind eom, and loads for the second file) and the script
 * (eqmod_run_script, which first checks the coordinate set of the pair: eqmod_check_inputs).
 * Invariants beyond the sanitizers: a refusal has a documented exit code (never "internal error") and a
 * message; an acceptance has n > 0 unique non-empty coordinate labels, finite matrices of the sizes the
 * labels give, load equations over the same coordinates, strictly increasing finite non-negative knots in k,
 * a right-hand side with a label per column; the frequency response is finite or refused; qr's k sets are
 * sorted by (Mach, k) and each has QHH or M4 and M5; eqmod's result has KHH n x n, load matrices with n
 * columns and only finite values.
 */
#include "fuzz_common.h"
#include "../../eqmod/eqmod.h"
#include "../../qr/qr.h"
#include "../../ths/ths.h"

#include <complex.h>
#include <math.h>

/* Largest system given to the frequency response and roots (the readers accept any size). */
#define FUZZ_SOLVE_MAX 40

static bool finite_array(const double *a, size_t n, double *big)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(a[i]))
            return false;
        if (big && fabs(a[i]) > *big)
            *big = fabs(a[i]);
    }
    return true;
}

static void check_labels(char *const *l, size_t n)
{
    FUZZ_CHECK(l != NULL);
    for (size_t i = 0; i < n; i++) {
        FUZZ_CHECK(l[i] && l[i][0]);
        for (size_t j = 0; j < i; j++)
            FUZZ_CHECK(strcmp(l[i], l[j]) != 0);
    }
}

static void check_ktab(const fl_ktab *t, size_t nr, size_t nc, double *big)
{
    if (t->nk == 0)
        return;
    FUZZ_CHECK(t->nr == nr && (!t->has_a || t->nc == nc));
    for (size_t i = 0; i < t->nk; i++) {
        FUZZ_CHECK(isfinite(t->k[i]) && t->k[i] >= 0);
        FUZZ_CHECK(i == 0 || t->k[i] > t->k[i - 1]);
    }
    FUZZ_CHECK(t->y && finite_array(t->y, t->nk * t->m, big));
}

static void check_eqs(const fl_eqs *e, const char *eom, const char *loads)
{
    size_t n = e->n;
    FUZZ_CHECK(n > 0 && e->m > 0);
    check_labels(e->labels, n);
    for (size_t c = 0; c < e->m; c++)
        FUZZ_CHECK(e->rhs_labels && e->rhs_labels[c]);
    FUZZ_CHECK(e->vel > 0 && e->refc > 0 && e->rho >= 0 && isfinite(e->vel) && isfinite(e->refc));
    double big = 0;
    FUZZ_CHECK(e->m1 && e->m2 && e->m3);
    FUZZ_CHECK(finite_array(e->m1, n * n, &big) && finite_array(e->m2, n * n, &big) &&
               finite_array(e->m3, n * n, &big));
    FUZZ_CHECK(e->gust.nk > 0 && e->gust.ncol == e->m);
    check_ktab(&e->aero, n, n, &big);
    check_ktab(&e->gust, n, n, &big);
    if (e->nl) {
        check_labels(e->load_labels, e->nl);
        FUZZ_CHECK(e->load_path && (strcmp(e->load_path, eom) == 0 || (loads && strcmp(e->load_path, loads) == 0)));
        FUZZ_CHECK(!e->l1 || finite_array(e->l1, e->nl * n, NULL));
        FUZZ_CHECK(!e->l2 || finite_array(e->l2, e->nl * n, NULL));
        FUZZ_CHECK(!e->l3 || finite_array(e->l3, e->nl * n, NULL));
        check_ktab(&e->laero, e->nl, n, NULL);
        check_ktab(&e->lgust, e->nl, n, NULL);
        FUZZ_CHECK(e->lgust.nk == 0 || e->lgust.ncol == e->m);
    } else {
        FUZZ_CHECK(loads == NULL);   /* a load file given is a load file read */
    }
    if (e->lag) {
        FUZZ_CHECK(e->lag->ns >= 2 * n && e->lag->ng > 0 && e->lag->a && e->lag->b && e->lag->delay);
        FUZZ_CHECK(finite_array(e->lag->a, e->lag->ns * e->lag->ns, NULL));
    }

    /* what ths does next: a frequency response and the roots, for a small system */
    size_t ns = e->lag ? e->lag->ns : 2 * n;
    if (n > FUZZ_SOLVE_MAX || ns > 2 * FUZZ_SOLVE_MAX)
        return;
    fl_ctx ctx;
    fuzz_ctx(&ctx, "ths");
    double omega = 2.0 * e->vel / e->refc * (e->aero.nk ? e->aero.k[e->aero.nk / 2] : 0.1);
    double complex *hq = calloc(n * e->m + 1, sizeof *hq), *hl = calloc(e->nl * e->m + 1, sizeof *hl);
    FUZZ_CHECK(hq && hl);
    int r = ths_frf(&ctx, e, omega, hq, hl);
    if (r)
        fuzz_check_failure(&ctx, r);
    else if (big < 1e100)
        for (size_t i = 0; i < n * e->m; i++)
            FUZZ_CHECK(isfinite(creal(hq[i])) && isfinite(cimag(hq[i])));
    free(hq);
    free(hl);
    double complex *roots = calloc(ths_nroots_max(e) + 1, sizeof *roots);
    FUZZ_CHECK(roots);
    size_t nroots = 0;
    fl_ctx_done(&ctx);
    fuzz_ctx(&ctx, "ths");
    r = ths_roots(&ctx, e, roots, &nroots);
    if (r)
        fuzz_check_failure(&ctx, r);
    else
        FUZZ_CHECK(nroots <= ths_nroots_max(e));
    free(roots);
    fl_ctx_done(&ctx);
}

static void check_qr(const qr_eom *e)
{
    size_t n = e->n;
    FUZZ_CHECK(n > 0 && e->nk > 0);
    check_labels(e->labels, n);
    FUZZ_CHECK(e->khh && e->bhh && e->mhh);
    FUZZ_CHECK(finite_array(e->khh, n * n, NULL) && finite_array(e->bhh, n * n, NULL) &&
               finite_array(e->mhh, n * n, NULL));
    FUZZ_CHECK(e->vel > 0 && e->rho > 0 && e->refc > 0);
    for (size_t i = 0; i < e->nk; i++) {
        const qr_kset *s = &e->ks[i];
        FUZZ_CHECK(isfinite(s->kfreq) && s->kfreq >= 0 && isfinite(s->mach));
        FUZZ_CHECK(s->qhh || (s->m4 && s->m5) || (s->m4 && s->kfreq == 0));
        if (i)
            FUZZ_CHECK(s->mach > e->ks[i - 1].mach || (s->mach == e->ks[i - 1].mach && s->kfreq > e->ks[i - 1].kfreq));
        FUZZ_CHECK(!s->m4 || finite_array(s->m4, n * n, NULL));
        FUZZ_CHECK(!s->m5 || finite_array(s->m5, n * n, NULL));
    }
    FUZZ_CHECK(!e->astate || e->ns >= 2 * n);
}

static const char *const scripts[4] = {
    "DYNPRES 2.5\n",
    "ADDCOORD extra\nBACKUP extra 100\nSET KHH 1 1 2.0\n",
    "SCALE M4 1.5\nSCALE LM1 2\n",
    "AXES BODY\n",
};

static void check_eqmod_result(const eqmod_job *j)
{
    size_t n = eqmod_n(j);
    const fl_matrix *k = fl_matfile_find(j->eq, "KHH", NULL);
    FUZZ_CHECK(n > 0 && k && k->ncols == n);
    const fl_matfile *fs[2] = {j->eq, j->ld};
    for (int f = 0; f < 2; f++)
        for (size_t i = 0; fs[f] && i < fs[f]->nmats; i++) {
            const fl_matrix *m = fs[f]->mats[i];
            size_t a, b;
            FUZZ_CHECK(!fl_matrix_find_nonfinite(m, &a, &b));
            if (f == 1 && (!strcmp(m->name, "LM1") || !strcmp(m->name, "LM2") || !strcmp(m->name, "LM3")))
                FUZZ_CHECK(m->ncols == n);
            if (f == 0 && (!strcmp(m->name, "MHH") || !strcmp(m->name, "BHH")))
                FUZZ_CHECK(m->nrows == n && m->ncols == n);
        }
}

static void run_eqmod(const char *eom, const char *loads, unsigned script)
{
    fl_ctx ctx;
    fuzz_ctx(&ctx, "eqmod");
    eqmod_job j = {0};
    fl_matfile *oeq = fl_matfile_new(&ctx, "eom", "eqmod", "0", 0, NULL);
    fl_matfile *old = fl_matfile_new(&ctx, "loads", "eqmod", "0", 0, NULL);
    FUZZ_CHECK(oeq && old);
    int r = fl_matfile_read_upstream(&ctx, eom, "eom", NULL, oeq, &j.eq);
    if (!r && loads)
        r = fl_matfile_read_upstream(&ctx, loads, "loads", NULL, old, &j.ld);
    if (!r) {
        j.eq_path = eom;
        j.ld_path = loads;
        j.script_path = "fuzz.eqm";
        j.prov_eq = oeq;
        j.prov_ld = loads ? old : NULL;
        r = eqmod_run_script(&ctx, &j, scripts[script & 3u]);
        if (!r)
            check_eqmod_result(&j);
    }
    if (r)
        fuzz_check_failure(&ctx, r);
    eqmod_job_free_inputs(&j);
    fl_matfile_free(j.eq);
    fl_matfile_free(j.ld);
    fl_matfile_free(oeq);
    fl_matfile_free(old);
    fl_ctx_done(&ctx);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path[2];
    bool second;
    int control = fuzz_upstream_files(data, size, path, &second);
    if (control < 0)
        return 0;
    static const fl_interp methods[4] = {FL_INTERP_SPLINE, FL_INTERP_LINEAR, FL_INTERP_RFA, FL_INTERP_SPLINE};
    const char *loads = second && (control & 8) ? path[1] : NULL;

    /* rha: fl_eqs_read with the interpolation asked for */
    fl_ctx ctx;
    fuzz_ctx(&ctx, "rha");
    fl_matfile *into = fl_matfile_new(&ctx, "rha", "rha", "0", 0, NULL);
    FUZZ_CHECK(into);
    fl_eqs *e = NULL;
    int r = fl_eqs_read(&ctx, path[0], loads, methods[(control >> 1) & 3], NULL, into, &e);
    if (r) {
        fuzz_check_failure(&ctx, r);
        FUZZ_CHECK(e == NULL);
    } else {
        check_eqs(e, path[0], loads);
        FUZZ_CHECK(into->nup == (loads ? 2u : 1u));
    }
    fl_eqs_free(e);
    fl_matfile_free(into);
    fl_ctx_done(&ctx);

    /* ths: its reader (spline) and, when the RFA was not asked for, nothing else differs from rha's */
    if (methods[(control >> 1) & 3] != FL_INTERP_SPLINE) {
        fuzz_ctx(&ctx, "ths");
        ths_sys *s = NULL;
        r = ths_sys_read(&ctx, path[0], loads, NULL, NULL, &s);
        if (r)
            fuzz_check_failure(&ctx, r);
        else
            check_eqs(s, path[0], loads);
        ths_sys_free(s);
        fl_ctx_done(&ctx);
    }

    /* qr */
    fuzz_ctx(&ctx, "qr");
    qr_eom *q = NULL;
    r = qr_eom_read(&ctx, path[0], NULL, &q);
    if (r) {
        fuzz_check_failure(&ctx, r);
        FUZZ_CHECK(q == NULL);
    } else {
        check_qr(q);
    }
    qr_eom_free(q);
    fl_ctx_done(&ctx);

    /* eqmod, with the second file as its load equations */
    run_eqmod(path[0], second ? path[1] : NULL, (unsigned)control >> 4);
    return 0;
}
