/*
 * upstream.c - the kinds of eom's upstream files (docs/eom.md): the modal file of interp (or modes), and the
 * aerodynamic file the option needs.
 */
#include "eom.h"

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
