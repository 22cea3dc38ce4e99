/*
 * ths.h - time histories by Fourier transform (DYLOFLEX's THS, seed 001 eqs. 9-10): X(omega) = H(omega) F(omega),
 * x(t) by the inverse FFT (fl_fft), for discrete gusts and control inputs; peaks, time-correlated loads and the
 * CS 25.341(a) discrete-gust sweep. Formulation and limits: docs/ths.md; conventions: docs/conventions.md "ths".
 */
#ifndef THS_H
#define THS_H

#include "fl.h"
#include "fl_eqs.h"

#include <complex.h>
#include <stdbool.h>
#include <stddef.h>

/* ------------------------------------------------------------------------------------------------------
 * Equations (sys.c): libcommon's fl_eqs (fl_eqs.h), the reader and frequency-response solve shared with rha, so
 * that both programs see identical aerodynamics: A = M4 + i omega M5, C3 and the load matrices interpolated in k
 * by rha's not-a-knot spline, held beyond the table (Re A constant, Im A proportional to omega). C3 may have
 * several columns (control inputs after eqmod's right-hand-side swap); rhs_control false: per unit gust angle,
 * the input is the gust velocity (right-hand side C3 / V).
 * ---------------------------------------------------------------------------------------------------- */

typedef fl_eqs ths_sys;
typedef fl_kdata ths_kdata;     /* k; m4, m5 n x n (nl x n for loads); c3 n x m (nl x m); NULL = zero      */

int ths_sys_read(fl_ctx *ctx, const char *eom_path, const char *loads_path, const char *deck_hash,
                 fl_matfile *into, ths_sys **out);
/* In memory: copies everything; labels "q1", ...; m right-hand-side columns. */
ths_sys *ths_sys_new(fl_ctx *ctx, size_t n, size_t m, const double *m1, const double *m2, const double *m3,
                     double vel, double refc, bool rhs_gust, size_t nk, const ths_kdata *kd);
int ths_sys_set_loads(fl_ctx *ctx, ths_sys *s, size_t nl, const double *l1, const double *l2, const double *l3,
                      size_t nk, const ths_kdata *kd);
void ths_sys_free(ths_sys *s);
/* True when the aerodynamics do not depend on k (one tabulated k for A, C3 and the loads). */
bool ths_sys_constant(const ths_sys *s);
/* Largest tabulated k (of the motion aerodynamics). */
double ths_sys_kmax(const ths_sys *s);

/*
 * Frequency responses at circular frequency omega >= 0 (rad/s) per unit input of every right-hand-side column:
 * hq (n x m) the coordinates, hl (nl x m, may be NULL when nl = 0) the loads. Per unit gust velocity when
 * !rhs_control (right-hand side C3 / V). Fails (FL_EXIT_NUMERIC) naming omega when Z(omega) is singular. (fl_frf_at
 * gives the same packed nout x m.)
 */
int ths_frf(fl_ctx *ctx, const ths_sys *s, double omega, double complex *hq, double complex *hl);

/* The same at a complex s = sigma + i omega (h: nout x m, coordinates then loads per column), for
 * constant-coefficient equations only (ths_sys_constant): Z(s) = M1 + M4 + s (M2 + M5) + s^2 M3, the analytic
 * continuation the exponential window needs (docs/ths.md section 3.5). */
int ths_frf_s(fl_ctx *ctx, const ths_sys *s, double complex sv, double complex *h);
/* The label of a solve at s (what a failure message starts with): "equations of FILE at MACH = .., V = ..,
 * s = ..+..i rad/s: WHAT" (issue 17: a numerical failure names the matrix and the flight condition). Owned by the
 * caller; NULL (out of memory, recorded in ctx) on failure. */
char *ths_solve_label(fl_ctx *ctx, const ths_sys *s, double complex sv, const char *what);

/* The same from eom's lag-state form (s->lag, lag.c), exact at any complex s: h (nout x 1) per unit gust velocity;
 * loads' aerodynamic terms from their tables at real s = i omega, constant ones only at complex s. ths uses it
 * whenever the equations file has ASTATE (docs/ths.md section 1.1). */
int ths_frf_lag(fl_ctx *ctx, const ths_sys *s, double complex sv, double complex *h);
/* Eigenvalues of ASTATE and of the Kussner filter KUSSA (ns + nf roots). */
int ths_lag_roots(fl_ctx *ctx, const ths_sys *s, double complex *roots, size_t *nroots);
/* Upper bound of the number of roots ths_roots returns: 2n, or ns + nf with the lag-state form. */
static inline size_t ths_nroots_max(const ths_sys *s) { return s->lag ? s->lag->ns + s->lag->nf : 2 * s->n; }

/* Roots s of M3 s^2 + (M2 + M5(k)) s + M1 + M4(k) at the first tabulated k (the slowest decay and the
 * highest frequency the window and step need), or those of the lag-state form when there is one. roots:
 * ths_nroots_max(s); *nroots set. */
int ths_roots(fl_ctx *ctx, const ths_sys *s, double complex *roots, size_t *nroots);

/* ------------------------------------------------------------------------------------------------------
 * Inputs (input.c)
 * ---------------------------------------------------------------------------------------------------- */

typedef enum ths_input_type {
    THS_ONECOS = 1,             /* (A/2)(1 - cos(2 pi (t - T0)/T)), T0 <= t <= T0 + T, T = 2 H / V          */
    THS_IMPULSE = 2,            /* A delta(t - T0) (A = area)                                               */
    THS_STEP = 3,               /* A u(t - T0)                                                              */
    THS_RAMP = 4,               /* A (t - T0) u(t - T0) (A = slope)                                         */
    THS_RAMPHOLD = 5,           /* 0 to A linearly over T0..T0 + T1, then A                                 */
    THS_TABLE = 6               /* A y(t - T0), y a TABLED1 (linear), 0 before its first x, last y after    */
} ths_input_type;

typedef struct ths_input {
    ths_input_type type;
    size_t col;                 /* right-hand-side column (0-based)                                         */
    double amp;                 /* A                                                                        */
    double t0;                  /* start time                                                               */
    double t1;                  /* ONECOS: duration T = 2 H / V; RAMPHOLD: rise time                        */
    double h;                   /* ONECOS: gust gradient H (length), for reports                            */
    size_t nt;                  /* TABLE: points                                                            */
    double *tx, *ty;            /* TABLE: nt times (from T0, increasing) and values (owned)                 */
    long id;                    /* card id for messages                                                     */
} ths_input;

/* Value f(t) and analytic Fourier transform F(omega) = int f(t) exp(-i omega t) dt (omega >= 0; for STEP and
 * RAMP the distribution's regular part, e.g. A exp(-i omega T0)/(i omega); at omega = 0 only the decaying
 * inputs are defined). */
double ths_input_value(const ths_input *in, double t);
double complex ths_input_transform(const ths_input *in, double omega);
/* The same analytic transform at a complex frequency z = omega - i sigma (sigma > 0): the Laplace transform of f
 * at s = i z = sigma + i omega, finite at omega = 0 for every input (the exponential window). */
double complex ths_input_transform_c(const ths_input *in, double complex z);
/* End of the input's variation (after which it is constant or, for RAMP, linear). */
double ths_input_end(const ths_input *in);
/* Final value (0 for ONECOS, IMPULSE), and final slope (RAMP: A; else 0). */
double ths_input_final(const ths_input *in);
double ths_input_final_slope(const ths_input *in);
/* Highest circular frequency (rad/s) where the input's spectrum is still significant (ONECOS: 6 pi / T). */
double ths_input_bandwidth(const ths_input *in);
void ths_input_free(ths_input *in);
const char *ths_input_name(ths_input_type t);

/* ------------------------------------------------------------------------------------------------------
 * The Fourier-transform solution (solve.c)
 * ---------------------------------------------------------------------------------------------------- */

typedef struct ths_opts {
    double dt;                  /* time step (0 = automatic)                                                */
    double duration;            /* requested output duration (0 = automatic)                                */
    double tol;                 /* decay / wrap-around tolerance relative to the peak (1e-6)                */
    bool extend;                /* extend the window automatically when the decay check fails (true)       */
    int max_doublings;          /* extensions allowed (8)                                                   */
} ths_opts;
void ths_opts_default(ths_opts *o);

typedef struct ths_result {
    size_t nt;                  /* output samples                                                            */
    double dt;
    size_t nfft;                /* transform length (window = nfft dt)                                      */
    size_t n, nl, m;
    double *t;                  /* nt times                                                                 */
    double *q;                  /* nt x n coordinates (column major: coordinate i at q + i*nt)              */
    double *l;                  /* nt x nl loads                                                            */
    double *f;                  /* nt x m inputs (sum of the inputs per column)                            */
    double tail;                /* largest |x| in the last 10 % of the window / peak (decay check)         */
    double precursor;           /* largest |x| before the first input starts / peak (wrap-around check)    */
    int doublings;              /* window extensions made                                                   */
    int refinements;            /* automatic halvings of the time step (ripple, not wrap-around)            */
    double omega_nyq;           /* Nyquist circular frequency                                               */
    double omega_root_max;      /* highest root frequency |s|                                               */
    double decay_rate;          /* slowest decay rate -max Re s (1/s)                                        */
    double nyquist_ratio;       /* largest |X(omega_Nyquist)| / max |X| over outputs (spectral truncation)  */
    bool resolution_limited;    /* the residual did not fall with a longer window: truncation ripple    */
    double window;              /* nfft dt (s)                                                              */
    double lead;                /* zero-input lead-in before t = 0 inside the window (s)                   */
    double exp_sigma;           /* exponential window's sigma (1/s); 0 without (every root decays)          */
    const char *method;         /* --td: the integrator, TIME's METHOD attribute (static string; NULL: FFT) */
} ths_result;

/*
 * Time histories of the coordinates and loads for the sum of `ni` inputs. Window, padding and step chosen
 * automatically (docs/ths.md section 3) unless given; the response must have decayed to tol x its peak before
 * the window ends (else the window is doubled, at most max_doublings times, or fails with FL_EXIT_NUMERIC when
 * !extend). A step that does not resolve the highest root (Nyquist < 2 |s|max) or the input's bandwidth is an
 * FL_EXIT_INPUT failure.
 */
int ths_solve(fl_ctx *ctx, const ths_sys *s, size_t ni, const ths_input *in, const ths_opts *o, ths_result *r);
void ths_result_free(ths_result *r);

/* ------------------------------------------------------------------------------------------------------
 * Peaks and the CS 25.341(a) criterion (peaks.c)
 * ---------------------------------------------------------------------------------------------------- */

/* Peaks of nout signals x (nt x nout): max, its time, min, its time (4 per output), refined between samples by
 * the parabola through the extreme sample and its neighbours; imax/imin (may be NULL) the extreme samples. */
void ths_peaks(size_t nt, size_t nout, const double *t, const double *x, double *peaks, size_t *imax, size_t *imin);

/* U_ref (ft/s EAS) of CS 25.341(a)(5) at altitude h_ft: 56 at sea level, linearly to 44 at 15000 ft, linearly to
 * 20.86 at 60000 ft (held above). */
double ths_uref_fts(double h_ft);
/* F_g of CS 25.341(a)(6): fl_gust_fg (libcommon fl_atmos.h, shared with rha). */
/* U_ds = U_ref F_g (H / Href)^(1/6), Href = 350 ft (107 m in SI: see docs/ths.md). */
double ths_uds(double uref, double fg, double h, double href);

/* ------------------------------------------------------------------------------------------------------
 * Deck cards (cards.c): THSIN (inputs), TABLED1 (Nastran), THSCRIT (CS 25.341(a) criterion); docs/cards.md
 * ---------------------------------------------------------------------------------------------------- */

typedef struct ths_crit {
    int64_t sid;
    double alt;                 /* altitude (deck length unit)                                              */
    fl_units units;
    double fg;                  /* F_g used                                                                 */
    double zmo, r1, r2;         /* inputs of F_g (zmo < 0 when FG was given)                               */
    double speed_factor;        /* multiplies U_ref (1 at V_C, 0.5 at V_D)                                  */
    size_t nh;                  /* gradients in the sweep                                                   */
    double hmin, hmax;          /* sweep range (deck length unit): 30 ft and 350 ft                         */
    double href;                /* reference gradient of U_ds (350 ft in the deck's unit unless given)      */
    double uref;                /* U_ref at the altitude, EAS, deck velocity unit                           */
    double foot;                /* one foot in the deck's length unit                                       */
} ths_crit;

/* Inputs of set sid (sid <= 0: the only set present) for the equations s (column labels or numbers); vel
 * converts ONECOS H to its duration 2 H / V. */
int ths_inputs_from_deck(fl_ctx *ctx, const fl_deck *d, int64_t sid, const ths_sys *s, ths_input **in, size_t *ni,
                         int64_t *sid_used);
/* THSCRIT with this sid (or the only one); *found false without. */
int ths_crit_from_deck(fl_ctx *ctx, const fl_deck *d, int64_t sid, ths_crit *c, bool *found);
/* One foot in a unit system's length unit: fl_units_foot (fl_atmos.h). */
/* TABLED1 tid into in->tx, in->ty, in->nt (appended; x increasing; times: first x >= 0); user/ufield: the card
 * that names it, for the message when it is missing. */
int ths_read_tabled1(fl_ctx *ctx, const fl_deck *d, int64_t tid, const fl_card *user, size_t ufield, bool times,
                     ths_input *in);

#endif
