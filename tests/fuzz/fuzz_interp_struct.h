/*
 * fuzz_interp_struct.h - the invariants of interp's structural data (interp/interp_struct.h), shared by
 * fuzz_interp.c (punch, .f06 and made-up modes after the node and mode edits) and fuzz_upstream_modal.c (a modes
 * matrix file read by interp_struct_read_modes).
 */
#ifndef FUZZ_INTERP_STRUCT_H
#define FUZZ_INTERP_STRUCT_H

#include "fuzz_common.h"

#include "../../interp/interp_struct.h"

/* interp_struct_check passes (finite values, sizes), and grid and mode look-ups find themselves (unique ids). */
static inline void fuzz_check_interp_struct(const interp_struct *s)
{
    fl_ctx c;
    fuzz_ctx(&c, "fuzz_interp");
    FUZZ_CHECK(interp_struct_check(&c, s, "fuzz") == FL_EXIT_OK);
    fl_ctx_done(&c);
    for (size_t g = 0; g < s->ngrid; g++)
        FUZZ_CHECK(interp_struct_grid(s, s->gid[g]) == (long)g);
    for (size_t k = 0; k < s->nmode; k++)
        FUZZ_CHECK(interp_struct_mode(s, s->mode[k]) == (long)k);
}

#endif
