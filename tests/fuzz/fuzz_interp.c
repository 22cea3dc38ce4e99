/*
 * fuzz_interp.c - libFuzzer target for interp's readers and what follows them: the cards of
 * interp/interp_cards.c (SPLINE1, SPLINE2, SPLINEMP, SPLINEMA, SPLINEPL, AESURF, AELIST, RBMODE, CSMODE,
 * NODEADD, NODEDEL, MODEDEL, with SET1 and the boxes of fl_aerobox), the structural-data readers of
 * interp/interp_struct.c for a Nastran punch or .f06 file (the grids' displacement systems from the deck),
 * the node and mode edits (interp_struct_edit) and the spline build (interp_build: surface and beam splines,
 * motion points and axes, polynomial and control-surface modes).
 *
 * Input: a deck, optionally followed by a line "$$PCH" or "$$F06" and the text of a punch or .f06 file (the
 * deck reader takes "$" lines for comments, so the deck part is read up to that line). Without one, the
 * structural data are made here: two modes over every GRID of the deck, smooth in x and y. Inputs that mention
 * INCLUDE are skipped. Invariants beyond "no sanitizer report": a refusal carries a documented exit code and a
 * message; accepted cards give splines with a known method, a grid list that is sorted (SET1) or non-empty
 * (point/axis) and finite attachment parameters; the structural data after the edits pass interp_struct_check
 * (finite), have unique grid ids and mode numbers, and grid and mode look-ups find themselves; a completed
 * build has every value of every output matrix finite (what fl_matfile_write would otherwise refuse).
 */
#include "fuzz_common.h"

#include <math.h>

#include "../../interp/interp_build.h"
#include "../../interp/interp_cards.h"
#include "../../interp/interp_struct.h"
#include "fuzz_interp_struct.h"

/* Structural data made from the deck's grids: mode 1 = plunge + x/10, mode 2 = y^2/100 (basic, T3 and the
 * matching rotations), frequencies 1 and 2 Hz, unit generalized masses. */
static interp_struct *synthetic_struct(const fl_model *m)
{
    interp_struct *s = calloc(1, sizeof *s);
    size_t ng = m->ngrids, nm = 2;
    if (!s)
        abort();
    s->ngrid = ng;
    s->nmode = nm;
    s->gid = calloc(ng ? ng : 1, sizeof *s->gid);
    s->xb = calloc(3 * ng + 1, sizeof *s->xb);
    s->mode = calloc(nm, sizeof *s->mode);
    s->kind = calloc(nm, sizeof *s->kind);
    s->phi = calloc(6 * ng * nm + 1, sizeof *s->phi);
    s->freq = calloc(nm, sizeof *s->freq);
    s->mhh = calloc(nm * nm, sizeof *s->mhh);
    s->khh = calloc(nm * nm, sizeof *s->khh);
    if (!s->gid || !s->xb || !s->mode || !s->kind || !s->phi || !s->freq || !s->mhh || !s->khh)
        abort();
    for (size_t g = 0; g < ng; g++) {
        const fl_grid *gr = &m->grids[g];
        s->gid[g] = gr->id;
        memcpy(&s->xb[3 * g], gr->xb, sizeof gr->xb);
        double *p1 = &s->phi[6 * g], *p2 = &s->phi[6 * g + 6 * ng];
        p1[2] = 1.0 + gr->xb[0] / 10.0;
        p1[4] = -1.0 / 10.0;
        p2[2] = gr->xb[1] * gr->xb[1] / 100.0;
        p2[3] = 2.0 * gr->xb[1] / 100.0;
        if (!isfinite(p1[2]) || !isfinite(p2[2]) || !isfinite(p2[3]))   /* absurd coordinates: keep it finite */
            p1[2] = p2[2] = p2[3] = 0.0;
    }
    for (size_t k = 0; k < nm; k++) {
        s->mode[k] = (int64_t)k + 1;
        s->kind[k] = MODE_INPUT;
        s->freq[k] = (double)(k + 1);
        s->mhh[k + k * nm] = 1.0;
        s->khh[k + k * nm] = pow(2.0 * M_PI * s->freq[k], 2.0);
    }
    return s;
}

static void check_cards(const interp_cards *c)
{
    for (size_t i = 0; i < c->nspl; i++) {
        const interp_spline *sp = &c->spl[i];
        FUZZ_CHECK(sp->method >= INTERP_POINT && sp->method <= INTERP_POLY);
        FUZZ_CHECK(isfinite(sp->dz) && isfinite(sp->dtor) && isfinite(sp->dthx) && isfinite(sp->dthy));
        if (sp->method == INTERP_SURFACE || sp->method == INTERP_BEAM)
            for (size_t k = 1; k < sp->ngrids; k++)
                FUZZ_CHECK(sp->grids[k] > sp->grids[k - 1]);
        if (sp->method == INTERP_POINT || sp->method == INTERP_AXIS)
            FUZZ_CHECK(sp->ngrids >= 1);
        if (sp->method == INTERP_POLY) {
            FUZZ_CHECK(sp->nx >= 0 && sp->ny >= 0);
            for (int k = 0; k < (sp->nx + 1) * (sp->ny + 1); k++)
                FUZZ_CHECK(isfinite(sp->coef[k]));
        }
    }
    for (size_t i = 0; i < c->ncs; i++)
        FUZZ_CHECK(isfinite(c->cs[i].mass) && isfinite(c->cs[i].sh) && c->cs[i].ih > 0 && isfinite(c->cs[i].ih)
                   && isfinite(c->cs[i].freq) && c->cs[i].freq >= 0);
    for (size_t i = 0; i < c->nrb; i++)
        for (int q = 0; q < 3; q++)
            FUZZ_CHECK(isfinite(c->rb[i].x[q]));
}

/* Every matrix of a completed build is finite. */
static void check_output(const fl_matfile *f)
{
    for (size_t k = 0; k < f->nmats; k++) {
        const fl_matrix *a = f->mats[k];
        size_t n = a->storage == FL_SPARSE ? a->nnz : a->nrows * a->ncols;
        for (size_t i = 0; i < n; i++)
            FUZZ_CHECK(a->re ? isfinite(a->re[i]) : (isfinite(creal(a->cx[i])) && isfinite(cimag(a->cx[i]))));
    }
}

/* Where the structural file starts ("$$PCH" / "$$F06" at the start of a line), its kind, or NULL. */
static const char *struct_part(const char *text, int *kind)
{
    for (const char *p = text; p; p = strchr(p, '\n')) {
        if (*p == '\n')
            p++;
        if (!strncmp(p, "$$PCH", 5) || !strncmp(p, "$$F06", 5)) {
            *kind = p[2] == 'P' ? 1 : 2;
            return p;
        }
    }
    return NULL;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        abort();
    memcpy(text, data, size);
    text[size] = '\0';
    int kind = 0;
    const char *spart = struct_part(text, &kind);
    size_t ndeck = spart ? (size_t)(spart - text) : size;
    fl_deck *d = fuzz_deck_from_input(data, ndeck, "fuzz_interp");
    fl_model *model = d ? fuzz_model_of(d, "fuzz_interp") : NULL;
    if (!model)
        goto out;
    fl_ctx c;
    fuzz_ctx(&c, "fuzz_interp");
    fl_aerobox_set *bs = NULL;
    interp_cards *cards = NULL;
    interp_struct *s = NULL;
    fl_matfile *out = fl_matfile_new(&c, "interp", "interp", FL_VERSION, 0, NULL);
    if (!out)
        abort();
    int rc = fl_aerobox_build(&c, d, model, &bs);
    if (!rc)
        rc = interp_cards_read(&c, d, model, &cards);
    if (!rc)
        check_cards(cards);
    if (!rc && kind) {
        char path[600];
        const char *body = strchr(spart, '\n');
        body = body ? body + 1 : spart + strlen(spart);
        snprintf(path, sizeof path, "%s/struct.%s", fuzz_scratch_dir(), kind == 1 ? "pch" : "f06");
        fuzz_write_file(path, body, strlen(body));
        rc = kind == 1 ? interp_struct_read_punch(&c, path, model, out, &s)
                       : interp_struct_read_f06(&c, path, model, out, &s);
    } else if (!rc) {
        s = synthetic_struct(model);
    }
    if (!rc)
        rc = interp_struct_edit(&c, s, cards, model, bs->origin, (const double(*)[3])bs->t);
    if (!rc)
        fuzz_check_interp_struct(s);
    if (!rc && bs->nbox > 0 && bs->nbox <= 400 && s->ngrid <= 400) {
        rc = interp_build(&c, model, bs, cards, s, out);
        if (!rc)
            check_output(out);
    }
    if (rc)
        fuzz_check_failure(&c, rc);
    fl_matfile_free(out);
    interp_struct_free(s);
    interp_cards_free(cards);
    fl_aerobox_free(bs);
    fl_ctx_done(&c);
out:
    fl_model_free(model);
    fl_deck_free(d);
    free(text);
    return 0;
}
