/*
 * upstream.c - what loads takes from its upstream files besides the modal data (input.c): the kinds of the
 * modal and aerodynamic files, and the flight condition and generalized coordinates of the equations of motion,
 * checked against the modal file (docs/loads.md).
 */
#include "loads.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int loads_check_modal_kind(fl_ctx *ctx, const fl_matfile *modal, const char *path)
{
    if (!modal->kind || (strcmp(modal->kind, "interp") && strcmp(modal->kind, "modes")))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: is a '%s' file, expected the modal file of interp (or modes)", path,
                       modal->kind ? modal->kind : "(no kind)");
    return FL_EXIT_OK;
}

int loads_check_aero_kind(fl_ctx *ctx, const fl_matfile *aero, const char *path)
{
    if (!aero->kind || (strcmp(aero->kind, "dublat-aic") && strcmp(aero->kind, "dublat-gaf")))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: is a '%s' file, expected dublat's AIC file (kind dublat-aic)", path,
                       aero->kind ? aero->kind : "(no kind)");
    return FL_EXIT_OK;
}

static int need_attr(fl_ctx *ctx, const char *path, const fl_matrix *a, const char *key, double *v)
{
    if (!fl_matrix_get_real(a, key, v))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: matrix %s has no %s attribute (docs/equations-file.md)", path, a->name,
                       key);
    return FL_EXIT_OK;
}

int loads_read_eom(fl_ctx *ctx, const fl_matfile *eom, const char *path, const fl_matfile *modal,
                   const char *modal_path, loads_model *m, loads_flight *f)
{
    if (!eom->kind || (strcmp(eom->kind, "eom") && strcmp(eom->kind, "eqmod")))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: is a '%s' file, expected the equations of motion (kind eom)", path,
                       eom->kind ? eom->kind : "(no kind)");
    fl_matrix *mhh;
    int rc = fl_matfile_need(ctx, eom, path, "MHH", NULL, &mhh);
    if (rc)
        return rc;
    int64_t opt = 1;
    if ((rc = need_attr(ctx, path, mhh, "MACH", &f->mach)) || (rc = need_attr(ctx, path, mhh, "VEL", &f->vel)) ||
        (rc = need_attr(ctx, path, mhh, "RHO", &f->rho)) || (rc = need_attr(ctx, path, mhh, "Q", &f->qbar)) ||
        (rc = need_attr(ctx, path, mhh, "REFC", &f->refc)))
        return rc;
    if (!(f->vel > 0) || !(f->refc > 0))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: VEL and REFC must be positive", path);
    f->set = fl_matrix_get_str(mhh, "SET");
    fl_matrix_get_int(mhh, "OPTION", &opt);
    f->option = (int)opt;
    /* coordinates: same number, same generalized mass (eom takes interp's MHH as it is); labels either equal
     * or renamed by eom (rigid-body and control-surface coordinates) */
    if (!mhh->row_labels)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH has no row labels (the generalized coordinates, as in %s)", path,
                       modal_path);
    if (mhh->nrows != m->n || mhh->ncols != m->n)
        return fl_fail(ctx, FL_EXIT_INPUT, "inconsistent generalized coordinates: %s has %zu coordinates (MHH %zu x "
                       "%zu), %s has %zu modes", path, mhh->nrows, mhh->nrows, mhh->ncols, modal_path, m->n);
    const fl_matrix *mm = fl_matfile_find(modal, "MHH", NULL);
    const fl_matrix *coords = fl_matfile_find(eom, "COORDS", NULL);
    double big = 0;
    for (size_t a = 0; a < m->n * m->n; a++)
        big = fmax(big, fabs(creal(fl_matrix_get(mhh, a % m->n, a / m->n))));
    for (size_t c = 0; c < m->n; c++) {
        const char *le = mhh->row_labels[c];
        if (!le || !*le)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH row %zu has no label", path, c + 1);
        for (size_t q = 0; q < c; q++)   /* the load equations' columns: their readers refuse two equal labels */
            if (!strcmp(mhh->row_labels[q], le))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: MHH rows %zu and %zu have the same label '%s'", path, q + 1,
                               c + 1, le);
        double type = 0;
        if (coords && coords->nrows == m->n)
            type = creal(fl_matrix_get(coords, c, 0));
        if (strcmp(le, m->coord[c]) && type == 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "inconsistent generalized coordinates: coordinate %zu is '%s' in %s but "
                           "'%s' in %s", c + 1, le, path, m->coord[c], modal_path);
        if (mm && mm->nrows == m->n && mm->ncols == m->n)
            for (size_t r = 0; r < m->n; r++) {
                double a = creal(fl_matrix_get(mm, r, c)), b = creal(fl_matrix_get(mhh, r, c));
                if (fabs(a - b) > 1e-9 * big)
                    return fl_fail(ctx, FL_EXIT_INPUT, "inconsistent generalized coordinates: MHH(%zu, %zu) = %.10g in "
                                   "%s but %.10g in %s (equations made from another modal file?)", r + 1, c + 1, b,
                                   path, a, modal_path);
            }
        char *l = fl_strdup(ctx, le);
        if (!l)
            return FL_EXIT_NOMEM;
        free(m->coord[c]);
        m->coord[c] = l;
    }
    return FL_EXIT_OK;
}

