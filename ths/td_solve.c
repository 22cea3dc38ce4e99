/*
 * td_solve.c - time integration of the fitted aeroelastic state space (docs/ths.md section 11): SUNDIALS CVODE,
 * BDF with Newton iterations, the linear systems by KLU (SuiteSparse) on the sparse Jacobian (SUNSparseMatrix,
 * CSC), supplied analytically: the linear part is constant, the nonlinear input elements (TDNL: limiter, dead
 * zone, rate limiter) add their exact derivative. The integration stops at every input breakpoint (a corner of
 * an input, where u' jumps) and restarts (CVodeReInit); the switching instants of the nonlinear elements are
 * located by CVODE's root finding and the integration restarted there too, so every step sees a smooth
 * right-hand side.
 */
#include "td.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void ths_td_opts_default(ths_td_opts *o)
{
    memset(o, 0, sizeof *o);
    o->rtol = 1e-8;
    o->atol = 1e-12;
    o->max_steps = 100000;
}

double ths_input_rate(const ths_input *in, double t)
{
    double tau = t - in->t0;
    switch (in->type) {
    case THS_ONECOS: {
        if (tau < 0.0 || tau > in->t1)
            return 0.0;
        double w = 2.0 * M_PI / in->t1;
        return 0.5 * in->amp * w * sin(w * tau);
    }
    case THS_RAMP:
        return tau >= 0.0 ? in->amp : 0.0;
    case THS_RAMPHOLD:
        return tau >= 0.0 && tau < in->t1 ? in->amp / in->t1 : 0.0;
    case THS_TABLE:
        for (size_t i = 0; i + 1 < in->nt; i++)
            if (tau >= in->tx[i] && tau < in->tx[i + 1])
                return in->amp * (in->ty[i + 1] - in->ty[i]) / (in->tx[i + 1] - in->tx[i]);
        return 0.0;
    default:
        return 0.0;
    }
}

typedef struct td_user {
    const ths_ss *ss;
    size_t ni, nser, nnl;
    const ths_input *in;
    const ths_td_series *ser;
    const ths_nl *nl;
    double r;                   /* 1 / V for a gust (input = gust velocity), 1 for control inputs         */
    size_t ns, ntot;            /* linear states; with the rate-limiter states                           */
    size_t *irate;              /* nnl: state of a rate limiter (SIZE_MAX otherwise)                     */
    double *u, *ud;             /* m: input command and its rate                                          */
    double *y, *yd;             /* m: what the equations see (after the nonlinear elements)              */
    double *dyu;                /* m: d y / d u (0 or 1; limiter and dead zone)                           */
    double *dydr;               /* nnl: d(rate state')/d(rate state) at the current point                */
    double *yy;                 /* m: scratch of the switching functions                                  */
    double *held;               /* nnl: sample-and-hold values                                            */
    bool *sample_now;           /* nnl: take a sample at the next evaluation                             */
    size_t *iroot;              /* nnl + 1: first switching function of each element                     */
    /* netlist elements (td_nl.c): inputs from the state */
    size_t n;                   /* coordinates: x = [q (n); q' (n); ...]                                  */
    double *pv;                 /* 2 nnl: the inputs of each netlist element at the last evaluation       */
    bool *dense;                /* ntot: Jacobian columns the netlist elements' inputs depend on (full)    */
    double *dy, *dzr;           /* m x ntot, nnl x ntot: d y_c / d x and d (rate state)' / d x             */
    double *dv;                 /* 2 ntot: d (element input) / d x                                        */
    double *wx;                 /* nnl x 2 x ntot: each netlist element input's weights on the states (q, and
                                   q' of the coordinates with mass, which are states: td_ss.c's layout)   */
} td_user;

void ths_nl_free(size_t nnl, ths_nl *nl)
{
    for (size_t i = 0; nl && i < nnl; i++) {
        free(nl[i].tx);
        free(nl[i].ty);
        free(nl[i].w);
    }
    free(nl);
}

/* Lookup table value and slope at v (linear, end values held). */
static double table_at(const ths_nl *nl, double v, double *slope)
{
    *slope = 0.0;
    if (v <= nl->tx[0])
        return nl->ty[0];
    if (v >= nl->tx[nl->nt - 1])
        return nl->ty[nl->nt - 1];
    size_t i = 0;
    while (i + 2 < nl->nt && v >= nl->tx[i + 1])
        i++;
    *slope = (nl->ty[i + 1] - nl->ty[i]) / (nl->tx[i + 1] - nl->tx[i]);
    return nl->ty[i] + *slope * (v - nl->tx[i]);
}

/* Sampled series: cubic Hermite interpolation with central-difference slopes (Catmull-Rom), so u and u' are
 * continuous and CVODE's steps are not cut at every sample; 0 outside the record (the record's own ends are
 * where the realization starts and stops). */
static double series_value(const ths_td_series *s, double t, double *rate)
{
    *rate = 0.0;
    if (t < 0.0 || s->nt < 2)
        return 0.0;
    double x = t / s->dt;
    size_t i = (size_t)x;
    if (i + 1 >= s->nt)
        return 0.0;
    double w = x - (double)i, h = s->dt;
    double p0 = s->w[i], p1 = s->w[i + 1];
    double m0 = i > 0 ? 0.5 * (p1 - s->w[i - 1]) : p1 - p0;
    double m1 = i + 2 < s->nt ? 0.5 * (s->w[i + 2] - p0) : p1 - p0;
    double w2 = w * w, w3 = w2 * w;
    double h00 = 2 * w3 - 3 * w2 + 1, h10 = w3 - 2 * w2 + w, h01 = -2 * w3 + 3 * w2, h11 = w3 - w2;
    double d00 = 6 * w2 - 6 * w, d10 = 3 * w2 - 4 * w + 1, d01 = -6 * w2 + 6 * w, d11 = 3 * w2 - 2 * w;
    *rate = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;
    return h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
}

/* Inputs at t (x: the full state, for the rate limiters): u, ud (commands), y, yd (after the nonlinear
 * elements), all in the input's own unit (gust velocity or control input, like THSIN): the equations see r y. */
static void inputs_at(td_user *u, double t, const double *x)
{
    size_t m = u->ss->m;
    for (size_t c = 0; c < m; c++) {
        u->u[c] = u->ud[c] = 0.0;
        u->dyu[c] = 1.0;
    }
    for (size_t i = 0; i < u->ni; i++) {
        u->u[u->in[i].col] += ths_input_value(&u->in[i], t);
        u->ud[u->in[i].col] += ths_input_rate(&u->in[i], t);
    }
    for (size_t i = 0; i < u->nser; i++) {
        double rt, v = series_value(&u->ser[i], t, &rt);
        u->u[u->ser[i].col] += v;
        u->ud[u->ser[i].col] += rt;
    }
    memcpy(u->y, u->u, m * sizeof *u->y);
    memcpy(u->yd, u->ud, m * sizeof *u->yd);
    /* netlist elements whose output is a state or a held value: known before their inputs */
    for (size_t e = 0; e < u->nnl; e++)
        if (u->nl[e].w && u->nl[e].type == THS_NL_HOLD)
            u->y[u->nl[e].col] = u->held[e];
        else if (u->nl[e].w && (u->nl[e].type == THS_NL_RATE || u->nl[e].type == THS_NL_HYST))
            u->y[u->nl[e].col] = x[u->irate[e]];
    /* elements in card order on their column: each acts on what the previous one left */
    for (size_t e = 0; e < u->nnl; e++) {
        const ths_nl *nl = &u->nl[e];
        size_t c = nl->col;
        if (nl->w) {
            /* a netlist element: its inputs from the state and from what the equations see */
            size_t n = u->n, st = 2 * n + m;
            for (size_t k = 0; k < nl->nin; k++) {
                const double *w = nl->w + k * st, *wx = u->wx + (2 * e + k) * u->ntot;
                double v = 0.0;
                for (size_t j = 0; j < u->ntot; j++)
                    v += wx[j] * x[j];
                for (size_t j = 0; j < m; j++)
                    v += w[2 * n + j] * u->y[j];
                u->pv[2 * e + k] = v;
            }
            u->u[c] = u->y[c] = u->pv[2 * e];
            u->yd[c] = 0.0;
            u->dyu[c] = 1.0;
        }
        double v = u->y[c];
        switch (nl->type) {
        case THS_NL_LIMIT:
            if (v > nl->hi || v < nl->lo) {
                u->y[c] = v > nl->hi ? nl->hi : nl->lo;
                u->yd[c] = 0.0;
                u->dyu[c] = 0.0;
            }
            break;
        case THS_NL_DEADZONE:
            if (v > nl->hi)
                u->y[c] = v - nl->hi;
            else if (v < nl->lo)
                u->y[c] = v - nl->lo;
            else {
                u->y[c] = 0.0;
                u->yd[c] = 0.0;
                u->dyu[c] = 0.0;
            }
            break;
        case THS_NL_RATE: {
            double z = x[u->irate[e]], rate = (v - z) / nl->tf;
            u->dydr[e] = -1.0 / nl->tf;
            if (rate > nl->hi || rate < nl->lo) {
                rate = rate > nl->hi ? nl->hi : nl->lo;
                u->dydr[e] = 0.0;
            }
            u->y[c] = z;
            u->yd[c] = rate;
            u->dyu[c] = 0.0; /* the equations see the state, not the command */
            break;
        }
        case THS_NL_HYST: {
            double z = x[u->irate[e]], dv = v - z, rate = 0.0;
            u->dydr[e] = 0.0;
            if (dv > nl->hi || dv < nl->lo) {
                rate = (dv - (dv > nl->hi ? nl->hi : nl->lo)) / nl->tf;
                u->dydr[e] = -1.0 / nl->tf;
            }
            u->y[c] = z;
            u->yd[c] = rate;
            u->dyu[c] = 0.0;
            break;
        }
        case THS_NL_TABLE: {
            double sl;
            u->y[c] = table_at(nl, v, &sl);
            u->yd[c] *= sl;
            u->dyu[c] *= sl;
            break;
        }
        case THS_NL_HOLD:
            if (u->sample_now[e]) {
                u->held[e] = v;
                u->sample_now[e] = false;
            }
            u->y[c] = u->held[e];
            u->yd[c] = 0.0;
            u->dyu[c] = 0.0;
            break;
        case THS_NL_PRODUCT:
            u->y[c] = u->pv[2 * e] * u->pv[2 * e + 1];
            break;
        }
    }
}

/* Derivatives of the netlist elements' outputs (dy, m x ntot) and of their rate states' equations (dzr) with
 * respect to the state, at the point inputs_at last evaluated (forward through the elements in their order;
 * the external columns' inputs do not depend on the state). */
static void net_derivs(td_user *u)
{
    size_t m = u->ss->m, nt = u->ntot, n = u->n, st = 2 * n + m;
    memset(u->dy, 0, m * nt * sizeof *u->dy);
    memset(u->dzr, 0, u->nnl * nt * sizeof *u->dzr);
    for (size_t e = 0; e < u->nnl; e++)
        if (u->nl[e].w && (u->nl[e].type == THS_NL_RATE || u->nl[e].type == THS_NL_HYST))
            u->dy[u->nl[e].col * nt + u->irate[e]] = 1.0;
    for (size_t e = 0; e < u->nnl; e++) {
        const ths_nl *nl = &u->nl[e];
        if (!nl->w)
            continue;
        double *dyc = u->dy + nl->col * nt, *dv = u->dv;
        for (size_t k = 0; k < nl->nin; k++) {
            const double *w = nl->w + k * st;
            double *d = dv + k * nt;
            memcpy(d, u->wx + (2 * e + k) * nt, nt * sizeof *d);
            for (size_t c = 0; c < m; c++)
                if (w[2 * n + c] != 0.0)
                    for (size_t j = 0; j < nt; j++)
                        d[j] += w[2 * n + c] * u->dy[c * nt + j];
        }
        for (size_t j = 0; j < nt; j++) {
            switch (nl->type) {
            case THS_NL_LIMIT:
            case THS_NL_DEADZONE:
            case THS_NL_TABLE:
                dyc[j] = u->dyu[nl->col] * dv[j];
                break;
            case THS_NL_PRODUCT:
                dyc[j] = u->pv[2 * e + 1] * dv[j] + u->pv[2 * e] * dv[nt + j];
                break;
            case THS_NL_RATE:
            case THS_NL_HYST:
                u->dzr[e * nt + j] = -u->dydr[e] * dv[j] + (j == u->irate[e] ? u->dydr[e] : 0.0);
                break;
            case THS_NL_HOLD:
                break;
            }
        }
    }
}

static int td_rhs(sunrealtype t, N_Vector yv, N_Vector ydv, void *ud)
{
    td_user *u = ud;
    const ths_ss *ss = u->ss;
    const double *x = N_VGetArrayPointer(yv);
    double *d = N_VGetArrayPointer(ydv);
    size_t ns = ss->ns, m = ss->m;
    memset(d, 0, u->ntot * sizeof *d);
    for (size_t j = 0; j < ns; j++) {
        double xj = x[j];
        if (xj == 0.0)
            continue;
        for (int64_t p = ss->colptr[j]; p < ss->colptr[j + 1]; p++)
            d[ss->rowind[p]] += ss->val[p] * xj;
    }
    inputs_at(u, t, x);
    for (size_t c = 0; c < m; c++) {
        double yc = u->r * u->y[c], ydc = u->r * u->yd[c];
        if (yc == 0.0 && ydc == 0.0)
            continue;
        const double *bu = ss->bu + c * ns, *bd = ss->bd + c * ns;
        for (size_t i = 0; i < ns; i++)
            d[i] += bu[i] * yc + bd[i] * ydc;
    }
    for (size_t e = 0; e < u->nnl; e++)
        if (u->irate[e] != SIZE_MAX)
            d[u->irate[e]] = u->yd[u->nl[e].col];
    return 0;
}

/* Jacobian pattern: J, plus for each rate limiter a column (bu + bd d(rate)/dz) and its diagonal. Built once;
 * values refreshed at each call (the pattern never changes, so KLU's symbolic analysis is reused). */
static int td_jac(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix jm, void *ud, N_Vector t1, N_Vector t2,
                  N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    td_user *u = ud;
    const ths_ss *ss = u->ss;
    size_t ns = ss->ns;
    sunindextype *cp = SUNSparseMatrix_IndexPointers(jm), *ri = SUNSparseMatrix_IndexValues(jm);
    double *v = SUNSparseMatrix_Data(jm);
    inputs_at(u, t, N_VGetArrayPointer(yv));
    if (u->dense)
        net_derivs(u);
    size_t nz = 0, m = ss->m;
    for (size_t j = 0; j < u->ntot; j++) {
        if (u->dense && u->dense[j]) {
            /* a column the netlist elements' inputs depend on: every row */
            cp[j] = (sunindextype)nz;
            size_t nz0 = nz;
            for (size_t i = 0; i < u->ntot; i++) {
                ri[nz] = (sunindextype)i;
                v[nz++] = 0.0;
            }
            for (int64_t p = j < ns ? ss->colptr[j] : 0; j < ns && p < ss->colptr[j + 1]; p++)
                v[nz0 + (size_t)ss->rowind[p]] += ss->val[p];
            for (size_t c = 0; c < m; c++) {
                double dyc = u->dy[c * u->ntot + j];
                if (dyc == 0.0)
                    continue;
                const double *bu = ss->bu + c * ns;
                for (size_t i = 0; i < ns; i++)
                    v[nz0 + i] += u->r * bu[i] * dyc;
            }
            for (size_t e = 0; e < u->nnl; e++)
                if (u->irate[e] != SIZE_MAX)
                    v[nz0 + u->irate[e]] += u->nl[e].w ? u->dzr[e * u->ntot + j] : (j == u->irate[e] ? u->dydr[e] : 0.0);
            continue;
        }
        if (j >= ns) {
            /* a rate state of a TDNL element: its column (bu + bd d(rate)/dz) and its diagonal */
            size_t e = 0;
            while (e < u->nnl && u->irate[e] != j)
                e++;
            size_t c = u->nl[e].col;
            cp[j] = (sunindextype)nz;
            const double *bu = ss->bu + c * ns, *bd = ss->bd + c * ns;
            for (size_t i = 0; i < ns; i++) {
                ri[nz] = (sunindextype)i;
                v[nz++] = u->r * (bu[i] + bd[i] * u->dydr[e]);
            }
            ri[nz] = (sunindextype)j;
            v[nz++] = u->dydr[e];
            continue;
        }
        /* every diagonal entry present (a structural zero where J has none), so that CVODE's I - gamma J
         * (SUNMatScaleAddI_Sparse) keeps the pattern instead of reallocating the matrix at every setup */
        bool diag = false;
        cp[j] = (sunindextype)nz;
        for (int64_t p = ss->colptr[j]; p < ss->colptr[j + 1]; p++) {
            size_t i = (size_t)ss->rowind[p];
            if (!diag && i > j) {
                ri[nz] = (sunindextype)j;
                v[nz++] = 0.0;
            }
            diag = diag || i >= j;
            ri[nz] = (sunindextype)i;
            v[nz++] = ss->val[p];
        }
        if (!diag) {
            ri[nz] = (sunindextype)j;
            v[nz++] = 0.0;
        }
    }
    cp[u->ntot] = (sunindextype)nz;
    return 0;
}

/* Switching functions of the nonlinear elements: the input against each bound (rate limiter: the demanded
 * rate against its bounds). */
static int td_roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *ud)
{
    td_user *u = ud;
    const double *x = N_VGetArrayPointer(yv);
    size_t m = u->ss->m;
    /* evaluate the chain element by element, as inputs_at does, recording each element's own input */
    inputs_at(u, t, x);
    double *yy = u->yy; /* re-run the chain to get each element's own input */
    memcpy(yy, u->u, m * sizeof *yy);
    for (size_t e = 0; e < u->nnl; e++) {
        const ths_nl *nl = &u->nl[e];
        size_t c = nl->col;
        double v = yy[c];
        double *ge = g + u->iroot[e];
        if (nl->type == THS_NL_RATE) {
            double rate = (v - x[u->irate[e]]) / nl->tf;
            ge[0] = rate - nl->lo;
            ge[1] = rate - nl->hi;
            yy[c] = x[u->irate[e]];
            continue;
        }
        if (nl->type == THS_NL_HYST) {
            double dv = v - x[u->irate[e]];
            ge[0] = dv - nl->lo;
            ge[1] = dv - nl->hi;
            yy[c] = x[u->irate[e]];
            continue;
        }
        if (nl->type == THS_NL_TABLE) {
            double sl;
            for (size_t i = 0; i < nl->nt; i++)
                ge[i] = v - nl->tx[i];
            yy[c] = table_at(nl, v, &sl);
            continue;
        }
        if (nl->type == THS_NL_HOLD) {
            yy[c] = u->held[e];
            continue;
        }
        if (nl->type == THS_NL_PRODUCT) {
            yy[c] = u->y[c];
            continue;
        }
        ge[0] = v - nl->lo;
        ge[1] = v - nl->hi;
        if (nl->type == THS_NL_LIMIT)
            yy[c] = v > nl->hi ? nl->hi : v < nl->lo ? nl->lo : v;
        else
            yy[c] = v > nl->hi ? v - nl->hi : v < nl->lo ? v - nl->lo : 0.0;
    }
    return 0;
}

static int dbl_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorted input breakpoints in (0, tend], with the sampling instants of the sample-and-hold elements and the ends
 * of the sampled series (the input drops to 0 there). */
int ths_td_breakpoints(fl_ctx *ctx, size_t ni, const ths_input *in, size_t nser, const ths_td_series *ser,
                       size_t nnl, const ths_nl *nl, double tend, double **bp, size_t *nbp)
{
    size_t cap = 1 + nser;
    for (size_t i = 0; i < ni; i++)
        cap += 2 + in[i].nt;
    for (size_t e = 0; e < nnl; e++)
        if (nl[e].type == THS_NL_HOLD) {
            double ns = floor(tend / nl[e].tf) + 1.0;
            if (ns > 1e8)
                return fl_fail(ctx, FL_EXIT_INPUT, "TDNL %ld: %g samples of the hold (period %g): too many", nl[e].id, ns,
                               nl[e].tf);
            cap += (size_t)ns;
        }
    double *b = fl_malloc(ctx, cap, sizeof *b);
    if (!b)
        return ctx->status;
    size_t nb = 0;
    for (size_t i = 0; i < nser; i++)
        b[nb++] = (double)(ser[i].nt - 1) * ser[i].dt;
    for (size_t e = 0; e < nnl; e++)
        if (nl[e].type == THS_NL_HOLD)
            for (double k = 1.0; k * nl[e].tf <= tend; k += 1.0)
                b[nb++] = k * nl[e].tf;
    for (size_t i = 0; i < ni; i++) {
        b[nb++] = in[i].t0;
        b[nb++] = ths_input_end(&in[i]);
        for (size_t j = 0; j < in[i].nt; j++)
            b[nb++] = in[i].t0 + in[i].tx[j];
    }
    qsort(b, nb, sizeof *b, dbl_cmp);
    size_t k = 0;
    for (size_t i = 0; i < nb; i++)
        if (b[i] > 0.0 && b[i] <= tend && (k == 0 || b[i] > b[k - 1] * (1 + 1e-14) + 1e-300))
            b[k++] = b[i];
    *bp = b;
    *nbp = k;
    return FL_EXIT_OK;
}

/* Add CVODE's counters to st (they restart from 0 at every CVodeReInit). */
static void add_stats(void *mem, ths_td_stats *st)
{
    long a = 0, b = 0, c = 0, d = 0;
    CVodeGetNumSteps(mem, &a);
    CVodeGetNumRhsEvals(mem, &b);
    CVodeGetNumJacEvals(mem, &c);
    CVodeGetNumLinSolvSetups(mem, &d);
    st->steps += a;
    st->rhs_evals += b;
    st->jac_evals += c;
    st->lin_setups += d;
}

static int cv_fail(fl_ctx *ctx, const char *what, int flag, double t)
{
    return fl_fail(ctx, FL_EXIT_NUMERIC, "CVODE %s failed (flag %d) at t = %.6g s", what, flag, t);
}

int ths_td_solve(fl_ctx *ctx, const ths_sys *s, const ths_rfa *f, const ths_ss *ss, size_t ni, const ths_input *in,
                 size_t nser, const ths_td_series *ser, size_t nnl, const ths_nl *nl, const ths_td_opts *o,
                 ths_result *res, ths_td_stats *st)
{
    memset(res, 0, sizeof *res);
    memset(st, 0, sizeof *st);
    size_t n = s->n, m = s->m, nlo = ss->nl, ns = ss->ns;
    for (size_t i = 0; i < ni; i++)
        if (in[i].type == THS_IMPULSE)
            return fl_fail(ctx, FL_EXIT_INPUT, "THSIN %ld: IMPULSE has no time-domain form in --td (use a short "
                           "ONECOS or a TABLE pulse)", in[i].id);
    for (size_t e = 0; e < nnl; e++)
        if (nl[e].col >= m)
            return fl_fail(ctx, FL_EXIT_INPUT, "TDNL %ld: column %zu beyond the %zu right-hand-side column(s)", nl[e].id,
                           nl[e].col + 1, m);
    if (!(o->dt > 0.0) || !(o->duration > 0.0))
        return fl_fail(ctx, FL_EXIT_INTERNAL, "ths_td_solve: dt and duration must be set");
    double tsteps = floor(o->duration / o->dt + 0.5);
    if (tsteps > 1e8)
        return fl_fail(ctx, FL_EXIT_INPUT, "--td: %g output samples: too many (dt %g, duration %g)", tsteps, o->dt,
                       o->duration);
    size_t nt = (size_t)tsteps + 1;
    td_user u = {.ss = ss, .ni = ni, .nser = nser, .nnl = nnl, .in = in, .ser = ser, .nl = nl,
                 .r = !s->rhs_control ? 1.0 / s->vel : 1.0, .ns = ns, .ntot = ns};
    SUNContext sctx = NULL;
    N_Vector y = NULL, yd = NULL;
    void *mem = NULL;
    SUNMatrix jm = NULL;
    SUNLinearSolver ls = NULL;
    double *bp = NULL;
    size_t nbp = 0;
    int r = FL_EXIT_OK, flag;
    u.irate = fl_malloc(ctx, nnl + 1, sizeof *u.irate);
    u.held = fl_calloc(ctx, nnl + 1, sizeof *u.held);
    u.sample_now = fl_calloc(ctx, nnl + 1, sizeof *u.sample_now);
    u.iroot = fl_calloc(ctx, nnl + 1, sizeof *u.iroot);
    u.dydr = fl_calloc(ctx, nnl + 1, sizeof *u.dydr);
    u.u = fl_calloc(ctx, 5 * m + 1, sizeof *u.u);
    u.dyu = fl_calloc(ctx, m + 1, sizeof *u.dyu);
    res->t = fl_malloc(ctx, nt, sizeof *res->t);
    res->q = fl_calloc(ctx, nt * n + 1, sizeof *res->q);
    res->l = fl_calloc(ctx, nt * nlo + 1, sizeof *res->l);
    res->f = fl_calloc(ctx, nt * m + 1, sizeof *res->f);
    if (!u.irate || !u.held || !u.sample_now || !u.iroot || !u.dydr || !u.u || !u.dyu || !res->t || !res->q || !res->l || !res->f) {
        r = ctx->status;
        goto done;
    }
    u.ud = u.u + m;
    u.y = u.u + 2 * m;
    u.yd = u.u + 3 * m;
    u.yy = u.u + 4 * m;
    size_t extra_nnz = 0, nroot = 0;
    for (size_t e = 0; e < nnl; e++) {
        u.iroot[e] = nroot;
        nroot += nl[e].type == THS_NL_TABLE ? nl[e].nt : nl[e].type == THS_NL_HOLD || nl[e].type == THS_NL_PRODUCT ? 0 : 2;
        u.irate[e] = SIZE_MAX;
        if (nl[e].type == THS_NL_RATE || nl[e].type == THS_NL_HYST) {
            u.irate[e] = u.ntot++;
            extra_nnz += ns + 1;
        }
    }
    /* netlist elements: their inputs depend on the state (dense Jacobian columns) */
    size_t ndense = 0;
    bool any_net = false;
    for (size_t e = 0; e < nnl; e++)
        any_net = any_net || nl[e].w;
    if (any_net) {
        u.n = n;
        u.pv = fl_calloc(ctx, 2 * nnl + 1, sizeof *u.pv);
        u.dense = fl_calloc(ctx, u.ntot + 1, sizeof *u.dense);
        u.dy = fl_calloc(ctx, m * u.ntot + 1, sizeof *u.dy);
        u.dzr = fl_calloc(ctx, nnl * u.ntot + 1, sizeof *u.dzr);
        u.dv = fl_calloc(ctx, 2 * u.ntot + 1, sizeof *u.dv);
        u.wx = fl_calloc(ctx, 2 * nnl * u.ntot + 1, sizeof *u.wx);
        if (!u.pv || !u.dense || !u.dy || !u.dzr || !u.dv || !u.wx) {
            r = ctx->status;
            goto done;
        }
        /* the state of q_i' (td_ss.c: after q, the rates of the coordinates with mass in their column, in order) */
        size_t iv = n;
        for (size_t i = 0; i < n; i++) {
            bool second = false;
            for (size_t k = 0; k < n; k++)
                second = second || s->m3[k + i * n] != 0.0 || f->a.f2[k + i * n] != 0.0;
            for (size_t e = 0; e < nnl; e++)
                for (size_t k = 0; nl[e].w && k < nl[e].nin; k++) {
                    double *wx = u.wx + (2 * e + k) * u.ntot, wq = nl[e].w[k * (2 * n + m) + i],
                           wv = nl[e].w[k * (2 * n + m) + n + i];
                    wx[i] = wq;
                    if (second)
                        wx[iv] = wv;
                    else if (wv != 0.0) {
                        r = fl_fail(ctx, FL_EXIT_INPUT, "--td: a nonlinear netlist element's input depends on the rate "
                                    "of the first-order coordinate %s (not a state): not supported", s->labels[i]);
                        goto done;
                    }
                }
            iv += second;
        }
        for (size_t e = 0; e < nnl; e++) {
            for (size_t k = 0; nl[e].w && k < nl[e].nin; k++)
                for (size_t j = 0; j < u.ntot; j++)
                    if (u.wx[(2 * e + k) * u.ntot + j] != 0.0)
                        u.dense[j] = true;
            if (nl[e].w && u.irate[e] != SIZE_MAX)
                u.dense[u.irate[e]] = true;
        }
        for (size_t j = 0; j < u.ntot; j++)
            ndense += u.dense[j];
        extra_nnz += ndense * u.ntot;
    }
    res->nt = nt;
    res->dt = o->dt;
    res->n = n;
    res->nl = nlo;
    res->m = m;
    double tend = (double)(nt - 1) * o->dt;
    if ((r = ths_td_breakpoints(ctx, ni, in, nser, ser, nnl, nl, tend, &bp, &nbp)))
        goto done;
    if (SUNContext_Create(NULL, &sctx)) {
        r = fl_fail(ctx, FL_EXIT_NUMERIC, "SUNContext_Create failed");
        goto done;
    }
    y = N_VNew_Serial((sunindextype)u.ntot, sctx);
    yd = N_VNew_Serial((sunindextype)u.ntot, sctx);
    mem = CVodeCreate(CV_BDF, sctx);
    jm = SUNSparseMatrix((sunindextype)u.ntot, (sunindextype)u.ntot,
                         (sunindextype)(ss->nnz + extra_nnz + u.ntot + 1), CSC_MAT, sctx);
    if (!y || !yd || !mem || !jm) {
        r = fl_fail(ctx, FL_EXIT_NOMEM, "CVODE: out of memory for %zu states", u.ntot);
        goto done;
    }
    N_VConst(0.0, y);
    ls = SUNLinSol_KLU(y, jm, sctx);
    if (!ls) {
        r = fl_fail(ctx, FL_EXIT_NUMERIC, "SUNLinSol_KLU failed");
        goto done;
    }
    if ((flag = CVodeInit(mem, td_rhs, 0.0, y)) || (flag = CVodeSStolerances(mem, o->rtol, o->atol)) ||
        (flag = CVodeSetUserData(mem, &u)) || (flag = CVodeSetMaxNumSteps(mem, o->max_steps)) ||
        (flag = CVodeSetLinearSolver(mem, ls, jm)) || (flag = CVodeSetJacFn(mem, td_jac)) ||
        (nroot && (flag = CVodeRootInit(mem, (int)nroot, td_roots))) ||
        /* the linear part's Jacobian is constant: evaluate it again only when the elements can change it */
        (!extra_nnz && !any_net && (flag = CVodeSetJacEvalFrequency(mem, 1000000000L)))) {
        r = cv_fail(ctx, "setup", flag, 0.0);
        goto done;
    }
    /* first samples of the holds at t = 0 */
    for (size_t e = 0; e < nnl; e++)
        u.sample_now[e] = nl[e].type == THS_NL_HOLD;
    inputs_at(&u, 0.0, N_VGetArrayPointer(y));
    clock_t c0 = clock();
    fl_progress pr;
    fl_progress_start(&pr, ctx, "time integration");
    double tcur = 0.0;
    size_t ib = 0;
    for (size_t j = 0; j < nt; j++) {
        double tj = (double)j * o->dt;
        res->t[j] = tj;
        while (tj - tcur > 1e-12 * fmax(1.0, tj)) {
            while (ib < nbp && bp[ib] <= tcur * (1 + 1e-14))
                ib++;
            /* CVODE runs on to the next breakpoint (or the end) and interpolates the outputs between its own
             * steps (CV_NORMAL), so the output step does not cut the integration step. With a sampled series
             * (THSTURB) u' is only continuous at the series' knots: stop at every output there as before. */
            double target = tj;
            bool at_bp = false;
            if (ib < nbp && bp[ib] <= tj * (1 + 1e-14)) {
                target = bp[ib];
                at_bp = true;
            }
            double stop = nser ? target : ib < nbp ? fmin(bp[ib], tend) : tend;
            if ((flag = CVodeSetStopTime(mem, stop))) {
                r = cv_fail(ctx, "CVodeSetStopTime", flag, tcur);
                goto done;
            }
            double tret = tcur;
            flag = CVode(mem, target, y, &tret, CV_NORMAL);
            if (flag < 0) {
                r = cv_fail(ctx, "integration", flag, tret);
                goto done;
            }
            tcur = tret;
            /* restart at a breakpoint (u' jumps) and at a switching of a nonlinear element */
            /* (CVODE returns CV_SUCCESS, not CV_TSTOP_RETURN, when the stop time is also the output time) */
            bool reached = at_bp && flag != CV_ROOT_RETURN && tcur >= target * (1 - 1e-14);
            if (reached || flag == CV_ROOT_RETURN) {
                add_stats(mem, st);
                if ((flag = CVodeReInit(mem, tcur, y))) {
                    r = cv_fail(ctx, "restart", flag, tcur);
                    goto done;
                }
                if (reached) {
                    /* a sampling instant of a hold: sample before restarting */
                    bool any = false;
                    for (size_t e = 0; e < nnl; e++) {
                        double k = floor(tcur / nl[e].tf + 0.5);
                        if (nl[e].type == THS_NL_HOLD && fabs(tcur - k * nl[e].tf) <= 1e-12 * fmax(1.0, tcur))
                            any = u.sample_now[e] = true;
                    }
                    if (any)
                        inputs_at(&u, tcur, N_VGetArrayPointer(y));
                    ib++;
                }
            }
        }
        const double *x = N_VGetArrayPointer(y);
        for (size_t i = 0; i < n; i++)
            res->q[j + i * nt] = x[i];
        /* inputs: the commands per column (before the nonlinear elements), in the input's own unit */
        inputs_at(&u, tj, x);
        for (size_t c = 0; c < m; c++)
            res->f[j + c * nt] = u.u[c];
        /* a netlist element's column: its output (td_nl.c puts it back as the coordinate 'nl NAME') */
        for (size_t e = 0; e < nnl; e++)
            if (nl[e].w)
                res->f[j + nl[e].col * nt] = u.y[nl[e].col];
        for (size_t i = 0; i < nlo; i++) {
            double lv = 0.0;
            for (size_t k = 0; k < ns; k++)
                lv += ss->cl[i + k * nlo] * x[k];
            for (size_t c = 0; c < m; c++)
                lv += u.r * (ss->dlu[i + c * nlo] * u.y[c] + ss->dld[i + c * nlo] * u.yd[c]);
            res->l[j + i * nt] = lv;
        }
        for (size_t i = 0; i < n; i++)
            if (!isfinite(res->q[j + i * nt])) {
                r = fl_fail(ctx, FL_EXIT_NUMERIC, "--td: non-finite coordinate %s at t = %g", s->labels[i], tj);
                goto done;
            }
        for (size_t i = 0; i < nlo; i++)
            if (!isfinite(res->l[j + i * nt])) {
                r = fl_fail(ctx, FL_EXIT_NUMERIC, "--td: non-finite load %s at t = %g", s->load_labels[i], tj);
                goto done;
            }
        if (j % 256 == 0)
            fl_progress_update(&pr, tj, tend);
    }
    fl_progress_end(&pr);
    st->cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    add_stats(mem, st);
    res->window = tend;
    r = FL_EXIT_OK;
done:
    if (mem)
        CVodeFree(&mem);
    if (ls)
        SUNLinSolFree(ls);
    if (jm)
        SUNMatDestroy(jm);
    if (y)
        N_VDestroy(y);
    if (yd)
        N_VDestroy(yd);
    if (sctx)
        SUNContext_Free(&sctx);
    free(bp);
    free(u.irate);
    free(u.held);
    free(u.sample_now);
    free(u.iroot);
    free(u.dydr);
    free(u.u);
    free(u.dyu);
    free(u.pv);
    free(u.dense);
    free(u.dy);
    free(u.dzr);
    free(u.dv);
    free(u.wx);
    if (r)
        ths_result_free(res);
    return r;
}
