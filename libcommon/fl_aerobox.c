/*
 * fl_aerobox.c - CAERO1 box geometry shared by interp and dublat (the geometry is defined in fl_aerobox.h).
 */
#include "fl_aerobox.h"
#include "fl_alloc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* CAERO1 data-field indices (fl_deck.h numbering). */
enum { F_EID = 1, F_PID, F_CP, F_NSPAN, F_NCHORD, F_LSPAN, F_LCHORD, F_IGID,
       F_X1, F_Y1, F_Z1, F_X12, F_X4, F_Y4, F_Z4, F_X43 };

#define AEFACT_TOL 1e-9

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Division points of one direction: NDIV equal parts, or the AEFACT LID; fr has n+1 entries (allocated). */
int fl_aerobox_divisions(fl_ctx *ctx, const fl_card *c, const fl_model *m, size_t fn, const char *nname,
                         size_t fl, const char *lname, bool whole, int *n_out, double **fr_out)
{
    int64_t n, lid;
    int rc;
    if ((rc = fl_card_int_def(ctx, c, fn, nname, 0, &n)) != FL_EXIT_OK)
        return rc;
    if (n < 0)
        return fl_card_fail(ctx, c, fn, nname, "must be >= 0, got %lld", (long long)n);
    if (n > 100000)
        return fl_card_fail(ctx, c, fn, nname, "%lld boxes is more than 100000", (long long)n);
    if (n > 0) {
        double *fr = fl_malloc(ctx, (size_t)n + 1, sizeof *fr);
        if (!fr)
            return ctx->status;
        for (int64_t i = 0; i <= n; i++)
            fr[i] = (double)i / (double)n;
        *n_out = (int)n;
        *fr_out = fr;
        return FL_EXIT_OK;
    }
    if (fl_card_blank(c, fl))
        return fl_card_fail(ctx, c, fn, nname, "is 0 or blank and %s is blank: no division given", lname);
    if ((rc = fl_card_int(ctx, c, fl, lname, &lid)) != FL_EXIT_OK)
        return rc;
    const fl_aefact *a = fl_model_aefact(m, lid);
    if (!a)
        return fl_card_fail(ctx, c, fl, lname, "AEFACT %lld not found", (long long)lid);
    if (a->n < 2)
        return fl_card_fail(ctx, a->card, 1, "SID", "AEFACT %lld used by %s %s %s needs at least 2 values, "
                            "has %zu", (long long)lid, c->name, fl_card_text(c, F_EID), lname, a->n);
    if (whole ? fabs(a->d[0]) > AEFACT_TOL || fabs(a->d[a->n - 1] - 1.0) > AEFACT_TOL
              : a->d[0] < -AEFACT_TOL || a->d[a->n - 1] > 1.0 + AEFACT_TOL)
        return fl_card_fail(ctx, a->card, 2, "D1", "AEFACT %lld used by %s %s %s must run %s 0.0 to 1.0, "
                            "runs from %g to %g", (long long)lid, c->name, fl_card_text(c, F_EID), lname,
                            whole ? "from" : "within", a->d[0], a->d[a->n - 1]);
    for (size_t i = 1; i < a->n; i++)
        if (!(a->d[i] > a->d[i - 1]))
            return fl_card_fail(ctx, a->card, i + 2, NULL, "AEFACT %lld used by %s %s %s is not strictly "
                                "increasing: value %zu (%g) <= value %zu (%g)", (long long)lid, c->name,
                                fl_card_text(c, F_EID), lname, i + 1, a->d[i], i, a->d[i - 1]);
    double *fr = fl_malloc(ctx, a->n, sizeof *fr);
    if (!fr)
        return ctx->status;
    for (size_t i = 0; i < a->n; i++)
        fr[i] = a->d[i];
    if (whole) {
        fr[0] = 0.0;
        fr[a->n - 1] = 1.0;
    }
    *n_out = (int)(a->n - 1);
    *fr_out = fr;
    return FL_EXIT_OK;
}

void fl_aerobox_basic_to_aero(const fl_aerobox_set *s, const double xb[3], double xa[3])
{
    double d[3] = {xb[0] - s->origin[0], xb[1] - s->origin[1], xb[2] - s->origin[2]};
    for (int k = 0; k < 3; k++)
        xa[k] = dot3(s->t[k], d);
}

void fl_aerobox_point_to_basic(const fl_aerobox_set *s, const double xa[3], double xb[3])
{
    for (int k = 0; k < 3; k++)
        xb[k] = s->origin[k] + s->t[0][k] * xa[0] + s->t[1][k] * xa[1] + s->t[2][k] * xa[2];
}

void fl_aerobox_vector_to_basic(const fl_aerobox_set *s, const double va[3], double vb[3])
{
    for (int k = 0; k < 3; k++)
        vb[k] = s->t[0][k] * va[0] + s->t[1][k] * va[1] + s->t[2][k] * va[2];
}

/* P(s, c) of fl_aerobox.h. */
static void panel_point(const double p1[3], const double p4[3], double x12, double x43, double s, double c,
                        double out[3])
{
    for (int k = 0; k < 3; k++)
        out[k] = p1[k] + s * (p4[k] - p1[k]);
    out[0] += c * (x12 + s * (x43 - x12));
}

static int build_panel(fl_ctx *ctx, const fl_deck *deck, const fl_model *m, fl_aerobox_set *set,
                       const fl_card *c, size_t *cap)
{
    int64_t eid, pid, cp, igid;
    int rc;
    double v[8];
    static const char *const names[8] = {"X1", "Y1", "Z1", "X12", "X4", "Y4", "Z4", "X43"};
    if ((rc = fl_card_int(ctx, c, F_EID, "EID", &eid)) != FL_EXIT_OK)
        return rc;
    if (eid <= 0)
        return fl_card_fail(ctx, c, F_EID, "EID", "must be positive, got %lld", (long long)eid);
    if ((rc = fl_card_int(ctx, c, F_PID, "PID", &pid)) != FL_EXIT_OK ||
        (rc = fl_card_int_def(ctx, c, F_CP, "CP", 0, &cp)) != FL_EXIT_OK ||
        (rc = fl_card_int_def(ctx, c, F_IGID, "IGID", 1, &igid)) != FL_EXIT_OK)
        return rc;
    const fl_card *pcard = NULL;
    for (const fl_card *p = fl_deck_next(deck, "PAERO1", NULL); p && !pcard; p = fl_deck_next(deck, "PAERO1", p)) {
        int64_t ppid;
        if (fl_parse_int(fl_card_text(p, 1), &ppid) && ppid == pid)
            pcard = p;
    }
    if (!pcard)
        return fl_card_fail(ctx, c, F_PID, "PID", "PAERO1 %lld not found", (long long)pid);
    /* PAERO1 B1..B6: the bodies the panel interferes with (checked against the CAERO2 cards later) */
    int64_t bodies[6];
    int nbodies = 0;
    for (size_t f = 2; f <= 7; f++) {
        if (fl_card_blank(pcard, f))
            continue;
        int64_t bid;
        if ((rc = fl_card_int(ctx, pcard, f, "B", &bid)) != FL_EXIT_OK)
            return rc;
        if (bid < 0)
            return fl_card_fail(ctx, pcard, f, "B", "must be a CAERO2 EID (> 0) or blank, got %lld", (long long)bid);
        if (bid > 0)
            bodies[nbodies++] = bid;
    }
    const fl_coord *cs = NULL;
    if (cp != 0 && !(cs = fl_model_coord(m, cp)))
        return fl_card_fail(ctx, c, F_CP, "CP", "coordinate system %lld not found", (long long)cp);
    for (int k = 0; k < 8; k++) {
        size_t f = F_X1 + (size_t)k;
        if (k == 3 || k == 7) {     /* chords: X12 required (the panel must have a chord), X43 may be 0 */
            if (k == 3 && fl_card_blank(c, f))
                return fl_card_fail(ctx, c, f, names[k], "missing: the root chord X12 must be given");
            if ((rc = fl_card_real_def(ctx, c, f, names[k], 0.0, &v[k])) != FL_EXIT_OK)
                return rc;
            continue;
        }
        if (fl_card_blank(c, f))
            return fl_card_fail(ctx, c, f, names[k], "missing: points 1 and 4 (X1 Y1 Z1, X4 Y4 Z4) must be given");
        if ((rc = fl_card_real(ctx, c, f, names[k], &v[k])) != FL_EXIT_OK)
            return rc;
    }
    if (!(v[3] > 0))
        return fl_card_fail(ctx, c, F_X12, "X12", "the root chord must be positive, got %g", v[3]);
    if (v[7] < 0)
        return fl_card_fail(ctx, c, F_X43, "X43", "the tip chord must not be negative, got %g", v[7]);
    double p1b[3], p4b[3], p1[3], p4[3];
    fl_coord_point_to_basic(cs, (double[3]){v[0], v[1], v[2]}, p1b);
    fl_coord_point_to_basic(cs, (double[3]){v[4], v[5], v[6]}, p4b);
    fl_aerobox_basic_to_aero(set, p1b, p1);
    fl_aerobox_basic_to_aero(set, p4b, p4);
    double sy = p4[1] - p1[1], sz = p4[2] - p1[2], slen = hypot(sy, sz);
    double scale = fmax(fmax(fabs(p1[0]), fabs(p4[0])), fmax(v[3], v[7]));
    scale = fmax(scale, fmax(fmax(fabs(p1[1]), fabs(p4[1])), fmax(fabs(p1[2]), fabs(p4[2]))));
    if (!(slen > 1e-12 * scale))
        return fl_card_fail(ctx, c, F_X4, "X4", "zero span: points 1 and 4 differ only along the aerodynamic x "
                            "axis");
    int nspan = 0, nchord = 0;
    double *fs = NULL, *fc = NULL;
    if ((rc = fl_aerobox_divisions(ctx, c, m, F_NSPAN, "NSPAN", F_LSPAN, "LSPAN", true, &nspan, &fs)) != FL_EXIT_OK)
        return rc;
    if ((rc = fl_aerobox_divisions(ctx, c, m, F_NCHORD, "NCHORD", F_LCHORD, "LCHORD", true, &nchord, &fc)) != FL_EXIT_OK) {
        free(fs);
        return rc;
    }
    size_t nb = (size_t)nspan * (size_t)nchord;
    if ((rc = fl_grow(ctx, (void **)&set->box, cap, set->nbox + nb, sizeof *set->box)) != FL_EXIT_OK) {
        free(fs);
        free(fc);
        return rc;
    }
    fl_aeropanel *pan = &set->panel[set->npanel];
    *pan = (fl_aeropanel){.eid = eid, .pid = pid, .igid = igid, .nspan = nspan, .nchord = nchord,
                          .first = set->nbox, .card = c, .nbodies = nbodies};
    memcpy(pan->bodies, bodies, sizeof bodies);
    double espan[3] = {0.0, sy / slen, sz / slen};
    double normal[3] = {0.0, 0.0 - espan[2], espan[1]};  /* ex x espan (0.0 - : no negative zero) */
    for (int i = 0; i < nspan; i++) {
        double s0 = fs[i], s1 = fs[i + 1], sm = 0.5 * (s0 + s1);
        for (int j = 0; j < nchord; j++) {
            double c0 = fc[j], c1 = fc[j + 1], dc = c1 - c0;
            fl_aerobox *b = &set->box[set->nbox++];
            memset(b, 0, sizeof *b);
            b->id = eid + j + (int64_t)nchord * i;
            b->caero = eid;
            b->igid = igid;
            b->panel = set->npanel;
            b->strip = i;
            b->row = j;
            panel_point(p1, p4, v[3], v[7], s0, c0, b->corner[0]);
            panel_point(p1, p4, v[3], v[7], s0, c1, b->corner[1]);
            panel_point(p1, p4, v[3], v[7], s1, c1, b->corner[2]);
            panel_point(p1, p4, v[3], v[7], s1, c0, b->corner[3]);
            panel_point(p1, p4, v[3], v[7], s0, c0 + 0.25 * dc, b->dl[0]);
            panel_point(p1, p4, v[3], v[7], s1, c0 + 0.25 * dc, b->dl[1]);
            panel_point(p1, p4, v[3], v[7], sm, c0 + 0.25 * dc, b->dmid);
            panel_point(p1, p4, v[3], v[7], sm, c0 + 0.75 * dc, b->coll);
            panel_point(p1, p4, v[3], v[7], sm, c0 + 0.5 * dc, b->ref);
            memcpy(b->normal, normal, sizeof normal);
            memcpy(b->espan, espan, sizeof espan);
            b->gamma = atan2(espan[2], espan[1]);
            b->span = (s1 - s0) * slen;
            b->chord = dc * (v[3] + sm * (v[7] - v[3]));
            b->area = b->chord * b->span;
            b->tan_sweep = (b->dl[1][0] - b->dl[0][0]) / b->span;
            if (!(b->area > 1e-14 * scale * scale) || !(b->chord > 1e-12 * scale)) {
                free(fs);
                free(fc);
                return fl_card_fail(ctx, c, F_EID, "EID", "box %lld (strip %d, row %d) has a zero area or chord "
                                    "(chord %g, span %g)", (long long)b->id, i + 1, j + 1, b->chord, b->span);
            }
        }
    }
    set->npanel++;
    free(fs);
    free(fc);
    return FL_EXIT_OK;
}

/* qsort context-free comparators over a helper array. */
typedef struct id_index { int64_t id; size_t i; } id_index;
static int cmp_id(const void *a, const void *b)
{
    const id_index *x = a, *y = b;
    return (x->id > y->id) - (x->id < y->id);
}

typedef struct pt_index { double x[3]; size_t i; } pt_index;
static int cmp_pt(const void *a, const void *b)
{
    const pt_index *x = a, *y = b;
    return (x->x[0] > y->x[0]) - (x->x[0] < y->x[0]);
}

static int check_ids_and_points(fl_ctx *ctx, fl_aerobox_set *s)
{
    size_t n = s->nbox;
    id_index *ix = fl_malloc(ctx, n, sizeof *ix);
    if (!ix)
        return ctx->status;
    for (size_t i = 0; i < n; i++)
        ix[i] = (id_index){s->box[i].id, i};
    qsort(ix, n, sizeof *ix, cmp_id);
    for (size_t i = 1; i < n; i++)
        if (ix[i].id == ix[i - 1].id) {
            const fl_aerobox *a = &s->box[ix[i - 1].i], *b = &s->box[ix[i].i];
            if (b->kind != FL_BOX_LIFT && a->kind == FL_BOX_LIFT) {
                const fl_aerobox *t = a;
                a = b;
                b = t;
            }
            int rc;
            if (b->kind == FL_BOX_LIFT)
                rc = fl_card_fail(ctx, s->panel[b->panel].card, F_EID, "EID", "box id %lld is also a box of %s %lld "
                                  "(box ids run from EID to EID+NSPAN*NCHORD-1)", (long long)b->id,
                                  a->kind == FL_BOX_LIFT ? "CAERO1" : "CAERO2", (long long)a->caero);
            else
                rc = fl_card_fail(ctx, s->body[b->body].card, 1, "EID", "element id %lld is also an element of "
                                  "CAERO2 %lld (a body's ids run from EID over its slender elements and "
                                  "interference panels)", (long long)b->id, (long long)a->caero);
            free(ix);
            return rc;
        }
    s->by_id = fl_malloc(ctx, n, sizeof *s->by_id);
    if (!s->by_id) {
        free(ix);
        return ctx->status;
    }
    for (size_t i = 0; i < n; i++)
        s->by_id[i] = ix[i].i;
    free(ix);

    /* Coincident collocation points of different panels: sort by x and compare within a window. */
    double smax = 0;
    for (size_t i = 0; i < n; i++)
        smax = fmax(smax, fmax(s->box[i].span, s->box[i].chord));
    double tol = 1e-9 * smax;
    pt_index *px = fl_malloc(ctx, n, sizeof *px);
    if (!px)
        return ctx->status;
    for (size_t i = 0; i < n; i++) {
        memcpy(px[i].x, s->box[i].coll, sizeof px[i].x);
        px[i].i = i;
    }
    qsort(px, n, sizeof *px, cmp_pt);
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n && px[j].x[0] - px[i].x[0] <= tol; j++) {
            double d[3] = {px[j].x[0] - px[i].x[0], px[j].x[1] - px[i].x[1], px[j].x[2] - px[i].x[2]};
            if (sqrt(dot3(d, d)) <= tol) {
                const fl_aerobox *a = &s->box[px[i].i], *b = &s->box[px[j].i];
                if (a->caero == b->caero)
                    continue;   /* impossible within a panel (positive areas); kept for safety */
                if (a->kind != FL_BOX_LIFT || b->kind != FL_BOX_LIFT)
                    continue;   /* a body's z and y elements share their point; bodies: piercing check */
                const fl_aerobox *first = a->panel < b->panel ? a : b, *second = a->panel < b->panel ? b : a;
                int rc = fl_card_fail(ctx, s->panel[second->panel].card, F_EID, "EID",
                                      "collocation point of box %lld coincides with that of box %lld of CAERO1 "
                                      "%lld (overlapping surfaces)", (long long)second->id, (long long)first->id,
                                      (long long)first->caero);
                free(px);
                return rc;
            }
        }
    free(px);
    return FL_EXIT_OK;
}

int fl_aerobox_build(fl_ctx *ctx, const fl_deck *deck, const fl_model *model, fl_aerobox_set **out)
{
    *out = NULL;
    fl_aerobox_set *s = fl_calloc(ctx, 1, sizeof *s);
    if (!s)
        return ctx->status;
    for (int k = 0; k < 3; k++)
        s->t[k][k] = 1.0;
    int rc = FL_EXIT_OK;
    s->acsid = model->aero.present ? model->aero.acsid : 0;
    if (s->acsid != 0) {
        const fl_coord *a = fl_model_coord(model, s->acsid);
        if (!a) {
            rc = fl_card_fail(ctx, model->aero.card, 1, "ACSID", "coordinate system %lld not found",
                              (long long)s->acsid);
            goto fail;
        }
        if (a->type != 'R') {
            rc = fl_card_fail(ctx, model->aero.card, 1, "ACSID", "the aerodynamic system %lld must be "
                              "rectangular (CORD2R)", (long long)s->acsid);
            goto fail;
        }
        memcpy(s->origin, a->origin, sizeof s->origin);
        memcpy(s->t, a->t, sizeof s->t);
    }
    size_t np = fl_deck_count(deck, "CAERO1"), cap = 0;
    s->panel = fl_calloc(ctx, np, sizeof *s->panel);
    if (!s->panel) {
        rc = ctx->status;
        goto fail;
    }
    for (const fl_card *c = fl_deck_next(deck, "CAERO1", NULL); c; c = fl_deck_next(deck, "CAERO1", c))
        if ((rc = build_panel(ctx, deck, model, s, c, &cap)) != FL_EXIT_OK)
            goto fail;
    s->nlift = s->nbox;
    if ((rc = fl_aerobody_build(ctx, deck, model, s, &cap)) != FL_EXIT_OK)
        goto fail;
    if ((rc = check_ids_and_points(ctx, s)) != FL_EXIT_OK)
        goto fail;
    if (s->nbody && (rc = fl_aerobody_check_piercing(ctx, s)) != FL_EXIT_OK)
        goto fail;
    *out = s;
    return FL_EXIT_OK;
fail:
    fl_aerobox_free(s);
    return rc;
}

void fl_aerobox_free(fl_aerobox_set *s)
{
    if (!s)
        return;
    free(s->box);
    free(s->panel);
    free(s->by_id);
    free(s->body);
    free(s);
}

long fl_aerobox_find(const fl_aerobox_set *s, int64_t id)
{
    size_t lo = 0, hi = s->nbox;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int64_t v = s->box[s->by_id[mid]].id;
        if (v == id)
            return (long)s->by_id[mid];
        if (v < id)
            lo = mid + 1;
        else
            hi = mid;
    }
    return -1;
}

int fl_aerobox_check_labels(fl_ctx *ctx, const char *aero_path, const char *deck_path, const fl_aerobox_set *boxes,
                            const fl_matrix *m, bool rows)
{
    size_t nb = boxes->nbox, have = rows ? m->nrows : m->ncols;
    char **lab = rows ? m->row_labels : m->col_labels;
    if (have != nb)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s has %zu boxes but the deck %s has %zu", aero_path, m->name, have,
                       deck_path, nb);
    for (size_t i = 0; i < nb; i++) {
        char want[48];
        snprintf(want, sizeof want, "box %lld", (long long)boxes->box[i].id);
        if (lab && (!lab[i] || strcmp(lab[i], want)))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s box %zu is '%s' but the deck's box %zu is %s: the aerodynamic "
                           "file was made from other boxes", aero_path, m->name, i + 1, lab[i] ? lab[i] : "(none)",
                           i + 1, want);
    }
    return FL_EXIT_OK;
}
