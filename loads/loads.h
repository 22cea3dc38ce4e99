/*
 * loads.h - the modules of `loads` (DYLOFLEX's LOADS: load equations by the summation of forces).
 *
 * Every load is one row of the load equations (docs/loads.md, DYLOFLEX eq. 5)
 *
 *     LOAD = LM1 q + LM2 q' + LM3 q'' + LM4(k) q + LM5(k) q' + LC3(k) alpha_g
 *
 * built from weights on the quantities the upstream files give:
 *   - kinematic weights on the grid displacements (PHIG rows, basic components) and on the box quantities
 *     (PHIKD, PHIKC, PHIKS): AVD sensors (into LM1, LM2 or LM3);
 *   - inertia weights on the grid inertia forces -MGG PHIG q'' (basic components) and on panel masses
 *     (PLMASS) moving with their box: NPLDS and VBMT (into LM3);
 *   - aerodynamic weights on the box normal forces f_j = qbar A_j dCp_j: PLDS, NPLDS, VBMT (into LM4, LM5,
 *     LC3 at every reduced frequency).
 * Files: cards.c (the cards), input.c (the upstream files and their consistency), build.c (the summation),
 * output.c (the load-equation file).
 */
#ifndef LOADS_H
#define LOADS_H

#include "fl.h"
#include "fl_aerobox.h"

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* The four DYLOFLEX modules (column "module" of LOADDEF). */
enum loads_module { LD_AVD = 1, LD_PLDS = 2, LD_NPLDS = 3, LD_VBMT = 4 };

/* Which structural matrix the kinematic part of a row goes to: none, LM1 (displacement), LM2 (velocity),
 * LM3 (acceleration). */
enum loads_kin { LD_KIN_NONE = 0, LD_KIN_DISP = 1, LD_KIN_VEL = 2, LD_KIN_ACC = 3 };

/* One load row. Weight arrays are NULL when unused. */
typedef struct loads_row {
    char *label;            /* e.g. "WR1 MX", "ACC1 A3", "PL1 1005 FN" (owned)                            */
    char *station;          /* station / sensor / panel-set name (owned)                                   */
    int module;             /* enum loads_module                                                           */
    int comp;               /* 1..6: T1 T2 T3 (force or translation) R1 R2 R3 (moment or rotation)       */
    int kin;                /* enum loads_kin                                                              */
    int dimf, diml, dimt;   /* units: force^dimf length^diml time^dimt (angles in rad are dimensionless) */
    double *gkin;           /* 6 ngrid: weights on grid displacements (AVD)                                */
    double *ginert;         /* 6 ngrid: weights on the grid inertia forces (force/moment in basic)         */
    double *bkin[3];        /* nbox: weights on PHIKD, PHIKC, PHIKS (AVD at boxes)                          */
    double *binert[3];      /* nbox: weights on PHIKD, PHIKC, PHIKS of the PLMASS inertia forces (LM3 gets
                               -sum binert . PHIK: mass x lever, the mass centre moving with its box)      */
    double *baero;          /* nbox: weights on the box normal aerodynamic forces                           */
} loads_row;

/* A panel mass (PLMASS): mass m on box `box`, centre DX aft of the box's mid-chord reference point. */
typedef struct loads_plmass {
    int64_t box;
    double mass, dx;
    const fl_card *card;
} loads_plmass;

/* Unit names for the listing and LOADDEF (LDUNITS), default "F", "L", "s". */
typedef struct loads_units {
    const char *force, *length, *time;
} loads_units;

/* Everything the summation needs about the structure and the boxes. Arrays are column major. */
typedef struct loads_model {
    size_t n;               /* generalized coordinates                                                     */
    char **coord;           /* n output labels (those of the equations of motion, else the modal file's)   */
    size_t ngrid;           /* grids with rows in PHIG                                                     */
    int64_t *grid_id;       /* ngrid ids, in PHIG order                                                    */
    double *grid_x;         /* 3 ngrid basic positions                                                     */
    double *phig;           /* 6 ngrid x n: grid displacements, basic components, rows grid-major T1..R3   */
    const fl_matrix *mgg;   /* 6 ngrid x 6 ngrid lumped mass, rows/cols in the order of phig (NULL: none)  */
    size_t *mgg_map;        /* mgg index -> phig row (mgg's own labels matched to PHIG's)                  */
    const fl_aerobox_set *boxes; /* NULL when the deck has no CAERO1                                       */
    size_t nbox;
    double *phikd, *phikc, *phiks;  /* nbox x n (NULL when the modal file has none)                       */
    double (*box_dmid)[3];  /* nbox doublet-line midpoints, basic (where the box force acts)               */
    double (*box_n)[3];     /* nbox unit normals, basic                                                     */
    double (*box_ref)[3];   /* nbox mid-chord reference points, basic                                      */
    double (*box_ex)[3];    /* nbox aerodynamic x axis, basic                                               */
} loads_model;

/* The load definitions read from the deck (cards.c). */
typedef struct loads_defs {
    loads_row *row;
    size_t nrow, cap;
    loads_plmass *plm;
    size_t nplm;
    loads_units units;
} loads_defs;

void loads_defs_free(loads_defs *d);

/*
 * The modal data of the upstream file f (kind interp, or modes with every grid in basic): PHIG (grids of the
 * deck fm), MGG (optional), PHIKD/PHIKC/PHIKS (optional; rows must be the boxes of `boxes` in order) and the
 * box geometry in basic. m->coord are PHIG's column labels. m keeps pointers into f and boxes.
 */
int loads_model_build(fl_ctx *ctx, const fl_matfile *f, const char *path, const fl_model *fm,
                      const fl_aerobox_set *boxes, loads_model *m);
void loads_model_free(loads_model *m);

/* The flight condition of the equations of motion (attributes of their MHH; option: OPTION, default 1). */
typedef struct loads_flight {
    double mach, vel, rho, qbar, refc;
    const char *set;         /* SET attribute ("SYM", "ANTI") or NULL; points into the equations file          */
    int option;
} loads_flight;

/* The kinds loads accepts (upstream.c): interp or modes for the modal file, dublat-aic or dublat-gaf for the
 * aerodynamic file. FL_EXIT_INPUT naming path otherwise. */
int loads_check_modal_kind(fl_ctx *ctx, const fl_matfile *modal, const char *path);
int loads_check_aero_kind(fl_ctx *ctx, const fl_matfile *aero, const char *path);
/* The equations of motion eom (path; kind eom or eqmod) for the modal data m built from modal (modal_path):
 * the flight condition into f, and the generalized coordinates checked against the modal file's (same number,
 * labels equal or renamed by eom as COORDS says, the same MHH to 1e-9); m->coord takes the equations' labels.
 * FL_EXIT_INPUT "inconsistent generalized coordinates: ..." naming both files otherwise. */
int loads_read_eom(fl_ctx *ctx, const fl_matfile *eom, const char *path, const fl_matfile *modal,
                   const char *modal_path, loads_model *m, loads_flight *f);

/* The gust of the equations of motion (eom's EOMOPT PENETR and GUSTDIR, GUST X0): penetration, direction
 * ('V' +z or 'L' +y of the aerodynamic system; default from the set: SYM vertical, ANTI lateral). */
typedef struct loads_gust {
    bool penetration;
    char dir;
    double x0;
} loads_gust;
int loads_read_gust(fl_ctx *ctx, const fl_deck *deck, int option, const char *set, loads_gust *g);

/*
 * Read AVDPNT, PLDS, NPLDS, MONPNT1 (with AECOMP, AECOMPL, AELIST, SET1, MONCUT), PLMASS and LDUNITS from
 * the deck and turn them into weighted rows on the model (docs/cards.md, "loads"). Bad cards are input
 * errors naming card, field and line; a deck with no load card is an error.
 */
int loads_read_defs(fl_ctx *ctx, const fl_deck *deck, const fl_model *fm, const loads_model *m, loads_defs *d);

/* Structural part of the load equations: LM1, LM2, LM3 (nl x n each, column major, zero-filled by the
 * caller). */
int loads_structural(fl_ctx *ctx, const loads_model *m, const loads_defs *d, double *lm1, double *lm2,
                     double *lm3);

/*
 * Box forces per unit generalized coordinate and per unit gust angle at one reduced frequency:
 * F (nbox x (n + ng)) = qbar diag(A) AJJ^-1 [W, G], W = -(PHIKS + i (2k/REFC) PHIKC) (dublat's normalwash),
 * G (nbox x ng) the gust normalwash columns. ajj: nbox x nbox complex (column major).
 */
int loads_box_forces(fl_ctx *ctx, const loads_model *m, const double complex *ajj, double k, double refc,
                     double qbar, const double complex *g, size_t ng, double complex *f, const char *what);

/* Aerodynamic rows: out (nl x ncol) = BAERO (nl x nbox) F (nbox x ncol). */
void loads_aero_rows(const loads_model *m, const loads_defs *d, const double complex *f, size_t ncol,
                     double complex *out);

/* Generalized forces of the box forces, for the balance with the equations of motion: out (n x ncol) =
 * PHIKD^T F / qbar. */
void loads_generalized(const loads_model *m, const double complex *f, size_t ncol, double qbar,
                       double complex *out);

/* Indicial function a0 - sum a_i e^{-b_i s} and its frequency response a0 - sum a_i ik/(ik + b_i). */
typedef struct loads_indicial {
    size_t n;
    double a0, a[8], b[8];
} loads_indicial;
double complex loads_indicial_freq(const loads_indicial *f, double k);
/* Jones's Wagner and Kussner approximations (NACA Report 681), overridden by eom's EOMIND cards. */
int loads_read_indicial(fl_ctx *ctx, const fl_deck *deck, loads_indicial *wagner, loads_indicial *kussner);

/* Points of a component after a cut: true for a point on the kept side of the plane through p0 with normal
 * e (basic), i.e. (x - p0) . e > 0. */
bool loads_outboard(const double x[3], const double p0[3], const double e[3]);

/* Index of the box (0..nbox-1) whose planform contains the projection of the basic point x along the box
 * normal, -1 if none (grid-to-box mass association of NPLDS). */
long loads_box_containing(const loads_model *m, const double x[3]);

#endif
