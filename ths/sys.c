/*
 * sys.c - the equations of motion and load equations as ths uses them, and their frequency responses: thin calls
 * of libcommon's fl_eqs / fl_frf (the reader and solve of rha, so that both programs see the same aerodynamics,
 * rha's not-a-knot spline in k held beyond the table), and ths's own roots for the window and step.
 */
#include "ths.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ths_sys_read(fl_ctx *ctx, const char *eom_path, const char *loads_path, const char *deck_hash,
                 fl_matfile *into, ths_sys **out)
{
    int r = fl_eqs_read(ctx, eom_path, loads_path, FL_INTERP_SPLINE, deck_hash, into, out);
    if (!r && (*out)->lag)
        fl_info(ctx, "%s: lag-state form (ASTATE %zu states, %zu gust inputs, %zu Kussner filter states) used for the "
                "coordinates instead of the tabulated M4, M5, C3", eom_path, (*out)->lag->ns, (*out)->lag->ng,
                (*out)->lag->nf);
    return r;
}

ths_sys *ths_sys_new(fl_ctx *ctx, size_t n, size_t m, const double *m1, const double *m2, const double *m3,
                     double vel, double refc, bool rhs_gust, size_t nk, const ths_kdata *kd)
{
    ths_sys *s = fl_eqs_new(ctx, n, m, NULL, m1, m2, m3, 0.0, vel, 1.0, refc, nk, kd, FL_INTERP_SPLINE);
    if (s)
        s->rhs_control = !rhs_gust;
    return s;
}

int ths_sys_set_loads(fl_ctx *ctx, ths_sys *s, size_t nl, const double *l1, const double *l2, const double *l3,
                      size_t nk, const ths_kdata *kd)
{
    return fl_eqs_set_loads(ctx, s, nl, NULL, l1, l2, l3, nk, kd, FL_INTERP_SPLINE);
}

void ths_sys_free(ths_sys *s) { fl_eqs_free(s); }

bool ths_sys_constant(const ths_sys *s)
{
    return s->aero.nk <= 1 && s->gust.nk <= 1 && s->laero.nk <= 1 && s->lgust.nk <= 1;
}

double ths_sys_kmax(const ths_sys *s) { return s->aero.nk ? s->aero.k[s->aero.nk - 1] : 0.0; }

int ths_frf(fl_ctx *ctx, const ths_sys *s, double omega, double complex *hq, double complex *hl)
{
    size_t n = s->n, m = s->m, nl = s->nl, nout = n + nl;
    double complex *h = fl_malloc(ctx, nout * m, sizeof *h);
    if (!h)
        return FL_EXIT_NOMEM;
    int r = s->lag ? ths_frf_lag(ctx, s, I * omega, h) : fl_frf_at(ctx, s, omega, NULL, h, NULL, NULL);
    if (r == FL_EXIT_OK)
        for (size_t c = 0; c < m; c++) {
            memcpy(hq + c * n, h + c * nout, n * sizeof *h);
            if (nl && hl)
                memcpy(hl + c * nl, h + n + c * nout, nl * sizeof *h);
        }
    free(h);
    return r;
}

/*
 * Roots of the pencil A - lambda E, E = [I 0; 0 M3], A = [0 I; -K -C], by shift-invert: mu = eig((A - sigma E)^-1 E)
 * = 1 / (lambda - sigma), so that eqmod's descriptor systems (first-order control coordinates with MHH zero in
 * their columns: infinite roots, mu = 0) need no invertible mass matrix. Infinite roots are dropped.
 * K = M1 + M4(k0), C = M2 + M5(k0) at the first tabulated k0 (M5 at k = 0 by the contract's rule: fl_ktab m5first).
 */
int ths_roots(fl_ctx *ctx, const ths_sys *s, double complex *roots, size_t *nroots)
{
    if (s->lag)
        return ths_lag_roots(ctx, s, roots, nroots);
    size_t n = s->n;
    *nroots = 0;
    double complex *a0 = fl_malloc(ctx, n * n, sizeof *a0);
    double *kk = fl_malloc(ctx, n * n, sizeof *kk), *bb = fl_malloc(ctx, n * n, sizeof *bb);
    int r = FL_EXIT_NOMEM;
    if (!a0 || !kk || !bb)
        goto done;
    /* M3 s^2 + (M2 + M5) s + M1 + Re A(k0): the aerodynamics at the first tabulated k (the only one of
     * constant-coefficient equations), the pencil of libcommon's shift-and-invert root finder */
    double wk = 2.0 * s->vel / s->refc;
    fl_ktab_eval(&s->aero, s->aero.nk ? s->aero.k[0] : 0.0, wk, a0, NULL);
    const double *m5 = s->aero.nk ? s->aero.m5first : NULL;
    for (size_t i = 0; i < n * n; i++) {
        kk[i] = s->m1[i] + creal(a0[i]);
        bb[i] = s->m2[i] + (m5 ? m5[i] : 0.0);
    }
    char *what = fl_asprintf(ctx, "first-order form of the equations of %s at MACH = %g, V = %g",
                             s->path ? s->path : "-", s->mach, s->vel);
    if (!what)
        goto done;
    bool singular = false;
    r = fl_pencil_roots(ctx, n, kk, bb, s->m3, roots, nroots, &singular, what);
    free(what);
    if (r == FL_EXIT_OK && singular)
        r = fl_fail(ctx, FL_EXIT_NUMERIC, "%s (MACH = %g, V = %g): the equations' first-order form (KHH, BHH, "
                    "MHH and the aerodynamics at k = 0) is singular at every trial shift: no stiffness, damping or "
                    "mass on some coordinate?", s->path ? s->path : "equations", s->mach, s->vel);
done:
    free(a0);
    free(kk);
    free(bb);
    return r;
}

/*
 * Frequency responses at a complex s = sigma + i omega for constant-coefficient equations (one tabulated k at most
 * per table): Z(s) = M1 + M4 + s (M2 + M5) + s^2 M3, H_L = (LM1 + LM4 + s (LM2 + LM5) + s^2 LM3) H_q + r LC3, the
 * analytic continuation of the FRF (for s = i omega it is fl_frf_at). h: nout x m. Used by the exponential window.
 */
char *ths_solve_label(fl_ctx *ctx, const ths_sys *s, double complex sv, const char *what)
{
    return fl_asprintf(ctx, "equations of %s at MACH = %g, V = %g, s = %.6g%+.6gi rad/s: %s", s->path ? s->path : "-",
                       s->mach, s->vel, creal(sv), cimag(sv), what);
}

int ths_frf_s(fl_ctx *ctx, const ths_sys *s, double complex sv, double complex *h)
{
    if (s->lag)
        return ths_frf_lag(ctx, s, sv, h);
    size_t n = s->n, m = s->m, nl = s->nl, nout = n + nl;
    if (!ths_sys_constant(s))
        return fl_fail(ctx, FL_EXIT_INTERNAL, "ths_frf_s: the aerodynamics depend on k");
    double wk = 2.0 * s->vel / s->refc, r = s->rhs_control ? 1.0 : 1.0 / s->vel;
    double complex *z = fl_malloc(ctx, n * n, sizeof *z), *c = fl_malloc(ctx, n * m, sizeof *c);
    double complex *la = fl_malloc(ctx, nl ? nl * n : 1, sizeof *la), *lc = fl_malloc(ctx, nl ? nl * m : 1, sizeof *lc);
    int rc = FL_EXIT_NOMEM;
    if (!z || !c || !la || !lc)
        goto done;
    /* at k = 0 the tables give Re A = M4 (Im A = 0) and C; M5 is the table's (first = only) knot's */
    fl_ktab_eval(&s->aero, 0.0, wk, z, NULL);
    fl_ktab_eval(&s->gust, 0.0, wk, NULL, c);
    for (size_t i = 0; i < n * n; i++)
        z[i] = creal(z[i]) + s->m1[i] + sv * (s->m2[i] + (s->aero.nk ? s->aero.m5first[i] : 0.0)) +
               sv * sv * s->m3[i];
    for (size_t i = 0; i < n * m; i++)
        c[i] *= r;
    char *what = ths_solve_label(ctx, s, sv, "Z(s) of the exponential window");
    if (!what)
        goto done;
    rc = fl_solve_complex(ctx, n, z, m, c, what);
    free(what);
    if (rc)
        goto done;
    for (size_t j = 0; j < m; j++)
        memcpy(h + j * nout, c + j * n, n * sizeof *h);
    if (nl) {
        fl_ktab_eval(&s->laero, 0.0, wk, la, NULL);
        fl_ktab_eval(&s->lgust, 0.0, wk, NULL, lc);
        for (size_t i = 0; i < nl * n; i++)
            la[i] = creal(la[i]) + (s->l1 ? s->l1[i] : 0.0) +
                    sv * ((s->l2 ? s->l2[i] : 0.0) + (s->laero.nk ? s->laero.m5first[i] : 0.0)) +
                    sv * sv * (s->l3 ? s->l3[i] : 0.0);
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < nl; i++)
                h[n + i + j * nout] = r * lc[i + j * nl];
        fl_gemm_complex('N', 'N', nl, m, n, 1.0, la, nl, h, nout, 1.0, h + n, nout);
    }
    rc = FL_EXIT_OK;
done:
    free(z);
    free(c);
    free(la);
    free(lc);
    return rc;
}
