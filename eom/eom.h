/*
 * eom.h - the modules of eom: equations of motion of the flexible airplane in generalized coordinates,
 *
 *     M1 q + M2 q' + M3 q'' + M4 q + M5 q' = C3 alpha_g                     (DYLOFLEX eq. 3)
 *
 * for one flight condition, with one of DYLOFLEX's aerodynamic options (docs/eom.md):
 *   1  doublet-lattice GAF (dublat-gaf QHH, QHJ/QHG), fully unsteady;
 *   2  doublet-lattice AIC (dublat-aic AJJ), fully unsteady, gradual gust penetration;
 *   3  doublet-lattice AIC at k = 0, quasi-steady, Wagner/Kussner indicial functions (eq. 4), its
 *      frequency-domain equivalent and the first-order lag-state form;
 *   4  flexstab steady AIC, quasi-steady as option 3 (the aerodynamic file is flexstab's output).
 * Every array is column major (element (i, j) of an r x c matrix at i + j*r). n = number of generalized
 * coordinates, N = number of aerodynamic boxes.
 */
#ifndef EOM_H
#define EOM_H

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fl.h"
#include "fl_aerobox.h"
#include "fl_linalg.h"

/* ------------------------------------------------------------------------------------------------------
 * Indicial functions (indicial.c)
 * ---------------------------------------------------------------------------------------------------- */

#define EOM_MAXLAG 8

/* phi(s) = a0 - sum_i a_i exp(-b_i s), s = V t / (REFC/2) (distance travelled in semichords).
 * Wagner-type (motion) and Kussner-type (gust) functions both have this form; a0 = 1 for the classical ones. */
typedef struct eom_indicial {
    size_t n;                  /* number of exponential terms, 0..EOM_MAXLAG                          */
    double a0;                 /* final value (1)                                                      */
    double a[EOM_MAXLAG];      /* coefficients                                                          */
    double b[EOM_MAXLAG];      /* exponents (> 0), per semichord                                        */
} eom_indicial;

/* R. T. Jones's approximations (NACA Rep. 681, 1940; formulas.md):
 *   Wagner  phi(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}
 *   Kussner psi(s) = 1 - 0.5 e^{-0.13 s} - 0.5 e^{-s}                                                      */
void eom_wagner_jones(eom_indicial *f);
void eom_kussner_jones(eom_indicial *f);
/* Value at s >= 0 (phi(s) for s < 0 is 0). */
double eom_indicial_value(const eom_indicial *f, double s);
/* Frequency response of the Duhamel convolution with dphi: for u = e^{i k s},
 *   (u * phi)(s) / u(s) = a0 - sum_i a_i i k / (i k + b_i)
 * (k the reduced frequency on the semichord = omega REFC / (2V)). For the Wagner function this is the
 * Jones approximation of Theodorsen's C(k). */
double complex eom_indicial_freq(const eom_indicial *f, double k);
/* Check a user function: 1 <= n <= EOM_MAXLAG, b_i > 0, a0 > 0, phi(0) = a0 - sum a_i in [0, a0]. */
int eom_indicial_check(fl_ctx *ctx, const eom_indicial *f, const char *what);

/* ------------------------------------------------------------------------------------------------------
 * Input: cards and flight condition (cards.c)
 * ---------------------------------------------------------------------------------------------------- */

enum eom_set { EOM_SET_NONE = 0, EOM_SET_SYM = 1, EOM_SET_ANTI = -1 };
enum eom_rbtype { EOM_RB_NONE = -1, EOM_RB_SURGE = 0, EOM_RB_SIDE, EOM_RB_PLUNGE, EOM_RB_ROLL, EOM_RB_PITCH,
                  EOM_RB_YAW };
enum eom_damptype { EOM_DAMP_G = 0, EOM_DAMP_CRIT = 1, EOM_DAMP_Q = 2 };

/* The flight condition (EOMFLT, PARAM MACH / PARAM Q, AERO VELOCITY / REFC). */
typedef struct eom_cond {
    double mach;               /* Mach number                                                          */
    double vel;                /* true airspeed                                                         */
    double rho;                /* density                                                               */
    double qbar;               /* dynamic pressure rho V^2 / 2                                          */
    double refc;               /* reference chord (AERO REFC), k = omega REFC / (2V)                    */
    double alt;                /* altitude when the standard atmosphere was used                        */
    bool has_alt;
} eom_cond;

/* A TABDMP1 table: damping (of TYPE) against natural frequency (Hz), linear interpolation, held at the ends. */
typedef struct eom_tabdmp {
    int64_t tid;
    int type;                  /* enum eom_damptype                                                     */
    size_t n;
    double *f, *g;             /* n frequencies (Hz, increasing) and damping values                     */
} eom_tabdmp;

/* A named rigid-body coordinate (EOMRB). */
typedef struct eom_rb {
    int64_t mode;              /* mode number in the interp file ("mode N")                             */
    int type;                  /* enum eom_rbtype                                                       */
    double x[3];               /* reference point (aero system) for the check of its generalized mass    */
    const fl_card *card;
} eom_rb;

typedef struct eom_setup {
    int option;                /* 1..4                                                                  */
    int set;                   /* enum eom_set                                                          */
    bool penetration;          /* gradual gust penetration                                              */
    char gustdir;              /* 'V' vertical (+z) or 'L' lateral (+y)                                  */
    double x0;                 /* GUST X0: x (aero system) where the gust phase is zero                  */
    double kmin, kmax;         /* reduced-frequency range the aerodynamic file must cover (kmax < 0: none) */
    double *klist;             /* option 3: reduced frequencies of the frequency-domain equivalent       */
    size_t nk;
    eom_indicial wagner, kussner;
    bool have_damp;
    eom_tabdmp damp;
    double grav;               /* gravity acceleration (GRAV card), 0 if absent                          */
    eom_rb *rb;                /* nrb named rigid-body coordinates                                       */
    size_t nrb;
    const fl_card *optcard;    /* the EOMOPT card (NULL when absent)                                     */
    const fl_card *spdcard;    /* the EOMSPD card (NULL when absent)                                     */
    double spd_cd;             /* EOMSPD CD: drag coefficient at trim (0 when absent)                    */
    double spd_refs;           /* EOMSPD REFS: reference area of the complete airplane (0: not given)     */
    double spd_dcdm[3];        /* EOMSPD DCLDM, DCMDM, DCDDM: Mach derivatives at trim                   */
    bool spd_given[3];         /* which of them the card gives (the others from STABDERM or 0)           */
} eom_setup;

/* Read EOMOPT, EOMFLT, EOMIND, EOMRB, TABDMP1, GUST, GRAV, PARAM MACH/Q, AERO and MKAERO from the deck.
 * `units` is used for the altitude of EOMFLT. Errors name the card, field and line. */
int eom_setup_read(fl_ctx *ctx, const fl_deck *d, const fl_model *m, eom_setup *s, eom_cond *c);
void eom_setup_free(eom_setup *s);

/* Damping of TABDMP1 at frequency f (Hz): linear interpolation, constant beyond the ends. */
double eom_tabdmp_value(const eom_tabdmp *t, double f);

/* ------------------------------------------------------------------------------------------------------
 * Generalized coordinates and structural matrices (struct.c)
 * ---------------------------------------------------------------------------------------------------- */

enum eom_ctype { EOM_ELASTIC = 0, EOM_RIGID = 1, EOM_CONTROL = 2, EOM_POLY = 3 };

typedef struct eom_coords {
    size_t n;
    char **up_label;           /* n labels as in the upstream files ("mode 7")                          */
    char **label;              /* n output labels ("mode 7", "plunge", "AILERON")                       */
    int *type;                 /* n enum eom_ctype                                                       */
    int *rbtype;               /* n enum eom_rbtype (EOM_RB_NONE unless named by EOMRB)                  */
    double *freq;              /* n natural frequencies, Hz                                              */
    double *mhh, *khh, *bhh;   /* n x n M3, M1, M2                                                       */
} eom_coords;

/* The kinds of the upstream files (upstream.c): interp or modes for the modal file; for the aerodynamic file
 * dublat-gaf (option 1), dublat-aic (2, 3; or a dublat-gaf file with AJJ), flexstab (4). FL_EXIT_INPUT naming
 * path and what was expected otherwise. */
int eom_check_modal_kind(fl_ctx *ctx, const fl_matfile *modal, const char *path);
int eom_check_aero_kind(fl_ctx *ctx, const fl_matfile *aero, const char *path, int option);
/* The reduced frequencies of matrix `name` (QHH for option 1, AJJ) of the aerodynamic file f (path) at the flight
 * Mach number cond->mach (1e-6), sorted and unique; REFC, where given, must be cond->refc. *kf (owned, *nk
 * values). FL_EXIT_INPUT naming the Mach numbers the file has when there are none. */
int eom_aero_klist(fl_ctx *ctx, const fl_matfile *f, const char *path, const char *name, const eom_cond *cond,
                   double **kf, size_t *nk);
/* The rows (and, with cols, the columns) of the aerodynamic matrix m of aero_path are the coordinates of the
 * modal file (co->up_label, co->n of them): "inconsistent generalized coordinates" naming both files otherwise. */
int eom_check_coord_labels(fl_ctx *ctx, const char *aero_path, const char *modal_path, const eom_coords *co,
                           const fl_matrix *m, bool cols);

/* Take the coordinates from the interp (or modes) file: MHH, KHH (required), FREQ, MODETYPE (optional);
 * rename the EOMRB coordinates and the control-surface modes (CSMODE labels of the deck). */
int eom_coords_read(fl_ctx *ctx, const fl_matfile *f, const char *path, const fl_deck *d, const eom_setup *s,
                    eom_coords *c);
void eom_coords_free(eom_coords *c);

/* M2 from TABDMP1 (diagonal, per coordinate i with natural circular frequency w_i = 2 pi f_i and
 * generalized mass m_ii):  G: b_ii = g w_i m_ii;  CRIT: b_ii = 2 zeta w_i m_ii;  Q: zeta = 1/(2Q).
 * Coordinates with f_i = 0 (rigid, free control surfaces) get no damping. bhh (n x n) is overwritten. */
void eom_damping(const eom_tabdmp *t, size_t n, const double *freq_hz, const double *mhh, double *bhh);

/* Gravity terms of the linearized equations about straight and level 1 g flight in the inertial (mean)
 * axes of the coordinates: with W = m g, m the generalized mass of the translation,
 *   symmetric:      x-force of a pitch rotation   M1(surge, pitch) -= W   (lift tilted aft, x downstream)
 *   antisymmetric:  y-force of a roll rotation    M1(side, roll)   += W   (lift tilted to port)
 * Returns the number of terms added. */
int eom_gravity(const eom_coords *c, double g, double *khh);

/* Aerodynamic forces of a forward-speed perturbation (docs/eom.md section 4.1): the speed change of a SURGE
 * coordinate x (+x aft; the airplane flies towards -x) is du = -x'. At trim, with W the lift (= m_surge g),
 * D = qS CD the drag, and the Mach derivatives dC/dM at trim (1/a = M/V),
 *   plunge force  (2W/V + qS dCL/dM M/V) du,    pitch moment  qS c dCm/dM M/V du   (M0 = 0 at trim),
 *   surge force   (2D/V + qS dCD/dM M/V) du     (drag acts aft, +x),
 * written on the left as damping entries of the surge column: b(plunge|pitch|surge, surge) += the brackets.
 * The trim lift is normal to the relative wind (thin-wing theory with leading-edge suction): an angle of attack
 * alpha = theta - z'/V (z, theta of the PLUNGE and PITCH coordinates) turns it forward, x-force -W alpha, so
 * b(surge, plunge) -= W/V and k(surge, pitch) += W (which cancels gravity's -W: the x-force is W gamma).
 * qs_model = q S / f with f = 2 for a half model (S of the complete airplane; MHH of the half), refc the
 * chord of Cm; dcdm[3] = dCL/dM, dCm/dM (about the pitch coordinate's point), dCD/dM. b and k (n x n) are
 * added to.
 * Returns the number of entries formed (0 without a SURGE coordinate). */
int eom_speed_terms(const eom_coords *c, const eom_cond *cond, double g, double qs_model, double cd,
                    const double dcdm[3], double *b, double *k);

/* Rigid-body mass of the lumped masses MGG (6 ng x 6 ng, basic components, sparse or dense; grid positions
 * xg (3 ng) in basic) about the point x0: mr (6 x 6) = T^T MGG T with T the rigid motion of the grids. */
int eom_rigid_mass(fl_ctx *ctx, const fl_matrix *mgg, const double *xg, const double x0[3], double mr[36]);

/* ------------------------------------------------------------------------------------------------------
 * Aerodynamics (aero.c)
 * ---------------------------------------------------------------------------------------------------- */

/* Modes at the boxes in fl_aerobox order: zd (normal displacement at the doublet-line midpoint), zc (at the
 * collocation point), sc (streamwise slope at the collocation point), each N x n. */
typedef struct eom_boxmodes {
    size_t nbox, n;
    double *zd, *zc, *sc;
} eom_boxmodes;

/* From the interp file's PHIKD/PHIKC/PHIKS (rows "box B"), or PHIJ (rows "box B ZD|ZC|SC"); columns are
 * matched to the coordinates' upstream labels. */
int eom_boxmodes_read(fl_ctx *ctx, const fl_matfile *f, const char *path, const fl_aerobox_set *b,
                      const eom_coords *c, eom_boxmodes *m);
/* The work displacement of each box at the force point of the aerodynamic file: from SKJ at Mach `mach` (rows
 * "box ID T3" = area, "box ID R5" = area (x_ref - x_f)) the force point x_f; where it is not the doublet line
 * (dublat, flexstab's vortex lattice) but e.g. the centroid (flexstab's supersonic boxes), zd becomes
 * WC + SC (x_f - x_coll) (rigid chordwise box motion). Likewise zc at the collocation point of the file's D2JK
 * (R5 entry 2/REFC (x_coll - x_ref)) when it is not the 3/4-chord point (flexstab's supersonic 95 % point).
 * *nmoved: boxes whose force point moved. Neither matrix: nothing changes. */
int eom_force_points(fl_ctx *ctx, const fl_matfile *aero, const char *path, double mach, const fl_aerobox_set *b,
                     eom_boxmodes *m, size_t *nmoved);
void eom_boxmodes_free(eom_boxmodes *m);

/* Check the symmetry of every coordinate about the xz plane (y -> -y) from the boxes that have a mirror
 * image: SYM needs zd(mirror) = zd, ANTI zd(mirror) = -zd, within tol relative to the column's largest
 * value. A set with no mirrored box (half model) is checked against the aero file's SYMXZ instead. */
int eom_check_symmetry(fl_ctx *ctx, const fl_aerobox_set *b, const eom_boxmodes *m, const eom_coords *c,
                       int set, double tol);

/* Gust normalwash per unit gust angle of every box (N): n_j . e_g, e_g = +z (dir 'V') or +y ('L'). */
void eom_gust_normal(const fl_aerobox_set *b, char dir, double *ng);

/* QHJ = ZD^T diag(area) AJJ^-1 (n x N complex) from an LU of AJJ (N x N). */
int eom_qhj_from_aic(fl_ctx *ctx, const fl_lu *lu, const fl_aerobox_set *b, const eom_boxmodes *m,
                     double complex *qhj);
/* QHH (n x n) = QHJ w, w = -(SC + i (2k/REFC) ZC): normalwash of each mode (incidence convention). */
void eom_qhh_from_qhj(size_t n, size_t nbox, const double complex *qhj, const eom_boxmodes *m, double k,
                      double refc, double complex *qhh);
/* Gust column per unit gust angle (n), divided by q: G = QHJ (ng .* phase), phase_j = exp(-i omega
 * (x_j - x0)/V) with x_j the collocation point, or 1 without penetration. omega/V = 2k/REFC. */
void eom_gust_from_qhj(size_t n, const fl_aerobox_set *b, const double complex *qhj, const double *ng, double k,
                       double refc, double x0, bool penetration, double complex *g);

/* M4 = -q Re QHH, M5 = -q Im QHH / omega (omega = 2 k V / REFC) for k > 0; for k = 0 the slope im_slope
 * (n x n, d Im QHH / dk at 0, may be NULL: M5 = 0) gives M5 = -q (REFC / (2V)) im_slope. */
void eom_m4m5(size_t n, const double complex *qhh, double k, const eom_cond *c, const double *im_slope,
              double *m4, double *m5);

/* Option 3: quasi-steady matrices from the steady QHJ0 (n x N, real part used):
 *   m4qs = q QHJ0 SC, m5qs = (q/V) QHJ0 ZC  (n x n), c3qs = q QHJ0 diag(ng) (n x N).                       */
void eom_quasi_steady(size_t n, size_t nbox, const double complex *qhj0, const eom_boxmodes *m, const double *ng,
                      const eom_cond *c, double *m4qs, double *m5qs, double *c3qs);
/* Frequency-domain equivalent of the convolution form at reduced frequency k:
 *   M4 + i omega M5 = W(k) (m4qs + i omega m5qs),   QHH = -(M4 + i omega M5)/q,
 *   C3 = K(k) sum_j c3qs_j exp(-i omega tau_j),  tau_j = (x_j - x0)/V (0 without penetration),
 * W, K the frequency responses of the Wagner and Kussner functions. At k = 0 M5 is the limit
 * m5qs - (REFC/(2V)) (sum_i a_i / b_i) m4qs of Im(...)/omega. */
void eom_option3_at_k(size_t n, const fl_aerobox_set *b, const double *m4qs, const double *m5qs,
                      const double *c3qs, const eom_setup *s, const eom_cond *c, double k, double complex *qhh,
                      double *m4, double *m5, double complex *c3);

/* The first-order (lag-state) form of option 3 (docs/eom.md, "Lag states"): state
 * x = [q; q'; r_1; ...; r_L] (ns = n (2 + L)), r_i' = q' - beta_i r_i, beta_i = 2 V b_i / REFC:
 *   x' = A x + B v,   v_j(t) = (alpha_g * Psi)(t - tau_j),  j = 1..ng
 * with A (ns x ns), B (ns x ng) from M1, M2, M3 and m4qs, m5qs, c3g (n x ng gust columns). The Kussner
 * filter alpha_g -> alpha_g * Psi is given separately (eom_kussner_filter). */
int eom_lag_state(fl_ctx *ctx, const eom_coords *co, const double *m4qs, const double *m5qs, const double *c3g,
                  size_t ng, const eom_indicial *w, const eom_cond *c, double *a, double *b);
/* Kussner filter as a state-space system (L = number of terms): h_i' = -delta_i h_i + alpha_g,
 * alpha_g * Psi = a0 alpha_g - sum_i c_i (alpha_g - delta_i h_i) = D alpha_g + C h:
 * fa (L x L), fb (L), fc (L), fd (1). */
void eom_kussner_filter(const eom_indicial *k, const eom_cond *c, double *fa, double *fb, double *fc, double *fd);

#endif
