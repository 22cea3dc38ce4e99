/*
 * test_flexstab_elastic.c - quasi-static elastic derivatives and divergence of flexstab (fs_elastic):
 *   typical section: a rigid straight wing (AR 80, chord 1) on a torsion spring K about the elastic axis x_ea,
 *   at M = 2 with Ackeret's 2-D aerodynamics (CL_alpha = 4/B, aerodynamic centre at mid-chord):
 *     divergence q_D = K / (S CL_alpha e), e = x_ea - x_ac (Bisplinghoff, Ashley & Halfman, Aeroelasticity, 1955, ch. 8),
 *     lift effectiveness CL_alpha,elastic / CL_alpha = 1 / (1 - q/q_D);
 *   at M = 0.5 the same relations with the lattice's own CL_alpha and Cm_alpha about the elastic axis (1e-9):
 *     the modal route (K^-1 Qhh eigenvalues, (K - q Qhh) eta = q Qhx) against the derivative table.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fl.h"
#include "fl_linalg.h"
#include "../../flexstab/steady.h"
#include "../../flexstab/deriv.h"
#include "../../flexstab/input.h"
#include "../../flexstab/elastic.h"

typedef struct result {
    double cla_rigid, cma_rigid, cla_el, qdiv;   /* per rad, complete airplane; Cm about x_ea          */
    double cld_rigid, cmd_rigid, cld_el, qrev;   /* flap (when nflap > 0): CL_delta, Cm_delta about x_ea,
                                                    elastic CL_delta at q, CL reversal dynamic pressure  */
} result;

/* Half rectangular wing AR ar (chord 1) at Mach mach, pitch mode about x_ea with stiffness K = kfac; the
 * elastic pressures at q. With fb (free_body) the wing (mass mw, centre of gravity xw, inertia iw about it)
 * twists about x_ea relative to a body (mass mf at xf, inertia i_f) that carries no load; the rigid-body modes
 * come first: plunge (z = 1) and, with nrigid = 2, pitch about x0 (z = -(x - x0)); MHH of the two lumped bodies,
 * KHH = diag(0, (0,) K); with fb->no_mhh the modes are given without MHH (the refusal; the message in errmsg,
 * cla_el = NAN). With nflap > 0 the last nflap of the nc rows are a flap (a second CAERO1, AESURF FLAP, hinge
 * along y). */
typedef struct free_body {
    int nrigid;                /* 1: free to plunge (pitch restrained), 2: free in plunge and pitch          */
    double mw, iw, xw;         /* wing: mass, inertia about its c.g., c.g.                                  */
    double mf, i_f, xf;        /* the body the wing's torsion spring is attached to                          */
    double x0;                 /* pitch mode axis                                                          */
    bool no_mhh;
} free_body;

/* Generalized mass of lumped rigid bodies for modes z_i = a_i + b_i x on each: m (a_i + b_i x)(a_j + b_j x) + I b_i b_j. */
static void lumped_mass(double m, double in, double x, const double *a, const double *b, size_t h, double *mhh)
{
    for (size_t i = 0; i < h; i++)
        for (size_t j = 0; j < h; j++)
            mhh[i + j * h] += m * (a[i] + b[i] * x) * (a[j] + b[j] * x) + in * b[i] * b[j];
}

static result section_free(double ar, int ns, int nc, int nflap, double mach, double xea, double kfac, double q,
                           const free_body *fb, char *errmsg, size_t errlen)
{
    fl_ctx ctx;
    fl_ctx_init(&ctx, "test");
    ctx.log = NULL;
    char text[2048], flap[512] = "";
    double cm = 1.0 - (double)nflap / nc;   /* chord of the main panel */
    if (nflap > 0)   /* the flap: a second CAERO1 (boxes 1001...) behind the main panel, same group */
        snprintf(flap, sizeof flap, "CAERO1,1001,1,,%d,%d\n,%.17g,0.,0.,%.17g,%.17g,%.17g,0.,%.17g\n"
                 "AESURF,1,FLAP,0,10\nAELIST,10,1001,THRU,%d\n", ns, nflap, cm, 1 - cm, cm, ar / 2, 1 - cm,
                 1000 + ns * nflap);
    snprintf(text, sizeof text, "BEGIN BULK\nAEROS,0,100,1.0,%.17g,%.17g,1\nCORD2R,100,0,%.17g,0.,0.,%.17g,0.,1.\n"
             ",%.17g,0.,0.\nTRIM,1,%.17g\nPAERO1,1\nCAERO1,1,1,,%d,%d\n,0.,0.,0.,%.17g,0.,%.17g,0.,%.17g\n%s",
             ar, ar, xea, xea, xea + 1, mach, ns, nc - nflap, cm, ar / 2, cm, flap);
    fl_deck *d = NULL;
    assert_int_equal(fl_deck_read_string(&ctx, "wing", text, &d), FL_EXIT_OK);
    fs_case c;
    if (fs_case_from_deck(&ctx, d, &c))
        printf("%s\n", ctx.errmsg);
    assert_int_equal(ctx.status, FL_EXIT_OK);
    fs_model m;
    assert_int_equal(fs_model_init(&ctx, &m, c.boxes, c.symxz, c.symxy), FL_EXIT_OK);
    if (mach > 1 && fs_check_supersonic(&ctx, &m, c.boxes, mach))
        fail_msg("%s", ctx.errmsg);
    size_t n = m.n, ncol;
    double *a = malloc(n * n * sizeof *a), *w = malloc(n * 6 * sizeof *w), *p = malloc(n * 6 * sizeof *p);
    const char *lab[6];
    assert_int_equal(fs_assemble(&ctx, &m, mach, a), FL_EXIT_OK);
    fl_lu lu = {0};
    if (fl_lu_factor_real(&ctx, &lu, n, a, "AJJ"))
        fail_msg("%s", ctx.errmsg);
    fs_motion_normalwash(&c, &m, mach, w, lab, &ncol);
    /* the torsion mode: z_n = -theta (x - x_ea), slope -theta; with fb, rigid-body modes before it */
    size_t nr = fb ? (size_t)fb->nrigid : 0, h = nr + 1, it = nr;
    fs_modes mo;
    assert_int_equal(fs_modes_alloc(&ctx, n, h, &mo), FL_EXIT_OK);
    for (size_t j = 0; j < n; j++) {
        const fl_aerobox *bx = &c.boxes->box[j];
        mo.wd[j + it * n] = -(bx->dmid[0] - xea);
        mo.wc[j + it * n] = -(bx->coll[0] - xea);
        mo.s[j + it * n] = -1.0;
        if (nr >= 1)
            mo.wd[j] = mo.wc[j] = 1.0;
        if (nr == 2) {
            mo.wd[j + n] = -(bx->dmid[0] - fb->x0);
            mo.wc[j + n] = -(bx->coll[0] - fb->x0);
            mo.s[j + n] = -1.0;
        }
    }
    mo.khh[it + it * h] = kfac;
    if (fb && !fb->no_mhh) {
        /* z = a + b x per body: plunge (1, 0), pitch (x0, -1), twist (x_ea, -1) on the wing and 0 on the body */
        double aw[3] = {1, fb->x0, xea}, bw[3] = {0, -1, -1}, af[3] = {1, fb->x0, 0}, bf[3] = {0, -1, 0};
        aw[nr] = xea, bw[nr] = -1, af[nr] = 0, bf[nr] = 0;
        mo.mhh = calloc(h * h, sizeof *mo.mhh);
        assert_non_null(mo.mhh);
        lumped_mass(fb->mw, fb->iw, fb->xw, aw, bw, h, mo.mhh);
        lumped_mass(fb->mf, fb->i_f, fb->xf, af, bf, h, mo.mhh);
    }
    fs_modes_set_mach(c.boxes, mach, &mo);
    result r = {0};
    memcpy(p, w, n * ncol * sizeof *p);
    assert_int_equal(fl_lu_solve_real(&ctx, &lu, false, ncol, p), FL_EXIT_OK);
    fl_matrix *t = fs_stabder(&ctx, &c, &m, mach, p, lab, ncol);
    size_t kf = ncol - 1;   /* the flap column (last) */
    r.cla_rigid = t->re[0];
    r.cma_rigid = t->re[3];
    if (nflap > 0) {
        r.cld_rigid = t->re[0 + kf * 5];
        r.cmd_rigid = t->re[3 + kf * 5];
    }
    fl_matrix_free(t);
    fs_elastic_sys e;
    if (fb && fb->no_mhh) {
        assert_int_not_equal(fs_elastic_prepare(&ctx, &m, &mo, &lu, ncol, w, &e), FL_EXIT_OK);
        snprintf(errmsg, errlen, "%s", ctx.errmsg);
        r.cla_el = NAN;
        goto out;
    }
    assert_int_equal(fs_elastic_prepare(&ctx, &m, &mo, &lu, ncol, w, &e), FL_EXIT_OK);
    assert_int_equal(e.nrigid, nr);
    r.qdiv = e.qdiv;
    assert_int_equal(fs_elastic_solve(&ctx, &e, q, p), FL_EXIT_OK);
    t = fs_stabder(&ctx, &c, &m, mach, p, lab, ncol);
    r.cla_el = t->re[0];
    if (nflap > 0)
        r.cld_el = t->re[0 + kf * 5];
    fl_matrix_free(t);
    if (nflap > 0) {
        /* CL per unit modal displacement: the pressures e.p of the mode */
        const char *ml[1] = {"MODE 1"};
        t = fs_stabder(&ctx, &c, &m, mach, e.p, ml, 1);
        assert_int_equal(fs_reversal(&ctx, &e, kf, r.cld_rigid, &t->re[0], &r.qrev), FL_EXIT_OK);
        fl_matrix_free(t);
    }
    fs_elastic_sys_free(&e);
out:
    fs_modes_free(&mo);
    fl_lu_free(&lu);
    free(a);
    free(w);
    free(p);
    fs_model_free(&m);
    fs_case_free(&c);
    fl_ctx_done(&ctx);
    return r;
}

static result section_flap(double ar, int ns, int nc, int nflap, double mach, double xea, double kfac, double q)
{
    return section_free(ar, ns, nc, nflap, mach, xea, kfac, q, NULL, NULL, 0);
}

static result section(double ar, int ns, int nc, double mach, double xea, double kfac, double q)
{
    return section_flap(ar, ns, nc, 0, mach, xea, kfac, q);
}

static void test_typical_section_supersonic(void **state)
{
    (void)state;
    double B = sqrt(3.0), S = 40.0, e = 0.2, K = S * (4 / B) * e;   /* closed-form q_D = 1 */
    result r = section(80.0, 80, 8, 2.0, 0.7, K, 0.5);
    printf("M 2: q_D %.5f (closed form 1), CLa elastic/rigid at q = q_D/2: %.5f (closed form 2)\n", r.qdiv,
           r.cla_el / r.cla_rigid);
    assert_true(fabs(r.qdiv - 1) < 0.01);
    assert_true(fabs(r.cla_el / r.cla_rigid - 2) < 0.02);
    /* elastic axis ahead of the aerodynamic centre: no divergence, lift effectiveness below 1 */
    r = section(80.0, 80, 8, 2.0, 0.3, K, 0.5);
    printf("M 2, EA at 0.3 c: q_D %g, effectiveness %.5f (closed form 1/(1 + 0.5) = 0.6667)\n", r.qdiv,
           r.cla_el / r.cla_rigid);
    assert_true(isinf(r.qdiv));
    assert_true(fabs(r.cla_el / r.cla_rigid - 2.0 / 3.0) < 0.01);
}

static void test_typical_section_subsonic_consistency(void **state)
{
    (void)state;
    /* half model: forces of the modelled half = complete / 2; S_half = 2 */
    double K = 3.0, q = 0.7;
    result r = section(4.0, 8, 4, 0.5, 0.6, K, q);
    double qd = K / (2.0 * 1.0 * r.cma_rigid);     /* K / (S_half c Cm_alpha,EA) */
    double eff = 1 / (1 - q / qd);
    printf("M 0.5: q_D %.9g vs %.9g, effectiveness %.9g vs %.9g\n", r.qdiv, qd, r.cla_el / r.cla_rigid, eff);
    assert_true(r.cma_rigid > 0);
    assert_true(fabs(r.qdiv / qd - 1) < 1e-9);
    assert_true(fabs(r.cla_el / r.cla_rigid / eff - 1) < 1e-9);
}

static void test_flap_reversal_supersonic(void **state)
{
    (void)state;
    /* Typical section with a trailing-edge flap of chord fraction E on a torsion spring K (Bisplinghoff, Ashley &
     * Halfman 1955, ch. 8; Wright & Cooper, Introduction to Aircraft Aeroelasticity and Loads, 2007, sec. 8.3):
     * K theta = q S (e CL_delta + c CM_delta) delta + q S e CL_alpha theta, L = q S (CL_alpha theta + CL_delta delta)
     * gives  CL_delta,elastic / CL_delta = (1 - q/q_R) / (1 - q/q_D),  q_R = -K CL_delta / (S c CL_alpha CM_delta),
     * q_D = K / (S e CL_alpha), CM_delta about the aerodynamic centre (independent of e). Ackeret (M 2, B = sqrt 3):
     * CL_alpha = 4/B, CL_delta = 4E/B, the flap load at (1 - E/2) c, the a.c. at c/2: CM_delta = -(2E/B)(1 - E), so
     * q_R = K B / (2 S (1 - E)). AR 80 half wing, 8 rows, E = 1/4 (2 rows); K chosen for q_R = 1: 0.2 % (the
     * 3-D tip loss of AR 80 is 0.4 % on each derivative and cancels in part); the effectiveness at q = 0.25, 0.5,
     * 0.75 q_R against the closed form with the computed q_D: 1e-3, falling monotonically to 0 at q_R. */
    double B = sqrt(3.0), S = 40.0, E = 0.25, K = 2 * S * (1 - E) / B;   /* closed-form q_R = 1 */
    double prev = 1.0 + 1e-12;
    for (int i = 1; i <= 3; i++) {
        double q = 0.25 * i;
        result r = section_flap(80.0, 80, 8, 2, 2.0, 0.6, K, q);
        double eff = r.cld_el / r.cld_rigid, ref = (1 - q / 1.0) / (1 - q / r.qdiv);
        printf("M 2 flap E 1/4, EA 0.6c: q_R %.5f (closed form 1), q_D %.5f (closed form %.5f), CLd %.5f (%.5f), "
               "Cmd,EA %.5f; effectiveness at q %.2f: %.5f (closed form %.5f)\n", r.qrev, r.qdiv, K / (S * 4 / B * 0.1),
               r.cld_rigid, 4 * E / B, r.cmd_rigid, q, eff, ref);
        assert_true(fabs(r.qrev - 1) < 2e-3);
        assert_true(fabs(r.qdiv / (K / (S * 4 / B * 0.1)) - 1) < 5e-3);
        assert_true(fabs(eff - ref) < 1e-3);
        assert_true(eff < prev);
        prev = eff;
    }
    /* beyond q_R the flap works the wrong way */
    result r = section_flap(80.0, 80, 8, 2, 2.0, 0.6, K, 1.1);
    assert_true(r.cld_el / r.cld_rigid < 0);
}

static void test_flap_reversal_subsonic_consistency(void **state)
{
    (void)state;
    /* M 0.5, AR 4 half wing, 8 rows with a 2-row flap, EA at 0.4 c: the same relations in terms of the lattice's
     * own derivatives about the elastic axis, q_R = -K CL_delta / (S c (Cm_delta CL_alpha - Cm_alpha CL_delta))
     * (S = 2, the modelled half), 1e-9; the elastic CL_delta at q = q_R/2 against (1 - q/q_R)/(1 - q/q_D), 1e-9. */
    double K = 3.0;
    result r0 = section_flap(4.0, 8, 8, 2, 0.5, 0.4, K, 0.0);
    double qr = -K * r0.cld_rigid / (2.0 * (r0.cmd_rigid * r0.cla_rigid - r0.cma_rigid * r0.cld_rigid));
    result r = section_flap(4.0, 8, 8, 2, 0.5, 0.4, K, qr / 2);
    double ref = (1 - 0.5) / (1 - qr / 2 / r.qdiv);
    printf("M 0.5: q_R %.10g vs %.10g, q_D %g, effectiveness at q_R/2 %.10g vs %.10g\n", r.qrev, qr, r.qdiv,
           r.cld_el / r.cld_rigid, ref);
    assert_true(qr > 0 && fabs(r.qrev / qr - 1) < 1e-9);
    assert_true(fabs(r.cld_el / r.cld_rigid - ref) < 1e-9);
}

static void test_free_to_plunge_inertia_relief(void **state)
{
    (void)state;
    /* Free-to-plunge typical section (M 0.5, AR 4 half wing, EA at 0.4 c, K = 3): the wing (mass m_w, centre of
     * gravity d behind the EA) on a carriage m_c. Newton directly: the lift L accelerates the whole, a = L/(m_w + m_c);
     * the wing's d'Alembert force -m_w a at the c.g. twists it nose up by m_w a d about the EA, so
     *   K theta = q S c Cm_alpha,EA (alpha + theta) + (m_w d / (m_w + m_c)) q S CL_alpha (alpha + theta),
     *   CL_alpha,elastic / CL_alpha = 1 / (1 - q/q_D),  q_D = K / (S (c Cm_alpha,EA + (m_w/(m_w + m_c)) d CL_alpha))
     * (S = 2, the modelled half) against the mean-axes modal route with inertia relief: 1e-9. The c.g. on the EA
     * (d = 0) or an immovable carriage (m_c = 1e12): the restrained values (1e-9). K -> 1e9: the rigid values (1e-7).
     * Without MHH: refused. */
    double K = 3.0, q = 0.5, mw = 1.0, mc = 2.0, dd = 0.3;
    free_body fb = {.nrigid = 1, .mw = mw, .iw = 0.1, .xw = 0.4 + dd, .mf = mc, .i_f = 0.5, .xf = -1.0};
    result rr = section(4.0, 8, 4, 0.5, 0.4, K, q);
    result rf = section_free(4.0, 8, 4, 0, 0.5, 0.4, K, q, &fb, NULL, 0);
    double qd = K / (2.0 * (rf.cma_rigid + mw / (mw + mc) * dd * rf.cla_rigid)), eff = 1 / (1 - q / qd);
    printf("free to plunge: q_D %.10g vs %.10g (restrained %.6g), effectiveness %.10g vs %.10g (restrained %.6g)\n",
           rf.qdiv, qd, rr.qdiv, rf.cla_el / rf.cla_rigid, eff, rr.cla_el / rr.cla_rigid);
    assert_true(fabs(rf.qdiv / qd - 1) < 1e-9);
    assert_true(fabs(rf.cla_el / rf.cla_rigid / eff - 1) < 1e-9);
    assert_true(rf.qdiv < rr.qdiv);   /* c.g. aft of the EA: inertia relief lowers the divergence q */
    fb.xw = 0.4;
    result r0 = section_free(4.0, 8, 4, 0, 0.5, 0.4, K, q, &fb, NULL, 0);
    assert_true(fabs(r0.qdiv / rr.qdiv - 1) < 1e-9 && fabs(r0.cla_el / rr.cla_el - 1) < 1e-9);
    fb.xw = 0.4 + dd;
    fb.mf = 1e12;
    r0 = section_free(4.0, 8, 4, 0, 0.5, 0.4, K, q, &fb, NULL, 0);
    assert_true(fabs(r0.qdiv / rr.qdiv - 1) < 1e-9 && fabs(r0.cla_el / rr.cla_el - 1) < 1e-9);
    fb.mf = mc;
    r0 = section_free(4.0, 8, 4, 0, 0.5, 0.4, 1e9, q, &fb, NULL, 0);
    printf("K = 1e9: effectiveness - 1 = %.3g\n", r0.cla_el / r0.cla_rigid - 1);
    assert_true(fabs(r0.cla_el / r0.cla_rigid - 1) < 1e-7);
    char msg[512] = "";
    fb.no_mhh = true;
    section_free(4.0, 8, 4, 0, 0.5, 0.4, K, q, &fb, msg, sizeof msg);
    assert_non_null(strstr(msg, "1 rigid-body mode(s) (zero rows of KHH, the first mode 1): the free-free (inertia "
                                "relief) derivatives need the generalized mass MHH"));
}

static void test_free_airplane_plunge_pitch(void **state)
{
    (void)state;
    /* Free in plunge and pitch: the wing (m_w, I_w about its c.g. x_w) twists about the EA x_ea relative to a
     * fuselage (m_f, I_f, x_f) that carries no air load; rigid-body modes plunge and pitch about x0. Newton
     * directly (independent of the modal algebra): with u = alpha + theta, L = q S CL_alpha u and the nose-up
     * moment about x0 M_0 = q S c Cm_alpha,0 u, the accelerations a (of x0) and phi'' (nose up) solve
     *   sum_b m_b zdd_b = L,  sum_b (-(x_b - x0)) m_b zdd_b + (I_w + I_f) phi'' = M_0,  zdd_b = a - phi'' (x_b - x0);
     * the wing's d'Alembert loads twist it: K theta = M_EA + m_w zdd_w (x_w - x_ea) - I_w phi'', M_EA = M_0 +
     * (x_ea - x0) L, so theta = q G alpha / (K - q G), q_D = K / G (G per unit q u) and the effectiveness
     * 1/(1 - q/q_D): 1e-9 against the mean-axes route. The derivative table's reference point is x_ea (0.4). */
    double K = 3.0, q = 0.4, xea = 0.4, x0 = 0.4;
    free_body fb = {.nrigid = 2, .mw = 1.0, .iw = 0.05, .xw = 0.65, .mf = 3.0, .i_f = 2.0, .xf = -0.8, .x0 = x0};
    result rf = section_free(4.0, 8, 4, 0, 0.5, xea, K, q, &fb, NULL, 0);
    double S = 2.0, c = 1.0, cla = rf.cla_rigid, cm_ea = rf.cma_rigid, cm_0 = cm_ea - (xea - x0) / c * cla;
    /* per unit q u: L = S cla, M_0 = S c cm_0; unknowns a, phi'' */
    double L = S * cla, M0 = S * c * cm_0, mt = fb.mw + fb.mf;
    double sx = fb.mw * (fb.xw - x0) + fb.mf * (fb.xf - x0), sxx = fb.mw * pow(fb.xw - x0, 2) + fb.mf * pow(fb.xf - x0, 2);
    /* force: mt a - sx phi = L; moment: -sx a + (sxx + I) phi = M0 */
    double i_t = fb.iw + fb.i_f, det = mt * (sxx + i_t) - sx * sx;
    double acc = (L * (sxx + i_t) + sx * M0) / det, phi = (mt * M0 + sx * L) / det;
    double zw = acc - phi * (fb.xw - x0), G = S * c * cm_ea + fb.mw * zw * (fb.xw - xea) - fb.iw * phi;
    double qd = K / G, eff = 1 / (1 - q / qd);
    printf("free airplane (plunge + pitch): q_D %.10g vs Newton %.10g, effectiveness %.10g vs %.10g\n", rf.qdiv, qd,
           rf.cla_el / rf.cla_rigid, eff);
    assert_true(fabs(rf.qdiv / qd - 1) < 1e-9);
    assert_true(fabs(rf.cla_el / rf.cla_rigid / eff - 1) < 1e-9);
}

/* A singular elastic solve names the modes file, the Mach number and the dynamic pressure (issue 17): one
 * mode with KHH = 0 at Q = 0, and the bordered control-reversal matrix [K 0; c_eta c] with K = 0. */
static void test_singular_solve_names_file_and_condition(void **state)
{
    (void)state;
    fl_ctx ctx;
    fl_ctx_init(&ctx, "flexstab");
    ctx.log = NULL;
    double p[1] = {1}, dcp0[1] = {1}, qhh[1] = {1}, qhx[1] = {1}, khh[1] = {0}, dcp[1];
    fs_elastic_sys e = {.n = 1, .h = 1, .ncol = 1, .p = p, .dcp0 = dcp0, .qhh = qhh, .qhx = qhx, .khh = khh,
                        .qdiv = INFINITY, .path = "m.flm", .mach = 0.8};
    assert_int_equal(fs_elastic_solve(&ctx, &e, 0.0, dcp), FL_EXIT_NUMERIC);
    if (!strstr(ctx.errmsg, "elastic system of m.flm at MACH = 0.8, Q = 0: K - q Qhh"))
        fail_msg("'%s'", ctx.errmsg);
    double ceta[1] = {1}, qrev;
    assert_int_equal(fs_reversal(&ctx, &e, 0, 1.0, ceta, &qrev), FL_EXIT_NUMERIC);
    if (!strstr(ctx.errmsg, "elastic system of m.flm at MACH = 0.8: bordered KHH (control reversal)"))
        fail_msg("'%s'", ctx.errmsg);
    fl_ctx_done(&ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_typical_section_supersonic),
        cmocka_unit_test(test_typical_section_subsonic_consistency),
        cmocka_unit_test(test_flap_reversal_supersonic),
        cmocka_unit_test(test_flap_reversal_subsonic_consistency),
        cmocka_unit_test(test_free_to_plunge_inertia_relief),
        cmocka_unit_test(test_free_airplane_plunge_pitch),
        cmocka_unit_test(test_singular_solve_names_file_and_condition),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
