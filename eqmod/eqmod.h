/*
 * eqmod.h - the modules of eqmod: control-system netlists (netlist.c) and the operations of a script on the
 * equations of motion and the load equations (ops.c). Formulation and limits: docs/eqmod.md; the netlist
 * syntax: docs/netlist.md. Arrays are column major (element (i, j) of an r x c matrix at i + j*r).
 */
#ifndef EQMOD_H
#define EQMOD_H

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "fl.h"

/* ---------------------------------------------------------------------------------------------------- */
/* Netlist: the control system as one linear state-space system                                         */
/*   x' = A x + By y + Bw w,  u_d = Cu_d x + Du_d y + Dw_d w  (one u per drive d)                         */
/* with y the sensor signals (rows of the load equations), w the external inputs (pilot's column).       */

typedef enum eqmod_drive_mode { EQMOD_DRIVE_REPLACE = 1, EQMOD_DRIVE_STIFFNESS = 2 } eqmod_drive_mode;

/* Nonlinear elements (docs/netlist.md "Nonlinear elements"): the loop is cut at each one. Its output z is an
 * input of the linear system (like w), its inputs u are outputs of it: u = Ux x + Uy y + Uw w + Uz z. The codes
 * are those of ths's nonlinear elements (ths/td.h ths_nl_type) and of the NLELEM record (docs/equations-file.md
 * section 9). */
typedef enum eqmod_nl_type {
    EQMOD_NL_LIMIT = 1, EQMOD_NL_DEADZONE = 2, EQMOD_NL_RATE = 3, EQMOD_NL_TABLE = 4, EQMOD_NL_HOLD = 5,
    EQMOD_NL_HYST = 6, EQMOD_NL_PRODUCT = 7
} eqmod_nl_type;

typedef struct eqmod_nl {
    char *name;
    eqmod_nl_type type;
    double lo, hi, tf;       /* limits, rate bounds, dead zone or play band; tf: tracking time or period  */
    double g[2];             /* small-signal gains on input 1 and 2 (rate limiter, hysteresis: the lag
                                1 / (tf s + 1) of unit gain)                                             */
    size_t nin, u0;          /* inputs (1, or 2 for a product) and the row of the first in Ux...          */
    size_t ntab;             /* table points                                                            */
    double *tx, *ty;         /* ntab input and output values                                            */
    int line;
} eqmod_nl;

typedef struct eqmod_ss {
    size_t nx, ny, nw, nd;   /* states, sensors, external inputs, drives                                 */
    size_t nz, nu;           /* nonlinear elements (their outputs z) and their inputs u                  */
    double *bz;              /* nx x nz: x' += Bz z                                                      */
    double *dz;              /* nd x nz: u_d += Dz z                                                     */
    double *ux, *uy, *uw, *uz; /* nu x nx, nu x ny, nu x nw, nu x nz: the elements' inputs               */
    eqmod_nl *nl;            /* nz                                                                       */
    double *a;               /* nx x nx                                                                  */
    double *by;              /* nx x ny                                                                  */
    double *bw;              /* nx x nw                                                                  */
    double *cu;              /* nd x nx                                                                  */
    double *du;              /* nd x ny                                                                  */
    double *dw;              /* nd x nw                                                                  */
    char **xlabel;           /* nx state labels, e.g. "yd washout"                                      */
    char **ylabel;           /* ny load-equation row labels of the sensors, e.g. "GYRO V6"               */
    char **wlabel;           /* nw external input names                                                  */
    char **dsurf;            /* nd labels of the driven control-surface coordinates                      */
    eqmod_drive_mode *dmode; /* nd                                                                      */
    double *dstiff;          /* nd actuator stiffness (STIFFNESS mode), else 0                           */
    int *dline;              /* nd netlist line of each drive (messages)                                 */
    int *yline;              /* ny netlist line of each sensor                                           */
} eqmod_ss;

void eqmod_ss_free(eqmod_ss *s);
/* Parse the netlist text (path for messages) and assemble its state-space form. Errors:
 * "path:LINE: what is wrong" (FL_EXIT_INPUT). */
int eqmod_netlist_parse(fl_ctx *ctx, const char *path, const char *text, eqmod_ss *out);
/* Write the netlist's block diagram as Graphviz dot (sensors, inputs, blocks with their transfer functions,
 * sums with signed inputs, drives; edges by signal name) after checking that it assembles (the errors of
 * eqmod_netlist_parse). */
int eqmod_netlist_dot(fl_ctx *ctx, const char *path, const char *text, FILE *out);

/* ---------------------------------------------------------------------------------------------------- */
/* Operations on the files                                                                              */

typedef struct eqmod_input {
    char *name;              /* external input of a netlist (pilot's column)                             */
    double *col;             /* its column of the right-hand side over the n current coordinates         */
    size_t n;
    double *lcol;            /* its column of LC3 over the nl current load rows (command rows), or NULL  */
    size_t nl;
} eqmod_input;

typedef struct eqmod_job {
    fl_matfile *eq;          /* equations (kind eom), modified in place                                  */
    fl_matfile *ld;          /* load equations (kind loads) or NULL                                      */
    const char *eq_path, *ld_path;
    const char *script_path; /* for messages and for netlist paths relative to it                        */
    eqmod_input *inputs;     /* external inputs of the control systems added so far                      */
    size_t ninputs;
    fl_matfile *prov_eq, *prov_ld;  /* output provenance: netlist hashes are recorded here             */
    bool lag_dropped;        /* ASTATE/BSTATE removed (warned once)                                      */
} eqmod_job;

/* Number of generalized coordinates (rows of KHH). */
size_t eqmod_n(const eqmod_job *j);
/* Check the inputs before any operation: KHH square with n > 0 rows, the equations' n x n and n-row matrices
 * of that size, and (with load equations) every load matrix over the coordinates (LM1..LM5, LM4QS, LM5QS)
 * with n columns labelled as the rows of KHH. FL_EXIT_INPUT with a message naming both files. Called by
 * eqmod_run_script. */
int eqmod_check_inputs(fl_ctx *ctx, const eqmod_job *j);
/* Run the whole script text (lines numbered from 1) on the job. */
int eqmod_run_script(fl_ctx *ctx, eqmod_job *j, const char *text);
void eqmod_job_free_inputs(eqmod_job *j);

/* Read a whole text file into a NUL-terminated string (owned by the caller). */
int eqmod_read_text(fl_ctx *ctx, const char *path, char **text);

#endif
