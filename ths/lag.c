/*
 * lag.c - frequency responses of eom's lag-state form (docs/ths.md section 1.1): x' = A x + B v, x = [q; q'; lags],
 * v_i = K(s) e^{-s tau_i} alpha_g with the Kussner filter K(s) = KD + KC (sI - KA)^{-1} KB, alpha_g = w_g / V. Its
 * transfer function is exact at any complex s (no interpolation in k), so it serves the ordinary transform (s = i
 * omega) and the exponential window of free rigid-body coordinates alike.
 */
#include "ths.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* K(s) of the Kussner filter (KD without one). */
static int kussner(fl_ctx *ctx, const ths_sys *s, double complex sv, double complex *k)
{
    const fl_lagstate *l = s->lag;
    *k = l->kd;
    if (l->nf == 0)
        return FL_EXIT_OK;
    size_t nf = l->nf;
    double complex *z = fl_malloc(ctx, nf * nf, sizeof *z), *b = fl_malloc(ctx, nf, sizeof *b);
    int r = FL_EXIT_NOMEM;
    char *what = ths_solve_label(ctx, s, sv, "Kussner filter (sI - KUSSA)");
    if (z && b && what) {
        for (size_t j = 0; j < nf; j++) {
            for (size_t i = 0; i < nf; i++)
                z[i + j * nf] = (i == j ? sv : 0.0) - l->ka[i + j * nf];
            b[j] = l->kb[j];
        }
        if (!(r = fl_solve_complex(ctx, nf, z, 1, b, what)))
            for (size_t j = 0; j < nf; j++)
                *k += l->kc[j] * b[j];
    }
    free(what);
    free(z);
    free(b);
    return r;
}

int ths_frf_lag(fl_ctx *ctx, const ths_sys *s, double complex sv, double complex *h)
{
    const fl_lagstate *l = s->lag;
    size_t n = s->n, nl = s->nl, ns = l->ns, nout = n + nl;
    if (s->m != 1 || s->rhs_control)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: the lag-state form (ASTATE) is per unit gust angle: one gust column",
                       s->path);
    double wk = 2.0 * s->vel / s->refc, r = 1.0 / s->vel;
    bool real_freq = creal(sv) == 0.0;
    if (!real_freq && (s->laero.nk > 1 || s->lgust.nk > 1))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: load equations with k-dependent aerodynamic terms (LM4, LM5, LC3 at "
                       "several k) have no continuation to complex frequencies (exponential window)", s->load_path);
    double complex *z = fl_malloc(ctx, ns * ns, sizeof *z), *x = fl_calloc(ctx, ns, sizeof *x);
    double complex *la = fl_malloc(ctx, nl ? nl * n : 1, sizeof *la), *lc = fl_malloc(ctx, nl ? nl : 1, sizeof *lc);
    int rc = FL_EXIT_NOMEM;
    if (!z || !x || !la || !lc)
        goto done;
    double complex ks;
    if ((rc = kussner(ctx, s, sv, &ks)))
        goto done;
    for (size_t j = 0; j < ns; j++)
        for (size_t i = 0; i < ns; i++)
            z[i + j * ns] = (i == j ? sv : 0.0) - l->a[i + j * ns];
    for (size_t g = 0; g < l->ng; g++) {
        double complex v = r * ks * cexp(-sv * l->delay[g]);
        for (size_t i = 0; i < ns; i++)
            x[i] += l->b[i + g * ns] * v;
    }
    char *what = ths_solve_label(ctx, s, sv, "lag-state form (sI - ASTATE)");
    if (!what)
        goto done;
    rc = fl_solve_complex(ctx, ns, z, 1, x, what);
    free(what);
    if (rc)
        goto done;
    for (size_t i = 0; i < n; i++)
        h[i] = x[i];
    if (nl) {
        /* H_L = LM1 q + LM2 q' + LM3 q'' + LA q + r LC3, q' = x[n..2n), q'' = s q' */
        double k = real_freq ? cimag(sv) / wk : 0.0;
        fl_ktab_eval(&s->laero, k, wk, la, NULL);
        fl_ktab_eval(&s->lgust, k, wk, NULL, lc);
        for (size_t i = 0; i < nl; i++) {
            double complex v = r * lc[i];
            for (size_t j = 0; j < n; j++) {
                size_t ij = i + j * nl;
                double complex a = real_freq ? la[ij]
                                             : creal(la[ij]) + sv * (s->laero.nk ? s->laero.m5first[ij] : 0.0);
                v += ((s->l1 ? s->l1[ij] : 0.0) + a) * x[j] + (s->l2 ? s->l2[ij] : 0.0) * x[n + j] +
                     (s->l3 ? s->l3[ij] : 0.0) * sv * x[n + j];
            }
            h[n + i] = v;
        }
    }
    (void)nout;
    rc = FL_EXIT_OK;
done:
    free(z);
    free(x);
    free(la);
    free(lc);
    return rc;
}

int ths_lag_roots(fl_ctx *ctx, const ths_sys *s, double complex *roots, size_t *nroots)
{
    const fl_lagstate *l = s->lag;
    *nroots = 0;
    int r = fl_eig_real(ctx, l->ns, l->a, roots, NULL, "lag-state form ASTATE");
    if (!r && l->nf)
        r = fl_eig_real(ctx, l->nf, l->ka, roots + l->ns, NULL, "Kussner filter KUSSA");
    if (!r)
        *nroots = l->ns + l->nf;
    return r;
}
