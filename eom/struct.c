/*
 * struct.c - the generalized coordinates and the structural matrices M1 (KHH), M2 (BHH), M3 (MHH); gravity
 * terms of the rigid-body coordinates; the rigid-body mass of the lumped masses (see eom.h).
 */
#include "eom.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char *const rb_label[6] = {"surge", "side", "plunge", "roll", "pitch", "yaw"};

void eom_coords_free(eom_coords *c)
{
    for (size_t i = 0; i < c->n; i++) {
        if (c->up_label)
            free(c->up_label[i]);
        if (c->label)
            free(c->label[i]);
    }
    free(c->up_label);
    free(c->label);
    free(c->type);
    free(c->rbtype);
    free(c->freq);
    free(c->mhh);
    free(c->khh);
    free(c->bhh);
    memset(c, 0, sizeof *c);
}

/* Parse "mode N" -> N. */
static bool mode_number(const char *label, int64_t *n)
{
    if (!label || strncmp(label, "mode ", 5) != 0)
        return false;
    return fl_parse_int(label + 5, n);
}

static int square_labelled(fl_ctx *ctx, const fl_matrix *m, const char *path, size_t n, const eom_coords *c)
{
    if (m->nrows != n || m->ncols != n)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s is %zu x %zu, expected %zu x %zu like MHH", path, m->name, m->nrows,
                       m->ncols, n, n);
    for (size_t i = 0; i < n; i++) {
        const char *r = m->row_labels ? m->row_labels[i] : NULL, *cl = m->col_labels ? m->col_labels[i] : NULL;
        if (!r || !cl || strcmp(r, c->up_label[i]) || strcmp(cl, c->up_label[i]))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s row/column %zu is labelled '%s'/'%s' but MHH has '%s': "
                           "inconsistent generalized coordinates", path, m->name, i + 1, r ? r : "(none)",
                           cl ? cl : "(none)", c->up_label[i]);
    }
    return FL_EXIT_OK;
}

int eom_coords_read(fl_ctx *ctx, const fl_matfile *f, const char *path, const fl_deck *d, const eom_setup *s,
                    eom_coords *c)
{
    memset(c, 0, sizeof *c);
    fl_matrix *mhh, *khh;
    int rc;
    if ((rc = fl_matfile_need(ctx, f, path, "MHH", NULL, &mhh)) || (rc = fl_matfile_need(ctx, f, path, "KHH", NULL, &khh)))
        return rc;
    size_t n = mhh->nrows;
    if (n == 0 || mhh->ncols != n)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH is %zu x %zu, expected square and not empty", path, mhh->nrows,
                       mhh->ncols);
    c->n = n;
    if (!(c->up_label = fl_calloc(ctx, n, sizeof *c->up_label)) || !(c->label = fl_calloc(ctx, n, sizeof *c->label)) ||
        !(c->type = fl_calloc(ctx, n, sizeof *c->type)) || !(c->rbtype = fl_calloc(ctx, n, sizeof *c->rbtype)) ||
        !(c->freq = fl_calloc(ctx, n, sizeof *c->freq)) || !(c->mhh = fl_calloc(ctx, n * n, sizeof *c->mhh)) ||
        !(c->khh = fl_calloc(ctx, n * n, sizeof *c->khh)) || !(c->bhh = fl_calloc(ctx, n * n, sizeof *c->bhh)))
        goto nomem;
    for (size_t i = 0; i < n; i++) {
        const char *l = mhh->row_labels ? mhh->row_labels[i] : NULL;
        if (!l || !*l)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH row %zu has no label (every generalized coordinate is labelled)",
                           path, i + 1);
        for (size_t j = 0; j < i; j++)
            if (!strcmp(c->up_label[j], l))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH rows %zu and %zu have the same label '%s'", path, j + 1, i + 1, l);
        if (!(c->up_label[i] = fl_strdup(ctx, l)))
            goto nomem;
        c->rbtype[i] = EOM_RB_NONE;
    }
    if ((rc = square_labelled(ctx, mhh, path, n, c)) || (rc = square_labelled(ctx, khh, path, n, c)))
        return rc;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            c->mhh[i + j * n] = creal(fl_matrix_get(mhh, i, j));
            c->khh[i + j * n] = creal(fl_matrix_get(khh, i, j));
        }
    /* M3 and M1 must be symmetric: the Lagrangian form (interp's control-surface coupling is symmetric). */
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < j; i++) {
            double a = c->mhh[i + j * n], b = c->mhh[j + i * n];
            double sc = sqrt(fabs(c->mhh[i + i * n] * c->mhh[j + j * n]));
            if (fabs(a - b) > 1e-9 * fmax(sc, fmax(fabs(a), 1e-300)))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH is not symmetric at (%s, %s): %.10g vs %.10g", path,
                               c->up_label[i], c->up_label[j], a, b);
        }
    const fl_matrix *fr = fl_matfile_find(f, "FREQ", NULL);
    if (fr) {
        /* interp: n x 1 in Hz; modes: n x 3 with column "HZ" */
        long col = fr->ncols == 1 ? 0 : fl_matrix_find_col(fr, "HZ");
        if (fr->nrows != n || col < 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: FREQ is %zu x %zu without a Hz column for the %zu coordinates", path,
                           fr->nrows, fr->ncols, n);
        for (size_t i = 0; i < n; i++) {
            const char *l = fr->row_labels ? fr->row_labels[i] : NULL;
            if (!l || strcmp(l, c->up_label[i]))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: FREQ row %zu is labelled '%s' but MHH has '%s': inconsistent "
                               "generalized coordinates", path, i + 1, l ? l : "(none)", c->up_label[i]);
            c->freq[i] = creal(fl_matrix_get(fr, i, (size_t)col));
        }
    } else {
        /* no table: the uncoupled frequencies from the diagonals */
        for (size_t i = 0; i < n; i++) {
            double m = c->mhh[i + i * n], k = c->khh[i + i * n];
            c->freq[i] = m > 0 && k > 0 ? sqrt(k / m) / (2 * M_PI) : 0.0;
        }
    }
    const fl_matrix *mt = fl_matfile_find(f, "MODETYPE", NULL);
    if (mt) {
        if (mt->nrows != n)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: MODETYPE has %zu rows for %zu coordinates", path, mt->nrows, n);
        for (size_t i = 0; i < n; i++) {
            double v = creal(fl_matrix_get(mt, i, 0));
            c->type[i] = v == 1 ? EOM_RIGID : v == 2 ? EOM_CONTROL : v == 3 ? EOM_POLY : EOM_ELASTIC;
        }
    }
    /* rigid-body names (EOMRB) */
    for (size_t r = 0; r < s->nrb; r++) {
        char want[40];
        snprintf(want, sizeof want, "mode %lld", (long long)s->rb[r].mode);
        size_t i = 0;
        while (i < n && strcmp(c->up_label[i], want))
            i++;
        if (i == n)
            return fl_card_fail(ctx, s->rb[r].card, 1, "MODE", "%s is not a coordinate of %s", want, path);
        int t = s->rb[r].type;
        if (s->set == EOM_SET_SYM && t != EOM_RB_SURGE && t != EOM_RB_PLUNGE && t != EOM_RB_PITCH)
            return fl_card_fail(ctx, s->rb[r].card, 2, "TYPE", "%s is not a coordinate of the symmetric set (SURGE, "
                                "PLUNGE, PITCH)", rb_label[t]);
        if (s->set == EOM_SET_ANTI && t != EOM_RB_SIDE && t != EOM_RB_ROLL && t != EOM_RB_YAW)
            return fl_card_fail(ctx, s->rb[r].card, 2, "TYPE", "%s is not a coordinate of the antisymmetric set (SIDE, "
                                "ROLL, YAW)", rb_label[t]);
        c->rbtype[i] = t;
        c->type[i] = EOM_RIGID;
        if (!(c->label[i] = fl_strdup(ctx, rb_label[t])))
            goto nomem;
    }
    /* control-surface modes: the AESURF label of their CSMODE (interp's card) */
    for (const fl_card *cs = fl_deck_next(d, "CSMODE", NULL); cs; cs = fl_deck_next(d, "CSMODE", cs)) {
        int64_t mode;
        if (fl_card_int(ctx, cs, 1, "MODE", &mode) || fl_card_blank(cs, 2))
            continue;  /* interp reports a bad CSMODE */
        for (size_t i = 0; i < n; i++) {
            int64_t mn;
            if (!c->label[i] && mode_number(c->up_label[i], &mn) && mn == mode) {
                for (size_t j = 0; j < n; j++)
                    if (c->label[j] && !strcasecmp(c->label[j], fl_card_text(cs, 2)))
                        return fl_card_fail(ctx, cs, 2, "LABEL", "label '%s' is already a coordinate", fl_card_text(cs, 2));
                if (!(c->label[i] = fl_strdup(ctx, fl_card_text(cs, 2))))
                    goto nomem;
                c->type[i] = EOM_CONTROL;
            }
        }
    }
    for (size_t i = 0; i < n; i++) {
        if (!c->label[i] && !(c->label[i] = fl_strdup(ctx, c->up_label[i])))
            goto nomem;
        if (c->type[i] == EOM_RIGID && c->rbtype[i] == EOM_RB_NONE)
            fl_warn(ctx, "%s: %s is a rigid-body mode not named by an EOMRB card: no gravity term is formed for it", path,
                    c->up_label[i]);
    }
    /* the renamed coordinates must stay distinct: the readers of the equations refuse two equal labels */
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            if (!strcmp(c->label[i], c->label[j]))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: coordinates %zu ('%s') and %zu ('%s') are both labelled '%s' "
                               "after the EOMRB and CSMODE renaming: the labels of the equations must be unique", path,
                               j + 1, c->up_label[j], i + 1, c->up_label[i], c->label[i]);
    return FL_EXIT_OK;
nomem:
    return ctx->status ? ctx->status : FL_EXIT_NOMEM;
}

void eom_damping(const eom_tabdmp *t, size_t n, const double *freq_hz, const double *mhh, double *bhh)
{
    memset(bhh, 0, n * n * sizeof *bhh);
    for (size_t i = 0; i < n; i++) {
        double f = freq_hz[i], w = 2 * M_PI * f, m = mhh[i + i * n];
        if (!(f > 0) || !(m > 0))
            continue;
        double v = eom_tabdmp_value(t, f);
        double zeta = t->type == EOM_DAMP_G ? v / 2 : t->type == EOM_DAMP_CRIT ? v : 1.0 / (2 * v);
        bhh[i + i * n] = 2 * zeta * w * m;
    }
}

int eom_gravity(const eom_coords *c, double g, double *khh)
{
    size_t n = c->n;
    long idx[6] = {-1, -1, -1, -1, -1, -1};
    for (size_t i = 0; i < n; i++)
        if (c->rbtype[i] != EOM_RB_NONE)
            idx[c->rbtype[i]] = (long)i;
    int nterm = 0;
    if (idx[EOM_RB_SURGE] >= 0 && idx[EOM_RB_PITCH] >= 0) {
        size_t u = (size_t)idx[EOM_RB_SURGE];
        khh[u + (size_t)idx[EOM_RB_PITCH] * n] -= c->mhh[u + u * n] * g;
        nterm++;
    }
    if (idx[EOM_RB_SIDE] >= 0 && idx[EOM_RB_ROLL] >= 0) {
        size_t v = (size_t)idx[EOM_RB_SIDE];
        khh[v + (size_t)idx[EOM_RB_ROLL] * n] += c->mhh[v + v * n] * g;
        nterm++;
    }
    return nterm;
}

int eom_speed_terms(const eom_coords *c, const eom_cond *cond, double g, double qs_model, double cd,
                    const double dcdm[3], double *b, double *k)
{
    size_t n = c->n;
    long idx[6] = {-1, -1, -1, -1, -1, -1};
    for (size_t i = 0; i < n; i++)
        if (c->rbtype[i] != EOM_RB_NONE)
            idx[c->rbtype[i]] = (long)i;
    if (idx[EOM_RB_SURGE] < 0)
        return 0;
    size_t u = (size_t)idx[EOM_RB_SURGE];
    double v = cond->vel, inv_a = cond->mach / v;   /* 1/a = M/V */
    double w = c->mhh[u + u * n] * g;                /* trim lift = weight of the modelled airplane */
    int nterm = 0;
    /* drag aft: x-force (2D/V + qS dCD/dM / a) du, du = -x' */
    b[u + u * n] += 2 * qs_model * cd / v + qs_model * dcdm[2] * inv_a;
    nterm++;
    if (idx[EOM_RB_PLUNGE] >= 0) {
        b[(size_t)idx[EOM_RB_PLUNGE] + u * n] += 2 * w / v + qs_model * dcdm[0] * inv_a;
        /* the trim lift is normal to the relative wind (leading-edge suction): an angle of attack
         * alpha = theta - z'/V turns it forward by alpha, x-force -W alpha; with gravity's +W theta the x-force
         * is W gamma, gamma = z'/V the flight-path angle */
        b[u + (size_t)idx[EOM_RB_PLUNGE] * n] -= w / v;
        nterm += 2;
    }
    if (idx[EOM_RB_PITCH] >= 0) {
        k[u + (size_t)idx[EOM_RB_PITCH] * n] += w;
        nterm++;
    }
    if (idx[EOM_RB_PITCH] >= 0) {
        b[(size_t)idx[EOM_RB_PITCH] + u * n] += qs_model * cond->refc * dcdm[1] * inv_a;
        nterm++;
    }
    return nterm;
}

int eom_rigid_mass(fl_ctx *ctx, const fl_matrix *mgg, const double *xg, const double x0[3], double mr[36])
{
    size_t nd = mgg->nrows;
    if (mgg->ncols != nd || nd % 6)
        return fl_fail(ctx, FL_EXIT_INPUT, "MGG is %zu x %zu, expected 6 ngrid square", mgg->nrows, mgg->ncols);
    size_t ng = nd / 6;
    /* T (nd x 6): grid g translation = t + theta x (x_g - x0), rotation = theta */
    double *t = fl_calloc(ctx, nd * 6, sizeof *t);
    if (!t)
        return FL_EXIT_NOMEM;
    for (size_t g = 0; g < ng; g++) {
        double r[3] = {xg[3 * g] - x0[0], xg[3 * g + 1] - x0[1], xg[3 * g + 2] - x0[2]};
        for (int q = 0; q < 3; q++) {
            t[6 * g + (size_t)q + (size_t)q * nd] = 1.0;            /* translations */
            t[6 * g + 3 + (size_t)q + (size_t)(3 + q) * nd] = 1.0;  /* rotations */
        }
        /* theta x r: columns 3, 4, 5 (theta_x, theta_y, theta_z) */
        t[6 * g + 1 + 3 * nd] = -r[2]; t[6 * g + 2 + 3 * nd] = r[1];    /* e_x x r = (0, -r_z, r_y) */
        t[6 * g + 0 + 4 * nd] = r[2];  t[6 * g + 2 + 4 * nd] = -r[0];   /* e_y x r = (r_z, 0, -r_x) */
        t[6 * g + 0 + 5 * nd] = -r[1]; t[6 * g + 1 + 5 * nd] = r[0];    /* e_z x r = (-r_y, r_x, 0) */
    }
    double *mt = fl_calloc(ctx, nd * 6, sizeof *mt);
    if (!mt) {
        free(t);
        return FL_EXIT_NOMEM;
    }
    /* MT = MGG T */
    if (mgg->storage == FL_SPARSE) {
        for (size_t j = 0; j < nd; j++)
            for (int64_t p = mgg->colptr[j]; p < mgg->colptr[j + 1]; p++) {
                size_t i = (size_t)mgg->rowidx[p];
                double v = mgg->field == FL_REAL ? mgg->re[p] : creal(mgg->cx[p]);
                for (size_t c = 0; c < 6; c++)
                    mt[i + c * nd] += v * t[j + c * nd];
            }
    } else {
        for (size_t j = 0; j < nd; j++)
            for (size_t i = 0; i < nd; i++) {
                double v = creal(fl_matrix_get(mgg, i, j));
                if (v != 0)
                    for (size_t c = 0; c < 6; c++)
                        mt[i + c * nd] += v * t[j + c * nd];
            }
    }
    for (size_t a = 0; a < 6; a++)
        for (size_t b = 0; b < 6; b++) {
            double s = 0;
            for (size_t i = 0; i < nd; i++)
                s += t[i + a * nd] * mt[i + b * nd];
            mr[a + 6 * b] = s;
        }
    free(t);
    free(mt);
    return FL_EXIT_OK;
}
