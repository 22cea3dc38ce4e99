/*
 * fl_frf.c - frequency response functions of the generalized coordinates and loads (docs/rha.md, "FRF"), the
 * one solve of rha and ths.
 *
 *   Z(omega) q = r C3(k),   Z = M1 + i omega M2 - omega^2 M3 + A(k),   A = M4 + i omega M5 (interpolated)
 *   H_load = (LM1 + i omega LM2 - omega^2 LM3 + LA(k)) q + r LC3(k),   LA = LM4 + i omega LM5
 * with r = 1/V for a unit gust velocity (C3 is per unit gust angle w_g / V) and r = 1 for a control input.
 * Every frequency is independent: the loop runs in parallel (OpenMP), each thread with its own silent
 * context whose first failure is passed on to the caller's context afterwards.
 */
#include "fl_eqs.h"
#include "fl_alloc.h"
#include "fl_linalg.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fl_frf_work_init(fl_ctx *ctx, const fl_eqs *e, fl_frf_work *w)
{
    size_t n = e->n, nl = e->nl, m = e->m ? e->m : 1;
    w->z = fl_malloc(ctx, n * n, sizeof *w->z);
    w->c = fl_malloc(ctx, n * m, sizeof *w->c);
    w->la = fl_malloc(ctx, nl ? nl * n : 1, sizeof *w->la);
    w->lc = fl_malloc(ctx, nl ? nl * m : 1, sizeof *w->lc);
    w->rs = fl_malloc(ctx, n ? n : 1, sizeof *w->rs);
    w->cs = fl_malloc(ctx, n ? n : 1, sizeof *w->cs);
    if (w->z && w->c && w->la && w->lc && w->rs && w->cs)
        return FL_EXIT_OK;
    fl_frf_work_free(w);
    return FL_EXIT_NOMEM;
}

void fl_frf_work_free(fl_frf_work *w)
{
    free(w->z);
    free(w->c);
    free(w->la);
    free(w->lc);
    free(w->rs);
    free(w->cs);
    memset(w, 0, sizeof *w);
}

/* One frequency: h (nout x m, leading dimension nout), rcond and the side of the tables. */
static int frf_one(fl_ctx *ctx, const fl_eqs *e, double omega, fl_frf_work *w, double complex *h, double *rcond,
                   int *side)
{
    size_t n = e->n, nl = e->nl, m = e->m, nout = n + nl;
    double wk = 2.0 * e->vel / e->refc;    /* omega = wk * k */
    double k = omega / wk;
    double r = e->rhs_control ? 1.0 : 1.0 / e->vel;
    int s1 = fl_ktab_eval(&e->aero, k, wk, w->z, NULL);
    int s1c = fl_ktab_eval(&e->gust, k, wk, NULL, w->c);
    s1 = s1 ? s1 : s1c;
    for (size_t j = 0; j < n * n; j++)
        w->z[j] += e->m1[j] - omega * omega * e->m3[j] + I * omega * e->m2[j];
    for (size_t i = 0; i < n * m; i++)
        w->c[i] = r * w->c[i];
    /* the message of a failure names the file and the flight condition (issue 17, docs/robustness.md 3) */
    char *what = fl_asprintf(ctx, "equations of %s at MACH = %g, f = %.6g Hz (k = %.6g)", e->path ? e->path : "-",
                             e->mach, omega / (2 * M_PI), k);
    if (!what)
        return FL_EXIT_NOMEM;
    char equed;
    int rc = fl_equilibrate_complex(ctx, n, w->z, w->rs, w->cs, &equed, what);
    if (rc) {
        free(what);
        return rc;
    }
    bool rows = equed == 'R' || equed == 'B', cols = equed == 'C' || equed == 'B';
    if (rows)
        for (size_t c = 0; c < m; c++)
            for (size_t i = 0; i < n; i++)
                w->c[i + c * n] *= w->rs[i];
    fl_lu lu;
    rc = fl_lu_factor_complex_inplace(ctx, &lu, n, w->z, what);
    free(what);
    if (rc) {
        fl_lu_free(&lu);
        return rc;
    }
    rc = fl_lu_solve_complex(ctx, &lu, false, m, w->c);
    *rcond = lu.rcond;
    fl_lu_free(&lu);
    if (rc)
        return rc;
    if (cols)
        for (size_t c = 0; c < m; c++)
            for (size_t i = 0; i < n; i++)
                w->c[i + c * n] *= w->cs[i];
    for (size_t c = 0; c < m; c++)
        memcpy(h + c * nout, w->c + c * n, n * sizeof *h);
    int s2 = 0;
    if (nl) {
        s2 = fl_ktab_eval(&e->laero, k, wk, w->la, NULL);
        int s2c = fl_ktab_eval(&e->lgust, k, wk, NULL, w->lc);
        s2 = s2 ? s2 : s2c;
        for (size_t j = 0; j < nl * n; j++) {
            double complex v = w->la[j];
            if (e->l1)
                v += e->l1[j];
            if (e->l2)
                v += I * omega * e->l2[j];
            if (e->l3)
                v -= omega * omega * e->l3[j];
            w->la[j] = v;
        }
        for (size_t c = 0; c < m; c++)
            for (size_t i = 0; i < nl; i++)
                h[n + i + c * nout] = r * w->lc[i + c * nl];
        fl_gemm_complex('N', 'N', nl, m, n, 1.0, w->la, nl, h, nout, 1.0, h + n, nout);
    }
    *side = s1 ? s1 : s2;
    return FL_EXIT_OK;
}

int fl_frf_at(fl_ctx *ctx, const fl_eqs *e, double omega, fl_frf_work *w, double complex *h, double *rcond,
              int *side)
{
    fl_frf_work own = {0};
    if (!w) {
        if (fl_frf_work_init(ctx, e, &own))
            return FL_EXIT_NOMEM;
        w = &own;
    }
    double rc = 0;
    int sd = 0;
    int r = frf_one(ctx, e, omega, w, h, &rc, &sd);
    if (rcond)
        *rcond = rc;
    if (side)
        *side = sd;
    fl_frf_work_free(&own);
    return r;
}

int fl_frf(fl_ctx *ctx, const fl_eqs *e, size_t nw, const double *omega, double complex *h, double *rcond,
           size_t *nextrap)
{
    size_t nh = fl_eqs_nout(e) * e->m;
    int status = FL_EXIT_OK;
    char *msg = NULL, *warn = NULL;
    /* The frequencies are solved in parallel. So that a run says the same thing whatever the thread count
     * and schedule, the error reported is the one at the lowest frequency index that failed (what a serial
     * loop would have stopped at), and the warning quoted is the one at the lowest index that warned. A
     * thread stops at its first failure; its chunks come in increasing index order, so the lowest failing
     * index of the whole grid is always reached by the thread that owns it. */
    size_t jfail = SIZE_MAX, jwarn = SIZE_MAX;
    int nwarn = 0;
    size_t next = 0;
#pragma omp parallel reduction(+ : nwarn, next)
    {
        fl_ctx tc;
        fl_ctx_init(&tc, ctx->prog);
        tc.log = NULL;
        tc.verbosity = ctx->verbosity;
        fl_frf_work w = {0};
        bool ok = fl_frf_work_init(&tc, e, &w) == FL_EXIT_OK;
        size_t tfail = ok ? SIZE_MAX : 0, twarn = SIZE_MAX;
        char *twmsg = NULL;
#pragma omp for schedule(dynamic, 4)
        for (size_t j = 0; j < nw; j++) {
            if (!ok || tc.status)
                continue;
            double rc = 0;
            int side = 0;
            int nw0 = tc.nwarn;
            if (frf_one(&tc, e, omega[j], &w, h + j * nh, &rc, &side) == FL_EXIT_OK) {
                if (rcond)
                    rcond[j] = rc;
                if (side)
                    next++;
            } else {
                tfail = j;
            }
            if (tc.nwarn > nw0 && twarn == SIZE_MAX && tc.warnmsg) {
                twarn = j;
                twmsg = strdup(tc.warnmsg); /* NULL (out of memory) only loses the quoted text */
            }
        }
        nwarn += tc.nwarn;
#pragma omp critical(fl_frf_msg)
        {
            if ((!ok || tc.status) && tfail < jfail) {
                jfail = tfail;
                status = tc.status ? tc.status : FL_EXIT_NOMEM;
                free(msg);
                msg = tc.errmsg ? strdup(tc.errmsg) : NULL;
            }
            if (twmsg && twarn < jwarn) {
                jwarn = twarn;
                free(warn);
                warn = twmsg;
                twmsg = NULL;
            }
        }
        free(twmsg);
        fl_frf_work_free(&w);
        fl_ctx_done(&tc);
    }
    if (nextrap)
        *nextrap = next;
    if (nwarn && warn)
        fl_warn(ctx, "%s%s", warn, nwarn > 1 ? " (and similar warnings at other frequencies)" : "");
    free(warn);
    if (status) {
        int rc = fl_fail(ctx, status, "%s", msg ? msg : "frequency response failed (out of memory)");
        free(msg);
        return rc;
    }
    free(msg);
    return FL_EXIT_OK;
}
