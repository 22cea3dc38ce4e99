/*
 * steady.c - steady AIC of flexstab (see steady.h and docs/flexstab.md for the formulation).
 */
#include "steady.h"
#include "bodies.h"
#include "fl_alloc.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int fs_model_init(fl_ctx *ctx, fs_model *m, const fl_aerobox_set *b, int symxz, int symxy)
{
    memset(m, 0, sizeof *m);
    m->n = b->nbox;
    m->symxz = symxz;
    m->symxy = symxy;
    m->set = b;
    m->bodies = b->nbody > 0;
    if (!(m->box = fl_calloc(ctx, b->nbox, sizeof *m->box)))
        return ctx->status;
    for (size_t i = 0; i < b->nbox; i++) {
        const fl_aerobox *x = &b->box[i];
        fs_box *s = &m->box[i];
        memcpy(s->le[0], x->corner[0], sizeof s->le[0]);
        memcpy(s->le[1], x->corner[3], sizeof s->le[1]);
        memcpy(s->te[0], x->corner[1], sizeof s->te[0]);
        memcpy(s->te[1], x->corner[2], sizeof s->te[1]);
        memcpy(s->dl, x->dl, sizeof s->dl);
        memcpy(s->coll_sub, x->coll, sizeof s->coll_sub);
        memcpy(s->normal, x->normal, sizeof s->normal);
        memcpy(s->espan, x->espan, sizeof s->espan);
        s->plane = x->normal[1] * x->ref[1] + x->normal[2] * x->ref[2];
        for (int c = 0; c < 2; c++) {
            const double *le = x->corner[c ? 3 : 0], *te = x->corner[c ? 2 : 1];
            s->lle[c][0] = le[0];
            s->lle[c][1] = x->espan[1] * le[1] + x->espan[2] * le[2];
            s->lte[c][0] = te[0];
            s->lte[c][1] = x->espan[1] * te[1] + x->espan[2] * te[2];
        }
        /* the plane meets y = 0 at z0 = plane / n_z: its espan coordinate there */
        s->yroot = fabs(x->normal[2]) > 1e-9 ? x->espan[2] * s->plane / x->normal[2] : 0.0;
        /* centre line: the mean of the inboard and outboard edges (the box's mid-span chord) */
        for (int q = 0; q < 3; q++) {
            double le = 0.5 * (s->le[0][q] + s->le[1][q]), te = 0.5 * (s->te[0][q] + s->te[1][q]);
            s->coll_sup[q] = le + FS_SUP_COLL * (te - le);
        }
        s->chord = x->chord;
        s->area = x->area;
        s->igid = x->igid;
        s->kind = x->kind;
        if (fl_aerobox_slender(x))   /* an axis element: every point of it is the axis point at its centre */
            memcpy(s->coll_sup, x->coll, sizeof s->coll_sup);
    }
    return FL_EXIT_OK;
}

void fs_model_free(fs_model *m)
{
    free(m->box);
    memset(m, 0, sizeof *m);
}

int fs_check_mach(fl_ctx *ctx, double mach, const fl_card *card, size_t field)
{
    char msg[320];
    if (!isfinite(mach) || mach < 0)
        snprintf(msg, sizeof msg, "Mach number %g is not a non-negative number", mach);
    else if (mach >= FS_MACH_SUB_MAX && mach <= FS_MACH_SUP_MIN)
        snprintf(msg, sizeof msg, "Mach number %g lies in the transonic band %g <= M <= %g that the linear methods "
                 "of flexstab refuse (subsonic vortex lattice below %g, supersonic constant-pressure boxes above %g)",
                 mach, FS_MACH_SUB_MAX, FS_MACH_SUP_MIN, FS_MACH_SUB_MAX, FS_MACH_SUP_MIN);
    else if (mach > FS_MACH_SUP_MAX)
        snprintf(msg, sizeof msg, "Mach number %g above %g: the linear supersonic method is not validated beyond",
                 mach, FS_MACH_SUP_MAX);
    else
        return FL_EXIT_OK;
    return card ? fl_card_fail(ctx, card, field, "MACH", "%s", msg) : fl_fail(ctx, FL_EXIT_INPUT, "%s", msg);
}

int fs_check_supersonic(fl_ctx *ctx, fs_model *m, const fl_aerobox_set *b, double mach)
{
    double B = sqrt(mach * mach - 1.0), cmax = 0;
    if (m->symxy)
        return fl_fail(ctx, FL_EXIT_INPUT, "M = %g: SYMXY = %d (ground effect or its antisymmetric counterpart) is "
                       "not handled by the supersonic method; use SYMXY = 0", mach, m->symxy);
    for (size_t i = 0; i < m->n; i++)
        cmax = fmax(cmax, m->box[i].chord);
    m->ptol = 1e-6 * cmax;
    for (size_t j = 0; j < b->nbody; j++)
        if (b->body[j].ninterf)
            return fl_card_fail(ctx, b->body[j].card, 1, "EID", "M = %g: CAERO2 %lld has interference elements: the "
                                "supersonic method takes bodies by slender-body theory alone, without wing-body "
                                "interference; give no interference elements (NINT = 0, LINT blank) for M > 1", mach,
                                (long long)b->body[j].eid);
    /* Sonic edges: the leading and trailing edges of every panel (the first and last box rows). */
    for (size_t p = 0; p < b->npanel; p++) {
        const fl_aeropanel *pa = &b->panel[p];
        for (int s = 0; s < pa->nspan; s++)
            for (int e = 0; e < 2; e++) {
                size_t i = pa->first + (size_t)s * (size_t)pa->nchord + (e ? (size_t)pa->nchord - 1 : 0);
                const double(*ed)[2] = e ? m->box[i].lte : m->box[i].lle;   /* in the panel's plane */
                double dy = ed[1][1] - ed[0][1], dx = ed[1][0] - ed[0][0];
                double slope = fabs(dx / dy);
                if (fabs(slope - B) < FS_SONIC_BAND * B)
                    return fl_card_fail(ctx, pa->card, 1, "EID", "CAERO1 %lld: the %s edge (sweep angle %.4g deg) is "
                                        "sonic at M = %g (Mach angle complement %.4g deg, band +-%g %% in tan): linear "
                                        "theory is singular there", (long long)pa->eid, e ? "trailing" : "leading",
                                        atan(slope) * 180 / M_PI, mach, atan(B) * 180 / M_PI, 100 * FS_SONIC_BAND);
            }
    }
    return FL_EXIT_OK;
}

/*
 * The finite-part integral J = FP int_{t1}^{t2} S(t) / t^2 dt of one straight edge x = xe(eta) of a box,
 * t = eta - y, S = sqrt(a^2 - B^2 t^2) where a = A - m t > B |t| (the edge ahead of P within its Mach cone),
 * 0 elsewhere. With Q = c t^2 + b t + a0, a0 = A^2, b = -2 A m, c = m^2 - B^2, the antiderivative is
 *   F = -sqrt(Q)/t + m sgn(A) ln|(2 a0 + b t + 2|A| sqrt(Q))/t| + c int dt/sqrt(Q)
 * (the Hadamard finite part across t = 0 is F(t2) - F(t1): the divergent parts at +-eps cancel).
 */
static double edge_F(double t, bool mach_end, double A, double m, double B)
{
    double a = A - m * t, c = m * m - B * B;
    double Q = mach_end ? 0.0 : fmax(0.0, a * a - B * B * t * t), sq = sqrt(Q);
    double f = -sq / t;
    /* the log argument in a cancellation-free form: A > 0: 2A (a + sq); A < 0: 2|A| B^2 t^2/(a + sq) */
    if (A > 0)
        f += m * log(2.0 * A * (a + sq) / fabs(t));
    else
        f -= m * log(2.0 * fabs(A) * B * B * fabs(t) / (a + sq));
    double b = -2.0 * A * m, disc = 2.0 * fabs(A) * B;
    if (c < -1e-12 * B * B) {
        double u = (2.0 * c * t + b) / disc;
        f += sqrt(-c) * asin(fmax(-1.0, fmin(1.0, u)));
    } else if (c > 1e-12 * B * B) {
        f += sqrt(c) * log(fabs(2.0 * sqrt(c) * sq + 2.0 * c * t + b));
    }
    return f;
}

static double edge_J(const double e0[2], const double e1[2], const double p[2], double B, size_t *degenerate)
{
    const double *lo_e = e0[1] <= e1[1] ? e0 : e1, *hi_e = e0[1] <= e1[1] ? e1 : e0;
    double dy = hi_e[1] - lo_e[1];
    double m = (hi_e[0] - lo_e[0]) / dy;
    double A = p[0] - (lo_e[0] + m * (p[1] - lo_e[1]));
    double t1 = lo_e[1] - p[1], t2 = hi_e[1] - p[1], L = dy + fabs(t1) + fabs(A);
    if (fabs(A) < 1e-12 * L)
        A = A < 0 ? -1e-12 * L : 1e-12 * L;
    double lo = -INFINITY, hi = INFINITY;
    if (A > 0) {
        if (m + B > 0)
            hi = A / (m + B);
        if (m - B < 0)
            lo = A / (m - B);
    } else if (m + B < 0) {
        lo = A / (m + B);
    } else if (m - B > 0) {
        hi = A / (m - B);
    } else {
        return 0.0;
    }
    bool lo_mach = true, hi_mach = true;
    if (t1 >= lo) {
        lo = t1;
        lo_mach = false;
    }
    if (t2 <= hi) {
        hi = t2;
        hi_mach = false;
    }
    if (hi <= lo)
        return 0.0;
    /* P on the streamwise line of a side edge of the box (within 1e-9 of the box span): the
     * side-edge vortex passes through P; its influence is undefined and set to 0 (reported). */
    if ((!lo_mach && fabs(lo) < 1e-9 * dy) || (!hi_mach && fabs(hi) < 1e-9 * dy)) {
        (*degenerate)++;
        return 0.0;
    }
    return edge_F(hi, hi_mach, A, m, B) - edge_F(lo, lo_mach, A, m, B);
}

double fs_sup_influence(const fs_box *s, const double p[2], double B, size_t *degenerate)
{
    double jl = edge_J(s->lle[0], s->lle[1], p, B, degenerate);
    double jt = edge_J(s->lte[0], s->lte[1], p, B, degenerate);
    return -(jl - jt) / (4.0 * M_PI);
}

/*
 * Parallel planes (docs/flexstab.md, "Nonplanar surfaces at M > 1"): the normalwash at a point a distance h off
 * the box's plane. The planar kernel is the h -> 0 limit of
 *     w = -(1/4pi) DCp int int d/dh [ h (x - xi) / (r^2 R) ] dxi deta,  r^2 = t^2 + h^2,  R = sqrt((x-xi)^2 - B^2 r^2)
 * (t = eta - y); the xi integral gives -R at each edge, so per edge G = int d/dh [h S/r^2] dt with
 * S = sqrt(a^2 - B^2 r^2), a = A - m t, over the t where the edge lies inside the Mach cone (a > B r). By parts,
 *     G = [-t S / r^2] + int ( -B^2/S - m (a/S) t / r^2 ) dt,
 * the part g(0) t/r^2 (g = a/S) integrated in closed form, the rest by adaptive Gauss-Legendre in phi with
 * t = alpha + (beta - alpha)(1 - cos phi)/2 (removes the 1/S end singularities). Regular for h != 0; an infinite
 * strip gives G(LE) = -pi B in the wave zone x - B h > xi_LE (Ackeret's w = B DCp / 4 carried along the Mach
 * lines), 0 elsewhere.
 * At an end on the Mach cone (a root r of S^2 = c t^2 + b t + a0) S^2 is evaluated as (t - r)(c (t + r) + b), with
 * t - r from phi directly ((beta - alpha) sin^2(phi/2) or -(beta - alpha) cos^2(phi/2)): a^2 - B^2 r^2 there is the
 * difference of two nearly equal numbers, and its round-off, of the order of 1e-16 a^2, made the integrand noisy
 * near the end, so that the adaptive rule below could not meet its tolerance (some edges took 10^8 evaluations).
 */
typedef struct edge_par {
    double A, m, B, h, g0, alpha, beta;
    double c, b;                /* S^2 = c t^2 + b t + a0                                                    */
    bool alpha_mach, beta_mach; /* alpha, beta is a root of S^2 (the edge meets the Mach cone there)         */
} edge_par;

static double offset_integrand(const edge_par *e, double phi)
{
    double w = e->beta - e->alpha, sh = sin(0.5 * phi), ch = cos(0.5 * phi);
    double from_lo = w * sh * sh, to_hi = w * ch * ch;   /* t - alpha, beta - t, both without cancellation */
    double t = from_lo <= to_hi ? e->alpha + from_lo : e->beta - to_hi, dt = w * sh * ch;
    double a = e->A - e->m * t, r2 = t * t + e->h * e->h, s2;
    if (e->alpha_mach && e->beta_mach)
        s2 = -e->c * from_lo * to_hi;
    else if (e->alpha_mach)
        s2 = from_lo * (e->c * (t + e->alpha) + e->b);
    else if (e->beta_mach)
        s2 = -to_hi * (e->c * (t + e->beta) + e->b);
    else
        s2 = a * a - e->B * e->B * r2;
    if (!(s2 > 0))
        return 0.0;
    double S = sqrt(s2);
    return (-e->B * e->B / S - e->m * (a / S - e->g0) * t / r2) * dt;
}

static double gauss8(const edge_par *e, double p0, double p1)
{
    static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363},
                        wt[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
    double c = 0.5 * (p0 + p1), d = 0.5 * (p1 - p0), s = 0;
    for (int i = 0; i < 4; i++)
        s += wt[i] * (offset_integrand(e, c - d * x[i]) + offset_integrand(e, c + d * x[i]));
    return s * d;
}

/* Adaptive Gauss-Legendre: split until the two halves agree with the whole within tol (halved at each split) or
 * within round_off, the round-off of the integral (a tolerance below it cannot be met and would only split to depth
 * 30 everywhere). */
static double adapt(const edge_par *e, double p0, double p1, double whole, double tol, double round_off, int depth)
{
    double mid = 0.5 * (p0 + p1), l = gauss8(e, p0, mid), r = gauss8(e, mid, p1);
    if (depth >= 30 || fabs(l + r - whole) <= fmax(tol, round_off))
        return l + r;
    return adapt(e, p0, mid, l, 0.5 * tol, round_off, depth + 1) +
           adapt(e, mid, p1, r, 0.5 * tol, round_off, depth + 1);
}

static double edge_G(const double e0[2], const double e1[2], const double p[2], double h, double B)
{
    const double *lo_e = e0[1] <= e1[1] ? e0 : e1, *hi_e = e0[1] <= e1[1] ? e1 : e0;
    double dy = hi_e[1] - lo_e[1], m = (hi_e[0] - lo_e[0]) / dy;
    double A = p[0] - (lo_e[0] + m * (p[1] - lo_e[1])), t1 = lo_e[1] - p[1], t2 = hi_e[1] - p[1];
    /* breakpoints: the box span ends and the roots of a^2 - B^2 (t^2 + h^2) = c t^2 + b t + a0 */
    double c = m * m - B * B, b = -2.0 * A * m, a0 = A * A - B * B * h * h, bp[4];
    bool mach[4] = {false, false, false, false};
    int nb = 0;
    bp[nb++] = t1;
    if (fabs(c) > 1e-12 * B * B) {
        double disc = b * b - 4.0 * c * a0;
        if (disc > 0) {
            double sq = sqrt(disc), q = -0.5 * (b + (b >= 0 ? sq : -sq));
            double r[2] = {q / c, q != 0 ? a0 / q : -q / c};
            for (int i = 0; i < 2; i++)
                if (r[i] > t1 && r[i] < t2)
                    mach[nb] = true, bp[nb++] = r[i];
        }
    } else if (b != 0 && -a0 / b > t1 && -a0 / b < t2) {
        mach[nb] = true, bp[nb++] = -a0 / b;
    }
    bp[nb++] = t2;
    if (nb == 4 && bp[1] > bp[2]) {
        double x = bp[1];
        bp[1] = bp[2], bp[2] = x;
    }
    double G = 0;
    for (int k = 0; k + 1 < nb; k++) {
        double al = bp[k], be = bp[k + 1], tm = 0.5 * (al + be), am = A - m * tm;
        if (!(be > al) || !(am > 0) || !(am * am - B * B * (tm * tm + h * h) > 0))
            continue;
        edge_par e = {A, m, B, h, 0.0, al, be, c, b, mach[k], mach[k + 1]};
        if (al < 0 && be > 0 && A * A - B * B * h * h > 0)
            e.g0 = A / sqrt(A * A - B * B * h * h);
        /* boundary terms -t S / r^2 (0 at a Mach-cone end) */
        for (int j = 0; j < 2; j++) {
            double t = j ? be : al, a = A - m * t, s2 = a * a - B * B * (t * t + h * h);
            if (!mach[k + j] && s2 > 0)
                G += (j ? -1.0 : 1.0) * t * sqrt(s2) / (t * t + h * h);
        }
        G -= e.m * e.g0 * 0.5 * log((be * be + h * h) / (al * al + h * h));
        double whole = gauss8(&e, 0.0, M_PI), scale = fabs(whole) + B * (be - al);
        G += adapt(&e, 0.0, M_PI, whole, 1e-12 * scale, 8.0 * DBL_EPSILON * scale, 0);
    }
    return G;
}

double fs_sup_influence_offset(const fs_box *s, const double p[2], double h, double B)
{
    return -(edge_G(s->lle[0], s->lle[1], p, h, B) - edge_G(s->lte[0], s->lte[1], p, h, B)) / (4.0 * M_PI);
}

/* Biot-Savart, per unit Gamma/(4 pi): finite segment a -> b, and semi-infinite line from a to +x. */
static void bs_segment(const double a[3], const double b[3], const double p[3], double cut2, double v[3])
{
    double r0[3], r1[3], r2[3], c[3];
    for (int q = 0; q < 3; q++) {
        r0[q] = b[q] - a[q];
        r1[q] = p[q] - a[q];
        r2[q] = p[q] - b[q];
    }
    c[0] = r1[1] * r2[2] - r1[2] * r2[1];
    c[1] = r1[2] * r2[0] - r1[0] * r2[2];
    c[2] = r1[0] * r2[1] - r1[1] * r2[0];
    double c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    double n1 = sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]),
           n2 = sqrt(r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]);
    double r00 = r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2];
    if (c2 <= cut2 * r00 || n1 == 0 || n2 == 0) {
        v[0] = v[1] = v[2] = 0;
        return;
    }
    double f = ((r0[0] * r1[0] + r0[1] * r1[1] + r0[2] * r1[2]) / n1 -
                (r0[0] * r2[0] + r0[1] * r2[1] + r0[2] * r2[2]) / n2) / c2;
    for (int q = 0; q < 3; q++)
        v[q] = f * c[q];
}

static void bs_trailing(const double a[3], const double p[3], double cut2, double v[3])
{
    double r[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    double d2 = r[1] * r[1] + r[2] * r[2];   /* |ex x r|^2 */
    if (d2 <= cut2) {
        v[0] = v[1] = v[2] = 0;
        return;
    }
    double nr = sqrt(r[0] * r[0] + d2), f = (1.0 + r[0] / nr) / d2;
    /* ex x r = (0, -r_z, r_y) */
    v[0] = 0;
    v[1] = -f * r[2];
    v[2] = f * r[1];
}

double fs_sub_horseshoe(const fs_box *s, const double p[3], const double nr[3], double beta)
{
    double a[3] = {s->dl[0][0] / beta, s->dl[0][1], s->dl[0][2]}, b[3] = {s->dl[1][0] / beta, s->dl[1][1], s->dl[1][2]};
    double ps[3] = {p[0] / beta, p[1], p[2]};
    double span2 = (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
    double cut2 = 1e-18 * span2, v[3], w = 0;
    bs_segment(a, b, ps, 1e-18, v);
    w += nr[1] * v[1] + nr[2] * v[2];
    bs_trailing(b, ps, cut2, v);
    w += nr[1] * v[1] + nr[2] * v[2];
    bs_trailing(a, ps, cut2, v);
    w -= nr[1] * v[1] + nr[2] * v[2];
    return s->chord / (8.0 * M_PI) * w;
}

const double *fs_coll(const fs_model *m, size_t i, double mach)
{
    return mach > 1.0 ? m->box[i].coll_sup : m->box[i].coll_sub;
}

void fs_force_point(const fs_model *m, const fl_aerobox_set *b, size_t i, double mach, double out[3])
{
    (void)m;
    memcpy(out, mach > 1.0 ? b->box[i].ref : b->box[i].dmid, 3 * sizeof *out);
}

/* How a receiving point p (normal nr; an image already applied) relates to the plane of sending box s at M > 1:
 * 1 on the same plane (q = its plane coordinates x, espan . p; *sign = nr . n_s = +-1), 2 on the mirror image of
 * the plane in y = 0 (the developed surface: the mirrored point's espan coordinate reflected about the plane's
 * line on y = 0, q[1] = 2 yroot - espan . Rp; *sign = Rnr . n_s), 3 on a parallel plane (*h = n_s . p - plane,
 * q the projection's plane coordinates), 0 otherwise (no interaction). */
static int sup_relation(const fs_model *m, const fs_box *s, const double p[3], const double nr[3], double *sign,
                        double q[2], double *h)
{
    double dot0 = nr[1] * s->normal[1] + nr[2] * s->normal[2];
    *h = s->normal[1] * p[1] + s->normal[2] * p[2] - s->plane;
    for (int k = 0; k < 2; k++) {
        double f = k ? -1.0 : 1.0, py = f * p[1], ny = f * nr[1];
        double dot = ny * s->normal[1] + nr[2] * s->normal[2];
        if (fabs(fabs(dot) - 1.0) > 1e-9 || fabs(s->normal[1] * py + s->normal[2] * p[2] - s->plane) > m->ptol)
            continue;
        if (k && !(fabs(s->normal[2]) > 1e-9 && fabs(s->normal[1]) > 1e-9))
            continue;   /* horizontal planes are their own mirror images (k = 0); vertical ones never meet theirs */
        double yl = s->espan[1] * py + s->espan[2] * p[2];
        q[0] = p[0];
        q[1] = k ? 2.0 * s->yroot - yl : yl;
        *sign = dot > 0 ? 1.0 : -1.0;
        return k + 1;
    }
    if (fabs(fabs(dot0) - 1.0) <= 1e-9) {
        q[0] = p[0];
        q[1] = s->espan[1] * p[1] + s->espan[2] * p[2];
        *sign = dot0 > 0 ? 1.0 : -1.0;
        return 3;
    }
    return 0;
}

int fs_assemble(fl_ctx *ctx, const fs_model *m, double mach, double *ajj)
{
    size_t n = m->n, degenerate = 0, noncoplanar = 0;
    /* images (y, z factors and sign), as dublat: the image of box s acts on P like s acts on RP with Rn */
    double img[4][3];
    int nimg = 0;
    img[nimg][0] = 1, img[nimg][1] = 1, img[nimg][2] = 1, nimg++;
    if (m->symxz)
        img[nimg][0] = -1, img[nimg][1] = 1, img[nimg][2] = m->symxz, nimg++;
    if (m->symxy)
        img[nimg][0] = 1, img[nimg][1] = -1, img[nimg][2] = -m->symxy, nimg++;
    if (m->symxz && m->symxy)
        img[nimg][0] = -1, img[nimg][1] = -1, img[nimg][2] = -m->symxz * m->symxy, nimg++;
    bool sup = mach > 1.0;
    double B = sup ? sqrt(mach * mach - 1.0) : 0, beta = sup ? 0 : sqrt(1.0 - mach * mach);
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : degenerate, noncoplanar)
    for (size_t s = 0; s < n; s++) {
        const fs_box *bs = &m->box[s];
        for (size_t r = 0; r < n; r++) {
            double w = 0, w_sign, q2[2];
            /* slender-body rows and columns: fs_bodies_fill (bodies.c) */
            bool slender = fl_aerobox_slender(&m->set->box[s]) || fl_aerobox_slender(&m->set->box[r]);
            if (!slender && (m->bodies ? fl_aerobox_interact(m->set, r, s) : bs->igid == m->box[r].igid)) {
                const double *c = sup ? m->box[r].coll_sup : m->box[r].coll_sub, *nr = m->box[r].normal;
                for (int i = 0; i < nimg; i++) {
                    double p[3] = {c[0], img[i][0] * c[1], img[i][1] * c[2]};
                    double nri[3] = {0.0, img[i][0] * nr[1], img[i][1] * nr[2]};
                    if (sup) {
                        size_t dg = 0;
                        double h;
                        int rel = sup_relation(m, bs, p, nri, &w_sign, q2, &h);
                        if (rel == 3) {
                            w += img[i][2] * w_sign * fs_sup_influence_offset(bs, q2, h, B);
                        } else if (rel) {
                            w += img[i][2] * w_sign * fs_sup_influence(bs, q2, B, &dg);
                            degenerate += dg;
                        } else {
                            noncoplanar++;
                        }
                    } else {
                        w -= img[i][2] * fs_sub_horseshoe(bs, p, nri, beta);
                    }
                }
            }
            ajj[r + s * n] = w;
        }
    }
    if (m->bodies) {
        int rc = fs_bodies_fill(ctx, m, mach, ajj);
        if (rc != FL_EXIT_OK)
            return rc;
    }
    if (noncoplanar)
        fl_warn(ctx, "M = %g: %zu pairs of boxes (images included) lie on different planes that are neither one "
                "plane, mirror images in y = 0 nor parallel: the supersonic method has no interference between such "
                "non-coplanar surfaces, those pairs do not interact", mach, noncoplanar);
    if (degenerate)
        fl_warn(ctx, "M = %g: %zu collocation points (images included) lie on the streamwise line of another box's "
                "side edge; those edge influences are set to zero: shift the spanwise divisions", mach, degenerate);
    for (size_t i = 0; i < n * n; i++)
        if (!isfinite(ajj[i]))
            return fl_fail(ctx, FL_EXIT_NUMERIC, "M = %g: non-finite influence coefficient (receiving box index %zu, "
                           "sending box index %zu)", mach, i % n, i / n);
    return FL_EXIT_OK;
}
