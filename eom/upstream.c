/*
 * upstream.c - the kinds of eom's upstream files (docs/eom.md): the modal file of interp (or modes), and the
 * aerodynamic file the option needs; the reduced frequencies of the aerodynamic file and its coordinates and
 * boxes, checked against the modal file and the deck.
 */
#include "eom.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int eom_check_modal_kind(fl_ctx *ctx, const fl_matfile *modal, const char *path)
{
    if (!modal->kind || (strcmp(modal->kind, "interp") && strcmp(modal->kind, "modes")))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: is a '%s' file, expected the modal file of interp (or modes)", path,
                       modal->kind ? modal->kind : "(no kind)");
    return FL_EXIT_OK;
}

int eom_check_aero_kind(fl_ctx *ctx, const fl_matfile *aero, const char *path, int option)
{
    /* option 4 is option 3 with flexstab's steady AIC (same matrices, KFREQ = 0, any Mach flexstab covers) */
    const char *want = option == 1 ? "dublat-gaf" : option == 4 ? "flexstab" : "dublat-aic";
    if (!aero->kind || (strcmp(aero->kind, want) &&
                        !(option > 1 && !strcmp(aero->kind, "dublat-gaf") && fl_matfile_find(aero, "AJJ", NULL))))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: is a '%s' file, expected '%s' for option %d", path,
                       aero->kind ? aero->kind : "(no kind)", want, option);
    return FL_EXIT_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int eom_aero_klist(fl_ctx *ctx, const fl_matfile *f, const char *path, const char *name, const eom_cond *cond,
                   double **kf, size_t *nk)
{
    *kf = NULL;
    *nk = 0;
    size_t cnt = 0;
    for (size_t i = 0; i < f->nmats; i++)
        cnt += !strcmp(f->mats[i]->name, name);
    if (!(*kf = fl_calloc(ctx, cnt, sizeof **kf)))
        return FL_EXIT_NOMEM;
    double *other = fl_calloc(ctx, cnt + 1, sizeof *other);
    size_t nother = 0;
    if (!other)
        return FL_EXIT_NOMEM;
    for (size_t i = 0; i < f->nmats; i++) {
        const fl_matrix *m = f->mats[i];
        double mach, k;
        if (strcmp(m->name, name))
            continue;
        if (!fl_matrix_get_real(m, "MACH", &mach) || !fl_matrix_get_real(m, "KFREQ", &k)) {
            free(other);
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s (record %zu) lacks the MACH or KFREQ attribute", path, name,
                           i + 1);
        }
        if (fabs(mach - cond->mach) > 1e-6) {
            size_t q = 0;
            while (q < nother && fabs(other[q] - mach) > 1e-6)
                q++;
            if (q == nother)
                other[nother++] = mach;
            continue;
        }
        double refc;
        if (fl_matrix_get_real(m, "REFC", &refc) && fabs(refc - cond->refc) > 1e-9 * cond->refc) {
            free(other);
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s at k = %g has REFC = %g but the deck's AERO REFC is %g: the "
                           "reduced frequencies would mean other frequencies", path, name, k, refc, cond->refc);
        }
        (*kf)[(*nk)++] = k;
    }
    if (*nk == 0) {
        /* name the Mach numbers the file has */
        qsort(other, nother, sizeof *other, cmp_double);
        char list[200] = "none";
        size_t len = 0;
        for (size_t q = 0; q < nother && len + 40 < sizeof list; q++)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s%g", q ? ", " : "", other[q]);
        if (nother > 0 && len + 40 >= sizeof list)
            snprintf(list + len, sizeof list - len, ", ...");
        free(other);
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no %s at the flight Mach number %g (the file has Mach %s): eom does not "
                       "interpolate in Mach", path, name, cond->mach, list);
    }
    free(other);
    qsort(*kf, *nk, sizeof **kf, cmp_double);
    for (size_t i = 1; i < *nk; i++)
        if ((*kf)[i] - (*kf)[i - 1] <= 1e-12 * fmax(1.0, (*kf)[i]))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: two %s matrices at MACH = %g, KFREQ = %g", path, name, cond->mach,
                           (*kf)[i]);
    return FL_EXIT_OK;
}

int eom_check_coord_labels(fl_ctx *ctx, const char *aero_path, const char *modal_path, const eom_coords *co,
                           const fl_matrix *m, bool cols)
{
    size_t n = co->n;
    if (m->nrows != n || (cols && m->ncols != n))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s is %zu x %zu but %s has %zu generalized coordinates: "
                       "inconsistent generalized coordinates", aero_path, m->name, m->nrows, m->ncols,
                       modal_path, n);
    for (size_t i = 0; i < n; i++) {
        const char *r = m->row_labels ? m->row_labels[i] : NULL;
        const char *c = cols && m->col_labels ? m->col_labels[i] : NULL;
        if (!r || strcmp(r, co->up_label[i]) || (cols && (!c || strcmp(c, co->up_label[i]))))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s coordinate %zu is labelled '%s' but %s has '%s': inconsistent "
                           "generalized coordinates between the upstream files", aero_path, m->name, i + 1,
                           r ? r : "(none)", modal_path, co->up_label[i]);
    }
    return FL_EXIT_OK;
}

