/*
 * input.c - dublat's deck checks and the modes at the boxes (see input.h).
 */
#include "input.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One Mach or reduced-frequency field of an MKAERO card. */
static int check_mk_field(fl_ctx *ctx, const fl_card *c, size_t i, bool is_mach)
{
    if (fl_card_blank(c, i))
        return FL_EXIT_OK;
    double v;
    int rc = fl_card_real(ctx, c, i, is_mach ? "M" : "K", &v);
    if (rc != FL_EXIT_OK)
        return rc;
    if (is_mach && v >= 1.0)
        return fl_card_fail(ctx, c, i, "M", "Mach number %g >= 1: dublat is subsonic; use flexstab for "
                            "supersonic aerodynamics", v);
    if (is_mach && v < 0.0)
        return fl_card_fail(ctx, c, i, "M", "Mach number %g is negative", v);
    if (!is_mach && v < 0.0)
        return fl_card_fail(ctx, c, i, "K", "reduced frequency %g is negative", v);
    return FL_EXIT_OK;
}

static int check_mkaero(fl_ctx *ctx, const fl_deck *d)
{
    int rc;
    for (const fl_card *c = fl_deck_next(d, "MKAERO1", NULL); c; c = fl_deck_next(d, "MKAERO1", c))
        for (size_t i = 1; i <= 16; i++)
            if ((rc = check_mk_field(ctx, c, i, i <= 8)) != FL_EXIT_OK)
                return rc;
    for (const fl_card *c = fl_deck_next(d, "MKAERO2", NULL); c; c = fl_deck_next(d, "MKAERO2", c))
        for (size_t i = 1; i < c->nfield; i++)
            if ((rc = check_mk_field(ctx, c, i, i % 2 == 1)) != FL_EXIT_OK)
                return rc;
    return FL_EXIT_OK;
}

int dublat_case_read(fl_ctx *ctx, const char *path, dublat_case *c)
{
    memset(c, 0, sizeof *c);
    int rc;
    if ((rc = fl_deck_read(ctx, path, &c->deck)) != FL_EXIT_OK)
        return rc;
    /* Mach/k checks before the model reader so that a bad value is reported against its card. */
    if ((rc = check_mkaero(ctx, c->deck)) != FL_EXIT_OK)
        return rc;
    if ((rc = fl_model_read(ctx, c->deck, &c->model)) != FL_EXIT_OK)
        return rc;
    const fl_aero *a = &c->model->aero;
    if (!a->present)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no AERO card: dublat needs AERO (REFC, SYMXZ, SYMXY)", path);
    if (!(a->refc > 0))
        return fl_card_fail(ctx, a->card, 3, "REFC", "reference length must be positive, got %g", a->refc);
    c->refc = a->refc;
    c->symxz = (int)a->symxz;
    c->symxy = (int)a->symxy;
    if (c->model->nmk == 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no MKAERO1/MKAERO2 card: no (Mach, k) pair to compute", path);
    c->mach = c->model->mach;
    c->kfreq = c->model->kfreq;
    c->nmk = c->model->nmk;
    if (fl_deck_count(c->deck, "CAERO1") == 0 && fl_deck_count(c->deck, "CAERO2") == 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no CAERO1 or CAERO2 card: nothing to compute", path);
    if ((rc = fl_aerobox_build(ctx, c->deck, c->model, &c->boxes)) != FL_EXIT_OK)
        return rc;
    return FL_EXIT_OK;
}

void dublat_case_free(dublat_case *c)
{
    fl_aerobox_free(c->boxes);
    fl_model_free(c->model);
    fl_deck_free(c->deck);
    memset(c, 0, sizeof *c);
}

int dublat_modes_from_matrix(fl_ctx *ctx, const fl_matrix *phij, const char *path, const fl_aerobox_set *b,
                             dublat_modes *m)
{
    memset(m, 0, sizeof *m);
    size_t n = b->nbox, h = phij->ncols;
    if (h == 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no mode (no column)", path, phij->name);
    if (!phij->row_labels)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no row labels (\"box ID ZD\" etc. expected)", path,
                       phij->name);
    m->n = n;
    m->h = h;
    m->zd = fl_calloc(ctx, n * h, sizeof *m->zd);
    m->zc = fl_calloc(ctx, n * h, sizeof *m->zc);
    m->sc = fl_calloc(ctx, n * h, sizeof *m->sc);
    m->labels = fl_calloc(ctx, h, sizeof *m->labels);
    if (!m->zd || !m->zc || !m->sc || !m->labels) {
        dublat_modes_free(m);
        return FL_EXIT_NOMEM;
    }
    /* One pass over the rows: "box ID ZD|ZC|SC" -> (box index, component); every (box, component) once. */
    unsigned char *seen = fl_calloc(ctx, n, 1);
    if (!seen) {
        dublat_modes_free(m);
        return FL_EXIT_NOMEM;
    }
    for (size_t r = 0; r < phij->nrows; r++) {
        const char *lab = phij->row_labels[r];
        long long id;
        char cp[3] = "";
        int q = -1, used = 0;
        if (lab && sscanf(lab, "box %lld %2s%n", &id, cp, &used) == 2 && lab[used] == '\0')
            q = !strcmp(cp, "ZD") ? 0 : !strcmp(cp, "ZC") ? 1 : !strcmp(cp, "SC") ? 2 : -1;
        long i = q >= 0 ? fl_aerobox_find(b, (int64_t)id) : -1;
        if (i < 0)
            continue;      /* rows of other boxes or quantities are ignored */
        if (seen[i] & (1u << q)) {
            free(seen);
            dublat_modes_free(m);
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has row \"%s\" twice", path, phij->name, lab);
        }
        seen[i] |= (unsigned char)(1u << q);
        double complex *dst = q == 0 ? m->zd : q == 1 ? m->zc : m->sc;
        for (size_t j = 0; j < h; j++)
            dst[(size_t)i + j * n] = fl_matrix_get(phij, r, j);
    }
    static const char *const comp[3] = {"ZD", "ZC", "SC"};
    for (size_t i = 0; i < n; i++)
        for (int q = 0; q < 3; q++)
            if (!(seen[i] & (1u << q))) {
                int rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no row \"box %lld %s\" (box of CAERO1 %lld)",
                                 path, phij->name, (long long)b->box[i].id, comp[q], (long long)b->box[i].caero);
                free(seen);
                dublat_modes_free(m);
                return rc;
            }
    free(seen);
    for (size_t j = 0; j < h; j++)
        if (phij->col_labels && phij->col_labels[j] && !(m->labels[j] = fl_strdup(ctx, phij->col_labels[j]))) {
            dublat_modes_free(m);
            return FL_EXIT_NOMEM;
        }
    return FL_EXIT_OK;
}

int dublat_modes_from_interp(fl_ctx *ctx, const fl_matrix *kd, const fl_matrix *kc, const fl_matrix *ks,
                             const char *path, const fl_aerobox_set *b, dublat_modes *m)
{
    memset(m, 0, sizeof *m);
    const fl_matrix *q[3] = {kd, kc, ks};
    size_t n = b->nbox, h = kd->ncols;
    for (int c = 0; c < 3; c++) {
        if (q[c]->ncols != h)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s has %zu columns, %s %zu: the modes differ", path, q[c]->name,
                           q[c]->ncols, kd->name, h);
        if (!q[c]->row_labels)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no row labels (\"box ID\" expected)", path,
                           q[c]->name);
    }
    if (h == 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no mode (no column)", path, kd->name);
    for (int c = 1; c < 3; c++) {   /* the same modes in the same order in the three matrices */
        long j = fl_labels_differ(kd->col_labels, q[c]->col_labels, h);
        if (j >= 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s column %ld is '%s' but %s column %ld is '%s': the modes differ",
                           path, q[c]->name, j + 1, q[c]->col_labels[j] ? q[c]->col_labels[j] : "(none)", kd->name,
                           j + 1, kd->col_labels[j] ? kd->col_labels[j] : "(none)");
    }
    m->n = n;
    m->h = h;
    m->zd = fl_calloc(ctx, n * h, sizeof *m->zd);
    m->zc = fl_calloc(ctx, n * h, sizeof *m->zc);
    m->sc = fl_calloc(ctx, n * h, sizeof *m->sc);
    m->labels = fl_calloc(ctx, h, sizeof *m->labels);
    unsigned char *seen = fl_calloc(ctx, n, 1);
    if (!m->zd || !m->zc || !m->sc || !m->labels || !seen) {
        free(seen);
        dublat_modes_free(m);
        return FL_EXIT_NOMEM;
    }
    for (int c = 0; c < 3; c++) {
        double complex *dst = c == 0 ? m->zd : c == 1 ? m->zc : m->sc;
        memset(seen, 0, n);
        for (size_t r = 0; r < q[c]->nrows; r++) {
            const char *lab = q[c]->row_labels[r];
            long long id;
            int used = 0;
            if (!lab || sscanf(lab, "box %lld%n", &id, &used) != 1 || lab[used] != '\0')
                continue;
            long i = fl_aerobox_find(b, (int64_t)id);
            if (i < 0)
                continue;
            if (seen[i]) {   /* as dublat_modes_from_matrix: which of the two rows would be the box's? */
                int rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has row \"%s\" twice", path, q[c]->name, lab);
                free(seen);
                dublat_modes_free(m);
                return rc;
            }
            seen[i] = 1;
            for (size_t j = 0; j < h; j++)
                dst[(size_t)i + j * n] = fl_matrix_get(q[c], r, j);
        }
        for (size_t i = 0; i < n; i++)
            if (!seen[i]) {
                int rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no row \"box %lld\" (box of CAERO1 %lld)",
                                 path, q[c]->name, (long long)b->box[i].id, (long long)b->box[i].caero);
                free(seen);
                dublat_modes_free(m);
                return rc;
            }
    }
    free(seen);
    for (size_t j = 0; j < h; j++)
        if (kd->col_labels && kd->col_labels[j] && !(m->labels[j] = fl_strdup(ctx, kd->col_labels[j]))) {
            dublat_modes_free(m);
            return FL_EXIT_NOMEM;
        }
    return FL_EXIT_OK;
}

void dublat_modes_free(dublat_modes *m)
{
    free(m->zd);
    free(m->zc);
    free(m->sc);
    if (m->labels)
        for (size_t j = 0; j < m->h; j++)
            free(m->labels[j]);
    free(m->labels);
    memset(m, 0, sizeof *m);
}
