/*
 * test_flexstab_nonplanar.c - nonplanar surfaces at M > 1 (docs/flexstab.md, "Nonplanar surfaces at M > 1"):
 * linear supersonic theory is invariant under a rotation of a surface about the flight direction, and a wing with
 * dihedral Gamma is, to the first order of linear theory, its developed (unfolded) planform.
 *   - rotation invariance (M 2, rectangle chord 1, span 2, 4 x 4 boxes, full model): the same panel as a vertical
 *     fin (normal -y) gives CY_beta = -CL_alpha, Cn_beta = -Cm_alpha (REFB = REFC), Cl_beta = Cl_alpha of the
 *     horizontal panel (its rolling moment about x: the fin's z is the wing's y), 1e-12 relative;
 *   - dihedral 10, 30 deg (two panels meeting at y = 0, developed span 2 each, 8 x 8 boxes; M 2 and M 1.5):
 *     CL_alpha = cos^2(Gamma) CL_alpha(0) (normalwash cos Gamma, force along the normal cos Gamma, the developed AIC
 *     the flat one's), 1e-12; Cm_q likewise; the half model (SYMXZ = 1, the image as the developed other half) equals
 *     the full model, 1e-12;
 *   - non-coplanar surfaces that are not parallel do not interact at M > 1 (the documented limit): a wing with a
 *     fin gives the wing's CL_alpha and the fin's CY_beta alone, 1e-12;
 *   - parallel planes interact by the regular offset kernel: test_parallel_kernel, test_parallel_surfaces.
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
#include "test_flexstab_fixture.h"

static fl_matrix *run(const char *head, const char *panels)
{
    char deck[2048], msg[512];
    snprintf(deck, sizeof deck, "BEGIN BULK\n%sPAERO1,1\n%s", head, panels);
    fl_matrix *t = table(deck, msg, sizeof msg);
    if (!t)
        printf("flexstab: %s\n", msg);
    assert_non_null(t);
    return t;
}

static void close_rel(double a, double b, double tol, const char *what)
{
    printf("%-40s %.12g vs %.12g\n", what, a, b);
    assert_true(fabs(a - b) <= tol * fmax(fabs(b), 1e-300));
}

static void test_rotation_invariance(void **state)
{
    (void)state;
    const char *head = "AEROS,0,0,1.,1.,2.\nTRIM,1,2.0\n";
    fl_matrix *h = run(head, "CAERO1,1,1,,4,4\n,0.,0.,0.,1.,0.,2.,0.,1.\n");
    fl_matrix *v = run(head, "CAERO1,1,1,,4,4\n,0.,0.,0.,1.,0.,0.,2.,1.\n");
    close_rel(get(v, "CY", "SIDES"), -get(h, "CL", "ANGLEA"), 1e-12, "fin CY_beta = -CL_alpha");
    close_rel(get(v, "Cn", "SIDES"), -get(h, "Cm", "ANGLEA"), 1e-12, "fin Cn_beta = -Cm_alpha");
    close_rel(get(v, "Cl", "SIDES"), get(h, "Cl", "ANGLEA"), 1e-12, "fin Cl_beta = Cl_alpha of the wing");
    fl_matrix_free(h);
    fl_matrix_free(v);
}

/* a wing of two panels with dihedral gam_deg (developed span 2 each, chord 1), full model or half model */
static fl_matrix *dihedral_wing(double mach, double gam_deg, bool half)
{
    double g = gam_deg * M_PI / 180, cy = 2 * cos(g), cz = 2 * sin(g);
    char head[256], pan[512];
    snprintf(head, sizeof head, "AEROS,0,0,1.,4.,8.%s\nTRIM,1,%g\n", half ? ",1" : "", mach);
    int k = snprintf(pan, sizeof pan, "CAERO1,1,1,,8,8\n,0.,0.,0.,1.,0.,%.17g,%.17g,1.\n", cy, cz);
    if (!half)   /* left panel: P1 outboard -> P4 inboard keeps the normal up */
        snprintf(pan + k, sizeof pan - (size_t)k, "CAERO1,101,1,,8,8\n,0.,%.17g,%.17g,1.,0.,0.,0.,1.\n", -cy, cz);
    return run(head, pan);
}

static void test_dihedral(void **state)
{
    (void)state;
    static const double mach[2] = {2.0, 1.5};
    for (int i = 0; i < 2; i++) {
        fl_matrix *f0 = dihedral_wing(mach[i], 0, false);
        for (double gam = 10; gam <= 30; gam += 20) {
            fl_matrix *f = dihedral_wing(mach[i], gam, false), *hm = dihedral_wing(mach[i], gam, true);
            double c2 = pow(cos(gam * M_PI / 180), 2);
            char what[80];
            snprintf(what, sizeof what, "M %g, dihedral %g: CL_alpha / cos^2", mach[i], gam);
            close_rel(get(f, "CL", "ANGLEA") / c2, get(f0, "CL", "ANGLEA"), 1e-12, what);
            snprintf(what, sizeof what, "M %g, dihedral %g: Cm_q / cos^2", mach[i], gam);
            close_rel(get(f, "Cm", "PITCH") / c2, get(f0, "Cm", "PITCH"), 1e-12, what);
            snprintf(what, sizeof what, "M %g, dihedral %g: half model CL_alpha", mach[i], gam);
            close_rel(get(hm, "CL", "ANGLEA"), get(f, "CL", "ANGLEA"), 1e-12, what);
            fl_matrix_free(f);
            fl_matrix_free(hm);
        }
        fl_matrix_free(f0);
    }
}

static void test_noncoplanar_no_interference(void **state)
{
    (void)state;
    const char *head = "AEROS,0,0,1.,4.,8.\nTRIM,1,2.0\n";
    const char *wing = "CAERO1,1,1,,4,4\n,0.,0.,0.,1.,0.,2.,0.,1.\nCAERO1,101,1,,4,4\n,0.,-2.,0.,1.,0.,0.,0.,1.\n";
    const char *fin = "CAERO1,201,1,,4,4\n,0.5,0.,0.1,1.,1.,0.,1.5,1.\n";
    char both[512];
    snprintf(both, sizeof both, "%s%s", wing, fin);
    fl_matrix *w = run(head, wing), *f = run(head, fin), *wf = run(head, both);
    close_rel(get(wf, "CL", "ANGLEA"), get(w, "CL", "ANGLEA"), 1e-12, "wing + fin CL_alpha = wing's");
    close_rel(get(wf, "CY", "SIDES"), get(f, "CY", "SIDES"), 1e-12, "wing + fin CY_beta = fin's");
    fl_matrix_free(w);
    fl_matrix_free(f);
    fl_matrix_free(wf);
}

/* The parallel-plane kernel (fs_sup_influence_offset): an infinite strip of uniform DCp (span 100, chord 1, M 2)
 * seen a distance h off its plane: w = B DCp / 4 between the Mach lines from its leading and trailing edges
 * (x - B h in (0, 1)), 0 elsewhere (2-D linear theory: the perturbation is carried along the characteristics),
 * 1e-9; and the h -> 0 limit on a swept finite box is the planar kernel, second order (2e-6 at h = 1e-4). */
static void test_parallel_kernel(void **state)
{
    (void)state;
    double B = sqrt(3.0);
    fs_box s = {0};
    s.lle[0][1] = -50, s.lle[1][1] = 50;
    s.lte[0][0] = s.lte[1][0] = 1, s.lte[0][1] = -50, s.lte[1][1] = 50;
    for (double h = 0.1; h < 0.7; h += 0.2)
        for (double x = 0.05; x < 2.5; x += 0.3) {
            double p[2] = {x, 0.3}, w = fs_sup_influence_offset(&s, p, h, B), u = x - B * h;
            bool zone = u > 0 && u < 1;
            assert_true(fabs(w - (zone ? B / 4 : 0.0)) < 1e-9);
            assert_true(fabs(fs_sup_influence_offset(&s, p, -h, B) - w) < 1e-12);
        }
    fs_box f = {0};
    f.lle[1][0] = 0.3, f.lle[1][1] = 0.5;
    f.lte[0][0] = 0.25, f.lte[1][0] = 0.55, f.lte[1][1] = 0.5;
    static const double pts[2][2] = {{1.3, 0.7}, {0.5, 0.2}};
    for (int k = 0; k < 2; k++) {
        size_t dg = 0;
        double w0 = fs_sup_influence(&f, pts[k], B, &dg), e3 = fabs(fs_sup_influence_offset(&f, pts[k], 1e-3, B) - w0),
               e4 = fabs(fs_sup_influence_offset(&f, pts[k], 1e-4, B) - w0);
        printf("offset kernel -> planar %.12g: error %.3g (h 1e-3), %.3g (h 1e-4)\n", w0, e3, e4);
        assert_true(e4 < 2e-6 * fabs(w0) && e3 / e4 > 50);
    }
}

/* Per unit DCp, the closed form of the parallel-plane kernel of a rectangular box (unswept edges, m = 0): an edge
 * at x_e, A = x - x_e, gives G = [-t S / r^2] - B [asin(t / rho)] over the part of the edge with |t| < rho,
 * rho^2 = A^2 / B^2 - h^2 (S = B sqrt(rho^2 - t^2)), and w = -(G(LE) - G(TE)) / 4 pi (docs/flexstab.md "Nonplanar
 * surfaces at M > 1"). */
static double rect_edge_G(double xe, double y0, double y1, const double p[2], double h, double B)
{
    double A = p[0] - xe, rho2 = A * A / (B * B) - h * h;
    if (A <= 0 || rho2 <= 0)
        return 0.0;
    double rho = sqrt(rho2), lo = fmax(y0 - p[1], -rho), hi = fmin(y1 - p[1], rho);
    if (hi <= lo)
        return 0.0;
    double G = -B * (asin(fmin(hi / rho, 1.0)) - asin(fmax(lo / rho, -1.0)));
    if (hi < rho)
        G -= hi * B * sqrt(rho2 - hi * hi) / (hi * hi + h * h);
    if (lo > -rho)
        G += lo * B * sqrt(rho2 - lo * lo) / (lo * lo + h * h);
    return G;
}

/* The parallel-plane kernel's quadrature (fs_sup_influence_offset) against that closed form, on a rectangular box
 * (chord 1, span 0.5, M 2) seen from points all round it at four heights, among them points whose Mach cone cuts
 * an edge within 1e-2 of its end (the case that once cost 1.7e8 integrand evaluations and lost 1.4e-7: the
 * round-off of S^2 near a Mach-cone end): 1e-12 of the strip value B/4. And additivity on a swept box: the box
 * split spanwise in two (its edges cut where the Mach cone need not be) gives the same influence, 1e-12. */
static void test_parallel_kernel_quadrature(void **state)
{
    (void)state;
    double B = sqrt(3.0), worst = 0, worst_split = 0;
    fs_box s = {0};
    s.lle[1][1] = 0.5;
    s.lte[0][0] = s.lte[1][0] = 1, s.lte[1][1] = 0.5;
    static const double hs[4] = {1e-4, 1e-2, 0.3, 1.0};
    size_t n = 0;
    for (int k = 0; k < 4; k++)
        for (double x = -0.3; x < 4.5; x += 0.173)
            for (double y = -2.3; y < 2.8; y += 0.0731) {
                double p[2] = {x, y}, h = hs[k];
                double exact = -(rect_edge_G(0, 0, 0.5, p, h, B) - rect_edge_G(1, 0, 0.5, p, h, B)) / (4 * M_PI);
                worst = fmax(worst, fabs(fs_sup_influence_offset(&s, p, h, B) - exact));
                n++;
            }
    /* the point of the 1.7e8 evaluations: A = 3.04, h = 0.3, the edge's end 0.0106 inside the Mach cone */
    double p0[2] = {3.04, -1.71875}, e0 = -(rect_edge_G(0, 0, 0.5, p0, 0.3, B) - rect_edge_G(1, 0, 0.5, p0, 0.3, B)) /
                                          (4 * M_PI);
    worst = fmax(worst, fabs(fs_sup_influence_offset(&s, p0, 0.3, B) - e0));
    fs_box f = {0}, f1 = {0}, f2 = {0};   /* swept: LE 0 -> (0.3, 0.5), TE 0.25 -> (0.55, 0.5); cut at span 0.2 */
    f.lle[1][0] = 0.3, f.lle[1][1] = 0.5;
    f.lte[0][0] = 0.25, f.lte[1][0] = 0.55, f.lte[1][1] = 0.5;
    f1 = f, f2 = f;
    f1.lle[1][0] = f2.lle[0][0] = 0.12, f1.lle[1][1] = f2.lle[0][1] = 0.2;
    f1.lte[1][0] = f2.lte[0][0] = 0.37, f1.lte[1][1] = f2.lte[0][1] = 0.2;
    for (int k = 0; k < 4; k++)
        for (double x = -0.2; x < 3.0; x += 0.137)
            for (double y = -1.5; y < 2.0; y += 0.0917) {
                double p[2] = {x, y}, h = hs[k];
                double w = fs_sup_influence_offset(&f, p, h, B),
                       w12 = fs_sup_influence_offset(&f1, p, h, B) + fs_sup_influence_offset(&f2, p, h, B);
                worst_split = fmax(worst_split, fabs(w - w12));
            }
    printf("offset kernel quadrature: %zu points, largest error against the closed form %.3g of B/4; swept box = "
           "its two halves within %.3g of B/4\n", n + 1, worst / (B / 4), worst_split / (B / 4));
    assert_true(worst < 1e-12 * B / 4);
    assert_true(worst_split < 1e-12 * B / 4);
}

/* Two parallel wings (biplane, M 2, chord 1, span 2 each side): with B h > c no point of one wing lies in the
 * Mach cone of the other: CL_alpha = 2 x the single wing's (1e-12); at c/2 < B h < c the 2-D wave picture leaves
 * the lift of the first B h of each chord: CL_alpha / (2 x single) = B h / c (found 0.505 vs 0.520; 5 % for the tips);
 * the upper and lower arrangement are mirror images: equal (1e-12); and a tail 1e-4 chord off the wing plane
 * equals the coplanar tail (continuity of the parallel kernel, 1e-4). */
static void test_parallel_surfaces(void **state)
{
    (void)state;
    const char *head = "AEROS,0,0,1.,4.,8.,1\nTRIM,1,2.0\n";
    const char *w1 = "CAERO1,1,1,,8,4\n,0.,0.,0.,1.,0.,2.,0.,1.\n";
    char two[512];
    fl_matrix *one = run(head, w1);
    double c1 = get(one, "CL", "ANGLEA");
    snprintf(two, sizeof two, "%sCAERO1,101,1,,8,4\n,0.,0.,0.7,1.,0.,2.,0.7,1.\n", w1);   /* B h = 1.21 > 1 */
    fl_matrix *far = run(head, two);
    close_rel(get(far, "CL", "ANGLEA"), 2 * c1, 1e-12, "biplane, B h > c: CL_alpha = 2 x single");
    snprintf(two, sizeof two, "%sCAERO1,101,1,,8,4\n,0.,0.,0.3,1.,0.,2.,0.3,1.\n", w1);   /* B h = 0.52 */
    fl_matrix *near = run(head, two);
    /* 2-D linear theory: each plate's leading-edge wave meets the other plate at x = B h and cancels its lift from
     * there to 2 B h (the gap flow is already parallel to the plates): c/2 < B h < c leaves the fraction B h / c */
    double frac = get(near, "CL", "ANGLEA") / (2 * c1), bh = sqrt(3.0) * 0.3;
    printf("biplane, B h = %.4f c: CL_alpha / (2 x single) %.5f vs 2-D wave theory B h / c (tips: 5 %%)\n", bh, frac);
    assert_true(fabs(frac / bh - 1) < 0.05);
    snprintf(two, sizeof two, "%sCAERO1,101,1,,8,4\n,0.,0.,-0.3,1.,0.,2.,-0.3,1.\n", w1);
    fl_matrix *below = run(head, two);
    close_rel(get(below, "CL", "ANGLEA"), get(near, "CL", "ANGLEA"), 1e-12, "biplane above = below");
    const char *tail0 = "CAERO1,201,1,,8,4\n,2.5,0.,0.,0.8,2.5,1.5,0.,0.8\n",
               *tailh = "CAERO1,201,1,,8,4\n,2.5,0.,1e-4,0.8,2.5,1.5,1e-4,0.8\n";
    char a[512], b[512];
    snprintf(a, sizeof a, "%s%s", w1, tail0);
    snprintf(b, sizeof b, "%s%s", w1, tailh);
    fl_matrix *ta = run(head, a), *tb = run(head, b);
    close_rel(get(tb, "CL", "ANGLEA"), get(ta, "CL", "ANGLEA"), 1e-4, "tail 1e-4 c off the wing plane = coplanar");
    close_rel(get(tb, "Cm", "ANGLEA"), get(ta, "Cm", "ANGLEA"), 1e-4, "  Cm_alpha");
    fl_matrix_free(one);
    fl_matrix_free(far);
    fl_matrix_free(near);
    fl_matrix_free(below);
    fl_matrix_free(ta);
    fl_matrix_free(tb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotation_invariance),
        cmocka_unit_test(test_dihedral),
        cmocka_unit_test(test_noncoplanar_no_interference),
        cmocka_unit_test(test_parallel_kernel),
        cmocka_unit_test(test_parallel_kernel_quadrature),
        cmocka_unit_test(test_parallel_surfaces),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
