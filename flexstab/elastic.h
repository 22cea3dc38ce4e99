/*
 * elastic.h - quasi-static elastic derivatives and divergence (docs/flexstab.md, "Elastic derivatives").
 *
 * Restrained structure (no rigid-body modes), h modes with generalized stiffness K (h x h, column major) and
 * the modes at the boxes (interp's PHIKD, PHIKC, PHIKS or built by the caller): z_f (normal displacement at
 * the method's force point) and s (streamwise slope d z_n/dx, constant over a box), each n x h column major.
 * At dynamic pressure q, for rigid normalwash columns W (n x ncol):
 *     P = AJJ^-1 (-s)                  pressures of unit modal displacements (w = -slope)
 *     Qhh = z_f^T diag(area) P,  Qhx = z_f^T diag(area) AJJ^-1 W      generalized forces / q
 *     (K - q Qhh) eta = q Qhx,   DCp_elastic = AJJ^-1 W + P eta.
 * Divergence: the smallest real positive q with det(K - q Qhh) = 0 (eigenvalues lambda of K^-1 Qhh, q = 1/lambda).
 */
#ifndef FLEXSTAB_ELASTIC_H
#define FLEXSTAB_ELASTIC_H

#include "fl.h"
#include "steady.h"

typedef struct fs_modes {
    size_t n, h;
    double *wd, *wc, *s;       /* n x h each (owned): displacement at the doublet-line midpoint and at the
                                  (dublat) collocation point, streamwise slope                           */
    double *zf;                /* n x h (owned): displacement at the method's force point (fs_modes_set_mach) */
    double *khh;               /* h x h (owned)                                                          */
    double *mhh;               /* h x h (owned) generalized mass, or NULL (needed with rigid-body modes) */
    const char *path;          /* the modes file, for messages (not owned; NULL when built by the caller)    */
    double mach;               /* the Mach number of zf (fs_modes_set_mach), for messages                 */
} fs_modes;

/* Allocate n x h modes (zeroed) and h x h KHH (mhh stays NULL: set it for free-free structures). */
int fs_modes_alloc(fl_ctx *ctx, size_t n, size_t h, fs_modes *m);

/* From interp's PHIKD, PHIKC, PHIKS (rows "box ID", one column per mode), KHH and MHH (NULL when absent).
 * `path` names the file in messages. */
int fs_modes_from_interp(fl_ctx *ctx, const fl_matrix *kd, const fl_matrix *kc, const fl_matrix *ks,
                         const fl_matrix *khh, const fl_matrix *mhh, const char *path, const fl_aerobox_set *b,
                         fs_modes *m);
void fs_modes_free(fs_modes *m);

/* Set zf, the force-point displacement at Mach mach: WD for the vortex lattice (1/4-chord force), WC + SC
 * (x_ref - x_coll) at the box centroid for the supersonic boxes (rigid box motion). */
void fs_modes_set_mach(const fl_aerobox_set *b, double mach, fs_modes *m);

/* The elastic system of one Mach number, per unit dynamic pressure (sizes n boxes, h elastic modes, ncol
 * motions; with rigid-body modes, nrigid of them, reduced to the elastic modes with inertia relief):
 * p (n x h) pressures of unit modal displacements, dcp0 (n x ncol) rigid pressures, qhh (h x h) and qhx
 * (h x ncol) generalized aerodynamic forces / q, khh (h x h) a copy of KHH, qdiv the divergence dynamic
 * pressure (INFINITY when none). */
typedef struct fs_elastic_sys {
    size_t n, h, ncol, nrigid;
    double *p, *dcp0, *qhh, *qhx, *khh;
    double qdiv;
    const char *path;          /* the modes file and the Mach number, named by a failing solve's message */
    double mach;
} fs_elastic_sys;

/* Form the elastic system from the factored AJJ (lu) and the rigid normalwash w (n x ncol). Modes with zero
 * rows and columns of KHH (1e-9 of its largest entry) are rigid-body modes: free-free structure in mean axes
 * with inertia relief (needs mo->mhh), (K_EE - q (Q_EE - M_ER M_RR^-1 Q_RE)) eta_E = q (Q_Ex - M_ER M_RR^-1 Q_Rx) x.
 * Fails (FL_EXIT_NUMERIC) when the elastic KHH or M_RR is singular. */
int fs_elastic_prepare(fl_ctx *ctx, const fs_model *md, const fs_modes *mo, const fl_lu *lu, size_t ncol,
                       const double *w, fs_elastic_sys *e);
void fs_elastic_sys_free(fs_elastic_sys *e);

/* Elastic pressures dcp (n x ncol) at dynamic pressure q: (K - q Qhh) eta = q Qhx, dcp = dcp0 + p eta. */
int fs_elastic_solve(fl_ctx *ctx, const fs_elastic_sys *e, double q, double *dcp);

/* Reversal dynamic pressure of one coefficient for motion column col: the smallest real positive q where the
 * elastic coefficient c(q) = c_rigid + q c_eta^T (K - q Qhh)^-1 Qhx(:, col) vanishes; c_eta (h) is the
 * coefficient per unit modal displacement (fs_stabder of p). *qrev = INFINITY when there is none or
 * c_rigid = 0. The zeros are the eigenvalues q of the bordered pencil A - q B, A = [K 0; c_eta^T c_rigid],
 * B = [Qhh Qhx; 0 0] (its determinant is det(K - q Qhh) c(q)). */
int fs_reversal(fl_ctx *ctx, const fs_elastic_sys *e, size_t col, double c_rigid, const double *c_eta, double *qrev);

/* Elastic pressures dcp (n x ncol) at q from the factored AJJ (lu) and the rigid normalwash w (n x ncol), and
 * the divergence dynamic pressure *qdiv (INFINITY when none): fs_elastic_prepare + fs_elastic_solve. */
int fs_elastic(fl_ctx *ctx, const fs_model *md, const fs_modes *mo, const fl_lu *lu, double q, size_t ncol,
               const double *w, double *dcp, double *qdiv);

#endif
