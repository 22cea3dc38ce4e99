/* interp_struct.c - structural modal data: readers and editing operations (interp_struct.h). */
#define _GNU_SOURCE
#include "interp_struct.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "fl_alloc.h"
#include "fl_f06.h"
#include "fl_punch.h"

static const char *comp_name[6] = {"T1", "T2", "T3", "R1", "R2", "R3"};

void interp_struct_free(interp_struct *s)
{
    if (!s)
        return;
    free(s->gid);
    free(s->xb);
    free(s->mode);
    free(s->kind);
    free(s->phi);
    free(s->freq);
    free(s->mhh);
    free(s->khh);
    free(s->mrow);
    free(s->mcol);
    free(s->mval);
    free(s);
}

long interp_struct_grid(const interp_struct *s, int64_t gid)
{
    for (size_t g = 0; g < s->ngrid; g++)
        if (s->gid[g] == gid)
            return (long)g;
    return -1;
}

long interp_struct_mode(const interp_struct *s, int64_t mode)
{
    for (size_t k = 0; k < s->nmode; k++)
        if (s->mode[k] == mode)
            return (long)k;
    return -1;
}

double interp_struct_mass_product(const interp_struct *s, const double *a, const double *b)
{
    double v = 0;
    for (size_t k = 0; k < s->nmass; k++)
        v += a[s->mrow[k]] * s->mval[k] * b[s->mcol[k]];
    return v;
}

/* Coordinates of basic point xb in system c (r, theta deg, z / r, theta deg, phi deg for C / S). */
static void coords_in(const fl_coord *c, const double xb[3], double x[3])
{
    double d[3] = {xb[0] - c->origin[0], xb[1] - c->origin[1], xb[2] - c->origin[2]}, l[3];
    for (int k = 0; k < 3; k++)
        l[k] = c->t[k][0] * d[0] + c->t[k][1] * d[1] + c->t[k][2] * d[2];
    if (c->type == 'C') {
        x[0] = hypot(l[0], l[1]);
        x[1] = atan2(l[1], l[0]) * 180.0 / M_PI;
        x[2] = l[2];
    } else if (c->type == 'S') {
        double r = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
        x[0] = r;
        x[1] = r > 0 ? acos(l[2] / r) * 180.0 / M_PI : 0.0;
        x[2] = atan2(l[1], l[0]) * 180.0 / M_PI;
    } else {
        memcpy(x, l, sizeof l);
    }
}

/* 3x3 matrix T (row major, T[3 i + j]) with basic = T * (components in system cd) at basic point xb. */
static void grid_transform(const fl_model *model, int64_t cd, const double xb[3], double T[9])
{
    memset(T, 0, 9 * sizeof *T);
    T[0] = T[4] = T[8] = 1.0;
    const fl_coord *c = model && cd > 0 ? fl_model_coord(model, cd) : NULL;
    if (!c)
        return;
    double x[3];
    coords_in(c, xb, x);
    for (int j = 0; j < 3; j++) {
        double e[3] = {0, 0, 0}, v[3];
        e[j] = 1.0;
        fl_coord_vector_to_basic(c, x, e, v);
        for (int i = 0; i < 3; i++)
            T[3 * i + j] = v[i];
    }
}

static void rotate6(const double T[9], double v[6])
{
    for (int h = 0; h < 2; h++) {
        double a[3] = {v[3 * h], v[3 * h + 1], v[3 * h + 2]};
        for (int i = 0; i < 3; i++)
            v[3 * h + i] = T[3 * i] * a[0] + T[3 * i + 1] * a[1] + T[3 * i + 2] * a[2];
    }
}

static interp_struct *struct_new(fl_ctx *ctx, size_t ngrid, size_t nmode)
{
    interp_struct *s = fl_calloc(ctx, 1, sizeof *s);
    if (!s)
        return NULL;
    s->ngrid = ngrid;
    s->nmode = nmode;
    size_t nphi;
    if (!fl_mul_ok(6 * ngrid, nmode, &nphi)) {
        fl_fail(ctx, FL_EXIT_NOMEM, "modal data of %zu grids x %zu modes too large", ngrid, nmode);
        free(s);
        return NULL;
    }
    s->gid = fl_calloc(ctx, ngrid + 1, sizeof *s->gid);
    s->xb = fl_calloc(ctx, 3 * ngrid + 1, sizeof *s->xb);
    s->mode = fl_calloc(ctx, nmode + 1, sizeof *s->mode);
    s->kind = fl_calloc(ctx, nmode + 1, sizeof *s->kind);
    s->phi = fl_calloc(ctx, nphi + 1, sizeof *s->phi);
    s->freq = fl_calloc(ctx, nmode + 1, sizeof *s->freq);
    if (!s->gid || !s->xb || !s->mode || !s->kind || !s->phi || !s->freq) {
        interp_struct_free(s);
        return NULL;
    }
    return s;
}

/* Column of `geom` labelled `lab` (-1 if none). */
static long geom_col(const fl_matrix *geom, const char *lab)
{
    return geom ? fl_matrix_find_col(geom, lab) : -1;
}

/* Position and displacement system of grid gid: the GEOM matrix of the modes file (rows "grid G", columns
 * "X" "Y" "Z" in basic and "CD"; unlabelled: the first three columns), else the deck's GRID. */
static int grid_position(fl_ctx *ctx, const char *src, const fl_matrix *geom, const fl_model *model, int64_t gid,
                         double xb[3], int64_t *cd)
{
    const fl_grid *g = model ? fl_model_grid(model, gid) : NULL;
    *cd = g && g->cd > 0 ? g->cd : 0;
    if (geom) {
        char lab[64];
        snprintf(lab, sizeof lab, "grid %lld", (long long)gid);
        long r = fl_matrix_find_row(geom, lab);
        long cx = geom_col(geom, "X"), cy = geom_col(geom, "Y"), cz = geom_col(geom, "Z"), cc = geom_col(geom, "CD");
        if (cx < 0 || cy < 0 || cz < 0)
            cx = 0, cy = 1, cz = 2;
        if (r >= 0 && geom->ncols >= 3) {
            xb[0] = creal(fl_matrix_get(geom, (size_t)r, (size_t)cx));
            xb[1] = creal(fl_matrix_get(geom, (size_t)r, (size_t)cy));
            xb[2] = creal(fl_matrix_get(geom, (size_t)r, (size_t)cz));
            if (cc >= 0)
                *cd = (int64_t)llround(creal(fl_matrix_get(geom, (size_t)r, (size_t)cc)));
            if (*cd > 0 && !fl_model_coord(model, *cd))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: grid %lld has displacement system %lld, which is not in the "
                               "deck: add its CORDi card", src, (long long)gid, (long long)*cd);
            return FL_EXIT_OK;
        }
    }
    if (!g)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: grid %lld has modal data but no position (no GRID card in the deck, "
                       "no row in GEOM)", src, (long long)gid);
    memcpy(xb, g->xb, 3 * sizeof *xb);
    return FL_EXIT_OK;
}

/* Split "grid G C" labels of PHIG rows. */
static bool parse_dof_label(const char *lab, int64_t *gid, int *comp)
{
    long long g;
    char c[8];
    if (!lab || sscanf(lab, "grid %lld %7s", &g, c) != 2)
        return false;
    for (int k = 0; k < 6; k++)
        if (strcasecmp(c, comp_name[k]) == 0) {
            *gid = g;
            *comp = k;
            return true;
        }
    return false;
}

static int read_square(fl_ctx *ctx, const fl_matfile *mf, const char *path, const char *name, size_t n, double **out)
{
    *out = NULL;
    fl_matrix *m = fl_matfile_find(mf, name, NULL);
    if (!m)
        return FL_EXIT_OK;
    if (m->nrows != n || m->ncols != n || m->field != FL_REAL)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s is %zu x %zu%s, expected %zu x %zu real (one per mode of PHIG)", path,
                       name, m->nrows, m->ncols, m->field == FL_REAL ? "" : " complex", n, n);
    double *a = fl_malloc(ctx, n * n + 1, sizeof *a);
    if (!a)
        return FL_EXIT_NOMEM;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            a[i + j * n] = creal(fl_matrix_get(m, i, j));
    *out = a;
    return FL_EXIT_OK;
}

int interp_struct_read_modes(fl_ctx *ctx, const char *path, const char *deck_hash, const fl_model *model,
                             fl_matfile *into, interp_struct **out)
{
    *out = NULL;
    fl_matfile *mf = NULL;
    interp_struct *s = NULL;
    int64_t *rowg = NULL, *gcd = NULL;
    int *rowc = NULL;
    int rc = fl_matfile_read_upstream(ctx, path, "modes", deck_hash, into, &mf);
    if (rc)
        return rc;
    fl_matrix *phig;
    if ((rc = fl_matfile_need(ctx, mf, path, "PHIG", NULL, &phig)))
        goto done;
    if (phig->field != FL_REAL) {
        rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: PHIG must be real", path);
        goto done;
    }
    if (!phig->row_labels) {
        rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: PHIG has no row labels (\"grid G T1\" ... \"grid G R3\" expected)", path);
        goto done;
    }
    rowg = fl_malloc(ctx, phig->nrows + 1, sizeof *rowg);
    rowc = fl_malloc(ctx, phig->nrows + 1, sizeof *rowc);
    if (!rowg || !rowc) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    /* distinct grids in order of appearance */
    size_t ng = 0, nskip = 0;
    const char *first_skip = NULL;
    int64_t *gl = fl_malloc(ctx, phig->nrows + 1, sizeof *gl);
    if (!gl) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < phig->nrows; i++) {
        if (!parse_dof_label(phig->row_labels[i], &rowg[i], &rowc[i])) {
            rowc[i] = -1;
            if (nskip++ == 0)
                first_skip = phig->row_labels[i];
            continue;
        }
        bool seen = ng > 0 && gl[ng - 1] == rowg[i];
        for (size_t k = 0; !seen && k < ng; k++)
            seen = gl[k] == rowg[i];
        if (!seen)
            gl[ng++] = rowg[i];
    }
    if (nskip)
        fl_warn(ctx, "%s: %zu rows of PHIG are not grid components (\"grid G T1\"...) and are ignored (first: '%s')",
                path, nskip, first_skip ? first_skip : "(unlabelled)");
    s = struct_new(ctx, ng, phig->ncols);
    if (!s) {
        free(gl);
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    memcpy(s->gid, gl, ng * sizeof *gl);
    free(gl);
    fl_matrix *geom = fl_matfile_find(mf, "GEOM", NULL);
    gcd = fl_calloc(ctx, ng + 1, sizeof *gcd);
    if (!gcd) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    for (size_t g = 0; g < ng; g++)
        if ((rc = grid_position(ctx, path, geom, model, s->gid[g], s->xb + 3 * g, &gcd[g])))
            goto done;
    const char *frame = fl_matrix_get_str(phig, "FRAME");
    bool basic = frame && strcasecmp(frame, "BASIC") == 0;
    for (size_t k = 0; k < s->nmode; k++) {
        long long mno = (long long)(k + 1);
        if (phig->col_labels && phig->col_labels[k])
            sscanf(phig->col_labels[k], "mode %lld", &mno);
        s->mode[k] = mno;
        /* as for a punch or .f06 file (fuzz findings F7, F9): one column per mode, else the mode look-ups
         * (MODEDEL, EOMRB, CSMODE) would find the first only */
        for (size_t q = 0; q < k; q++)
            if (s->mode[q] == mno) {
                rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: PHIG columns %zu and %zu are both mode %lld", path, q + 1, k + 1,
                             mno);
                goto done;
            }
    }
    for (size_t i = 0; i < phig->nrows; i++) {
        if (rowc[i] < 0)
            continue;
        long g = interp_struct_grid(s, rowg[i]);
        for (size_t k = 0; k < s->nmode; k++)
            s->phi[6 * (size_t)g + (size_t)rowc[i] + k * 6 * ng] = creal(fl_matrix_get(phig, i, k));
    }
    if (!basic)
        for (size_t g = 0; g < ng; g++) {
            double T[9];
            grid_transform(model, gcd[g], s->xb + 3 * g, T);
            for (size_t k = 0; k < s->nmode; k++)
                rotate6(T, s->phi + 6 * g + k * 6 * ng);
        }
    if ((rc = read_square(ctx, mf, path, "MHH", s->nmode, &s->mhh)) ||
        (rc = read_square(ctx, mf, path, "KHH", s->nmode, &s->khh)))
        goto done;
    fl_matrix *fr = fl_matfile_find(mf, "FREQ", NULL);
    long hz = fr ? fl_matrix_find_col(fr, "HZ") : -1;
    if (fr && hz >= 0 && fr->nrows == s->nmode) {
        for (size_t k = 0; k < s->nmode; k++)
            s->freq[k] = creal(fl_matrix_get(fr, k, (size_t)hz));
    } else if (fr && fr->nrows * fr->ncols == s->nmode) {
        for (size_t k = 0; k < s->nmode; k++)
            s->freq[k] = creal(fl_matrix_get(fr, fr->nrows == 1 ? 0 : k, fr->nrows == 1 ? k : 0));
    } else if (s->mhh && s->khh) {
        for (size_t k = 0; k < s->nmode; k++) {
            double m = s->mhh[k + k * s->nmode], kk = s->khh[k + k * s->nmode];
            s->freq[k] = m > 0 && kk > 0 ? sqrt(kk / m) / (2 * M_PI) : 0.0;
        }
    }
    /* lumped masses, converted to basic components */
    fl_matrix *mgg = fl_matfile_find(mf, "MGG", NULL);
    if (mgg) {
        if (!mgg->row_labels || !mgg->col_labels) {
            rc = fl_fail(ctx, FL_EXIT_INPUT, "%s: MGG needs row and column labels \"grid G C\"", path);
            goto done;
        }
        size_t capr = 0, capc = 0, capv = 0;
        for (size_t j = 0; j < mgg->ncols; j++) {
            int64_t gj;
            int cj;
            if (!parse_dof_label(mgg->col_labels[j], &gj, &cj))
                continue;
            long bj = interp_struct_grid(s, gj);
            /* visit only the stored entries of a sparse MGG (a 100k-DOF modes file has ~1 per row) */
            bool sparse = mgg->storage == FL_SPARSE;
            size_t p0 = sparse ? (size_t)mgg->colptr[j] : 0, p1 = sparse ? (size_t)mgg->colptr[j + 1] : mgg->nrows;
            for (size_t p = p0; p < p1; p++) {
                size_t i = sparse ? (size_t)mgg->rowidx[p] : p;
                int64_t gi;
                int ci;
                double v = sparse ? (mgg->re ? mgg->re[p] : creal(mgg->cx[p])) : creal(fl_matrix_get(mgg, i, j));
                if (v == 0 || !parse_dof_label(mgg->row_labels[i], &gi, &ci))
                    continue;
                long bi = interp_struct_grid(s, gi);
                if (bi < 0 || bj < 0)
                    continue; /* mass at a point without modal data (e.g. a scalar point) */
                double Ti[9], Tj[9];
                grid_transform(basic ? NULL : model, gcd[bi], s->xb + 3 * bi, Ti);
                grid_transform(basic ? NULL : model, gcd[bj], s->xb + 3 * bj, Tj);
                /* M_basic(a, b) += v * T_i[a][ci%3] * T_j[b][cj%3] over the rotated triad */
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++) {
                        double w = v * Ti[3 * a + ci % 3] * Tj[3 * b + cj % 3];
                        if (w == 0)
                            continue;
                        if ((rc = fl_grow(ctx, (void **)&s->mrow, &capr, s->nmass + 1, sizeof *s->mrow)) ||
                            (rc = fl_grow(ctx, (void **)&s->mcol, &capc, s->nmass + 1, sizeof *s->mcol)) ||
                            (rc = fl_grow(ctx, (void **)&s->mval, &capv, s->nmass + 1, sizeof *s->mval)))
                            goto done;
                        s->mrow[s->nmass] = 6 * (size_t)bi + 3 * (size_t)(ci / 3) + (size_t)a;
                        s->mcol[s->nmass] = 6 * (size_t)bj + 3 * (size_t)(cj / 3) + (size_t)b;
                        s->mval[s->nmass++] = w;
                    }
            }
        }
    }
    /* the appended modes' masses come from MGG: it must agree with MHH (e.g. the same WTMASS scaling) */
    if (s->mhh && s->nmass) {
        size_t n = s->nmode;
        for (size_t k = 0; k < n; k++) {
            double a = interp_struct_mass_product(s, s->phi + k * 6 * ng, s->phi + k * 6 * ng), b = s->mhh[k + k * n];
            if (fabs(a - b) > 1e-6 * fmax(fabs(a), fabs(b))) {
                fl_warn(ctx, "%s: MGG and MHH disagree for mode %lld (PHIG^T MGG PHIG = %.9g, MHH = %.9g): the masses "
                        "of appended modes use MGG", path, (long long)s->mode[k], a, b);
                break;
            }
        }
    }
    rc = interp_struct_check(ctx, s, path);
done:
    free(rowg);
    free(rowc);
    free(gcd);
    fl_matfile_free(mf);
    if (rc) {
        interp_struct_free(s);
        return rc;
    }
    *out = s;
    return FL_EXIT_OK;
}

/* What the .f06 and .pch readers hand over: npoint points of type 'G' (6 rows) or 'S', mode k's component c
 * of point i at phi[row[i] + c + k*ld]; mode numbers, frequencies (Hz) and the optional diagonal generalized
 * mass and stiffness (NULL when absent); `kind` is the upstream kind recorded for provenance. */
typedef struct eigvec_src {
    size_t npoint, nmode, ld;
    const char *type;
    const int64_t *id;
    const size_t *row;
    const double *phi;
    const int64_t *mode;
    const double *freq;
    const double *genmass, *genstiff;
    const char *kind;
} eigvec_src;

/* The structural data from a Nastran eigenvector listing: grid positions from the deck, shapes rotated
 * from each grid's CD system to basic, diagonal MHH/KHH when the eigenvalue table gave them. */
static int struct_from_eigvec(fl_ctx *ctx, const char *path, const fl_model *model, fl_matfile *into,
                              const eigvec_src *e, interp_struct **out)
{
    *out = NULL;
    size_t ng = 0, ns = 0;
    for (size_t p = 0; p < e->npoint; p++)
        e->type[p] == 'G' ? ng++ : ns++;
    if (ns)
        fl_warn(ctx, "%s: %zu scalar points in the eigenvectors are ignored (no position to interpolate)", path, ns);
    int rc = FL_EXIT_OK;
    interp_struct *s = struct_new(ctx, ng, e->nmode);
    if (!s)
        return FL_EXIT_NOMEM;
    for (size_t p = 0, g = 0; p < e->npoint; p++) {
        if (e->type[p] != 'G')
            continue;
        s->gid[g] = e->id[p];
        int64_t cd;
        if ((rc = grid_position(ctx, path, NULL, model, e->id[p], s->xb + 3 * g, &cd)))
            goto done;
        double T[9];
        grid_transform(model, cd, s->xb + 3 * g, T);
        for (size_t k = 0; k < e->nmode; k++) {
            double *v = s->phi + 6 * g + k * 6 * ng;
            memcpy(v, e->phi + e->row[p] + k * e->ld, 6 * sizeof *v);
            rotate6(T, v);
        }
        g++;
    }
    for (size_t k = 0; k < e->nmode; k++) {
        s->mode[k] = e->mode[k];
        s->freq[k] = e->freq[k];
    }
    if (e->genmass) {
        size_t n = e->nmode;
        s->mhh = fl_calloc(ctx, n * n + 1, sizeof *s->mhh);
        s->khh = fl_calloc(ctx, n * n + 1, sizeof *s->khh);
        if (!s->mhh || !s->khh) {
            rc = FL_EXIT_NOMEM;
            goto done;
        }
        for (size_t k = 0; k < n; k++) {
            s->mhh[k + k * n] = e->genmass[k];
            s->khh[k + k * n] = e->genstiff[k];
        }
    }
    if (into) {
        char hash[FL_HASH_HEX];
        if ((rc = fl_sha256_file(ctx, path, hash)) || (rc = fl_matfile_add_upstream(ctx, into, path, hash, e->kind)))
            goto done;
    }
    rc = interp_struct_check(ctx, s, path);
done:
    if (rc) {
        interp_struct_free(s);
        return rc;
    }
    *out = s;
    return FL_EXIT_OK;
}

int interp_struct_read_f06(fl_ctx *ctx, const char *path, const fl_model *model, fl_matfile *into,
                           interp_struct **out)
{
    *out = NULL;
    fl_f06_modes *f = NULL;
    int rc = fl_f06_read_modes(ctx, path, &f);
    if (rc)
        return rc;
    /* the .f06 reader gives 6 rows per point, scalar points included */
    size_t *row = fl_malloc(ctx, f->npoint ? f->npoint : 1, sizeof *row);
    if (!row) {
        fl_f06_free(f);
        return FL_EXIT_NOMEM;
    }
    for (size_t p = 0; p < f->npoint; p++)
        row[p] = 6 * p;
    eigvec_src e = {f->npoint, f->nmode, 6 * f->npoint, f->type, f->point, row, f->phi, f->mode, f->cycles,
                    f->genmass, f->genstiff, "nastran-f06"};
    rc = struct_from_eigvec(ctx, path, model, into, &e, out);
    free(row);
    fl_f06_free(f);
    return rc;
}

int interp_struct_read_punch(fl_ctx *ctx, const char *path, const fl_model *model, fl_matfile *into,
                             interp_struct **out)
{
    *out = NULL;
    fl_punch *p = NULL;
    int rc = fl_punch_read(ctx, path, &p);
    if (rc)
        return rc;
    /* punch rows: 6 per grid, 1 per scalar point; frequencies from the eigenvalues */
    size_t *row = fl_malloc(ctx, p->npoints ? p->npoints : 1, sizeof *row);
    double *freq = fl_malloc(ctx, p->nmodes ? p->nmodes : 1, sizeof *freq);
    if (!row || !freq) {
        rc = FL_EXIT_NOMEM;
        goto done;
    }
    for (size_t i = 0, r = 0; i < p->npoints; i++) {
        row[i] = r;
        r += p->point_type[i] == 'G' ? 6 : 1;
    }
    for (size_t k = 0; k < p->nmodes; k++)
        freq[k] = sqrt(fabs(p->eigenvalue[k])) / (2 * M_PI);
    eigvec_src e = {p->npoints, p->nmodes, p->nrows, p->point_type, p->point_id, row, p->phi, p->mode, freq,
                    p->has_gen ? p->genmass : NULL, p->has_gen ? p->genstiff : NULL, "nastran-punch"};
    rc = struct_from_eigvec(ctx, path, model, into, &e, out);
done:
    free(row);
    free(freq);
    fl_punch_free(p);
    return rc;
}

int interp_struct_check(fl_ctx *ctx, const interp_struct *s, const char *source)
{
    for (size_t k = 0; k < s->nmode; k++)
        for (size_t g = 0; g < s->ngrid; g++)
            for (int c = 0; c < 6; c++)
                if (!isfinite(s->phi[6 * g + (size_t)c + k * 6 * s->ngrid]))
                    return fl_fail(ctx, FL_EXIT_INPUT, "%s: mode %lld: component %s of grid %lld is not a finite number",
                                   source, (long long)s->mode[k], comp_name[c], (long long)s->gid[g]);
    size_t n = s->nmode;
    for (size_t i = 0; i < n * n; i++)
        if ((s->mhh && !isfinite(s->mhh[i])) || (s->khh && !isfinite(s->khh[i])))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: generalized mass or stiffness of mode %lld is not finite", source,
                           (long long)s->mode[i % n]);
    return FL_EXIT_OK;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Editing                                                                                               */

static int grow_square(fl_ctx *ctx, double **a, size_t n, size_t k)
{
    if (!*a)
        return FL_EXIT_OK;
    size_t m = n + k;
    double *b = fl_calloc(ctx, m * m + 1, sizeof *b);
    if (!b)
        return FL_EXIT_NOMEM;
    for (size_t j = 0; j < n; j++)
        memcpy(b + j * m, *a + j * n, n * sizeof *b);
    free(*a);
    *a = b;
    return FL_EXIT_OK;
}

int interp_struct_append_modes(fl_ctx *ctx, interp_struct *s, size_t k, const int64_t *ids, interp_modekind kind)
{
    for (size_t i = 0; i < k; i++)
        if (interp_struct_mode(s, ids[i]) >= 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "mode number %lld is already used by the modal data", (long long)ids[i]);
    size_t n = s->nmode, m = n + k, nphi;
    if (!fl_mul_ok(6 * s->ngrid, m, &nphi))
        return fl_fail(ctx, FL_EXIT_NOMEM, "too many modes");
    double *phi = fl_realloc(ctx, s->phi, nphi + 1, sizeof *phi);
    if (!phi)
        return FL_EXIT_NOMEM;
    s->phi = phi;
    memset(phi + 6 * s->ngrid * n, 0, 6 * s->ngrid * k * sizeof *phi);
    int64_t *mode = fl_realloc(ctx, s->mode, m + 1, sizeof *mode);
    if (!mode)
        return FL_EXIT_NOMEM;
    s->mode = mode;
    interp_modekind *kd = fl_realloc(ctx, s->kind, m + 1, sizeof *kd);
    if (!kd)
        return FL_EXIT_NOMEM;
    s->kind = kd;
    double *fr = fl_realloc(ctx, s->freq, m + 1, sizeof *fr);
    if (!fr)
        return FL_EXIT_NOMEM;
    s->freq = fr;
    int rc;
    if ((rc = grow_square(ctx, &s->mhh, n, k)) || (rc = grow_square(ctx, &s->khh, n, k)))
        return rc;
    for (size_t i = 0; i < k; i++) {
        s->mode[n + i] = ids[i];
        s->kind[n + i] = kind;
        s->freq[n + i] = 0.0;
    }
    s->nmode = m;
    return FL_EXIT_OK;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static int node_add(fl_ctx *ctx, interp_struct *s, const interp_nodeadd *a, const fl_model *model)
{
    if (interp_struct_grid(s, a->gid) >= 0)
        return fl_card_fail(ctx, a->card, 1, "GID", "grid %lld already has modal data", (long long)a->gid);
    long r = interp_struct_grid(s, a->refg);
    if (r < 0)
        return fl_card_fail(ctx, a->card, 6, "REFG", "grid %lld has no modal data", (long long)a->refg);
    double xb[3];
    fl_coord_point_to_basic(a->cp > 0 ? fl_model_coord(model, a->cp) : NULL, a->x, xb);
    size_t ng = s->ngrid, m = ng + 1, nphi;
    if (!fl_mul_ok(6 * m, s->nmode, &nphi))
        return fl_fail(ctx, FL_EXIT_NOMEM, "too many grids");
    double *phi = fl_malloc(ctx, nphi + 1, sizeof *phi);
    int64_t *gid = fl_realloc(ctx, s->gid, m + 1, sizeof *gid);
    if (!phi || !gid) {
        free(phi);
        if (gid)
            s->gid = gid;
        return FL_EXIT_NOMEM;
    }
    s->gid = gid;
    double *x = fl_realloc(ctx, s->xb, 3 * m + 1, sizeof *x);
    if (!x) {
        free(phi);
        return FL_EXIT_NOMEM;
    }
    s->xb = x;
    s->gid[ng] = a->gid;
    memcpy(s->xb + 3 * ng, xb, sizeof xb);
    double d[3] = {xb[0] - s->xb[3 * r], xb[1] - s->xb[3 * r + 1], xb[2] - s->xb[3 * r + 2]};
    for (size_t k = 0; k < s->nmode; k++) {
        memcpy(phi + k * 6 * m, s->phi + k * 6 * ng, 6 * ng * sizeof *phi);
        const double *u = s->phi + 6 * (size_t)r + k * 6 * ng;
        double *v = phi + 6 * ng + k * 6 * m, tc[3];
        cross(u + 3, d, tc); /* rigid link: u + theta x d, same rotation */
        for (int c = 0; c < 3; c++) {
            v[c] = u[c] + tc[c];
            v[3 + c] = u[3 + c];
        }
    }
    free(s->phi);
    s->phi = phi;
    s->ngrid = m;
    return FL_EXIT_OK;
}

static int node_delete(fl_ctx *ctx, interp_struct *s, const interp_idref *d)
{
    long g = interp_struct_grid(s, d->id);
    if (g < 0)
        return fl_card_fail(ctx, d->card, 1, "G", "grid %lld has no modal data to delete", (long long)d->id);
    size_t ng = s->ngrid, m = ng - 1;
    double *phi = fl_malloc(ctx, 6 * m * s->nmode + 1, sizeof *phi);
    if (!phi)
        return FL_EXIT_NOMEM;
    for (size_t k = 0; k < s->nmode; k++)
        for (size_t i = 0, o = 0; i < ng; i++)
            if (i != (size_t)g)
                memcpy(phi + 6 * o++ + k * 6 * m, s->phi + 6 * i + k * 6 * ng, 6 * sizeof *phi);
    free(s->phi);
    s->phi = phi;
    memmove(s->gid + g, s->gid + g + 1, (ng - (size_t)g - 1) * sizeof *s->gid);
    memmove(s->xb + 3 * g, s->xb + 3 * g + 3, 3 * (ng - (size_t)g - 1) * sizeof *s->xb);
    double dropped = 0;
    size_t o = 0;
    for (size_t k = 0; k < s->nmass; k++) {
        size_t gr = s->mrow[k] / 6, gc = s->mcol[k] / 6;
        if (gr == (size_t)g || gc == (size_t)g) {
            dropped += fabs(s->mval[k]);
            continue;
        }
        s->mrow[o] = s->mrow[k] - (gr > (size_t)g ? 6 : 0);
        s->mcol[o] = s->mcol[k] - (gc > (size_t)g ? 6 : 0);
        s->mval[o++] = s->mval[k];
    }
    s->nmass = o;
    if (dropped > 0)
        fl_card_warn(ctx, d->card, 1, "G", "the lumped mass of deleted grid %lld is removed from MGG", (long long)d->id);
    s->ngrid = m;
    return FL_EXIT_OK;
}

static void drop_square(double *a, size_t n, size_t k)
{
    if (!a)
        return;
    size_t m = n - 1, o = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            if (i != k && j != k)
                a[o++] = a[i + j * n];
    (void)m;
}

static int mode_delete(fl_ctx *ctx, interp_struct *s, const interp_idref *d)
{
    long k = interp_struct_mode(s, d->id);
    if (k < 0)
        return fl_card_fail(ctx, d->card, 1, "MODE", "mode %lld is not in the modal data", (long long)d->id);
    size_t n = s->nmode, rows = 6 * s->ngrid;
    memmove(s->phi + (size_t)k * rows, s->phi + ((size_t)k + 1) * rows, (n - (size_t)k - 1) * rows * sizeof *s->phi);
    memmove(s->mode + k, s->mode + k + 1, (n - (size_t)k - 1) * sizeof *s->mode);
    memmove(s->kind + k, s->kind + k + 1, (n - (size_t)k - 1) * sizeof *s->kind);
    memmove(s->freq + k, s->freq + k + 1, (n - (size_t)k - 1) * sizeof *s->freq);
    drop_square(s->mhh, n, (size_t)k);
    drop_square(s->khh, n, (size_t)k);
    s->nmode = n - 1;
    return FL_EXIT_OK;
}

static int rigid_mode(fl_ctx *ctx, interp_struct *s, const interp_rbmode *r, const fl_model *model,
                      const double ao[3], const double at[3][3])
{
    const double *o = ao;
    const double(*t)[3] = at;
    if (r->cid >= 0) {
        static const double basic_t[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        static const double zero[3] = {0, 0, 0};
        const fl_coord *c = r->cid > 0 ? fl_model_coord(model, r->cid) : NULL;
        o = c ? c->origin : zero;
        t = c ? (const double(*)[3])c->t : basic_t;
    }
    if (s->mhh && s->nmass == 0)
        return fl_card_fail(ctx, r->card, 1, "MODE",
                            "the structural data have no lumped masses (MGG), so the generalized mass of rigid-body "
                            "mode %lld cannot be formed", (long long)r->mode);
    int rc = interp_struct_append_modes(ctx, s, 1, &r->mode, MODE_RIGID);
    if (rc)
        return rc == FL_EXIT_INPUT ? fl_card_fail(ctx, r->card, 1, "MODE", "mode number %lld already used",
                                                  (long long)r->mode)
                                   : rc;
    size_t k = s->nmode - 1, ng = s->ngrid;
    double r0[3], a[3];
    for (int i = 0; i < 3; i++) {
        r0[i] = o[i] + r->x[0] * t[0][i] + r->x[1] * t[1][i] + r->x[2] * t[2][i];
        a[i] = t[r->type % 3][i];
    }
    for (size_t g = 0; g < ng; g++) {
        double *v = s->phi + 6 * g + k * 6 * ng;
        if (r->type < 3) {
            memcpy(v, a, sizeof a);
        } else {
            double d[3] = {s->xb[3 * g] - r0[0], s->xb[3 * g + 1] - r0[1], s->xb[3 * g + 2] - r0[2]};
            cross(a, d, v);
            memcpy(v + 3, a, sizeof a);
        }
    }
    if (s->mhh) {
        size_t n = s->nmode;
        const double *pk = s->phi + k * 6 * ng;
        for (size_t j = 0; j < n; j++) {
            double m = interp_struct_mass_product(s, s->phi + j * 6 * ng, pk);
            s->mhh[j + k * n] = s->mhh[k + j * n] = m;
        }
    }
    return FL_EXIT_OK;
}

int interp_struct_edit(fl_ctx *ctx, interp_struct *s, const interp_cards *cards, const fl_model *model,
                       const double aero_origin[3], const double aero_t[3][3])
{
    int rc;
    for (size_t i = 0; i < cards->nnadd; i++)
        if ((rc = node_add(ctx, s, &cards->nadd[i], model)))
            return rc;
    for (size_t i = 0; i < cards->nndel; i++)
        if ((rc = node_delete(ctx, s, &cards->ndel[i])))
            return rc;
    for (size_t i = 0; i < cards->nmdel; i++)
        if ((rc = mode_delete(ctx, s, &cards->mdel[i])))
            return rc;
    for (size_t i = 0; i < cards->nrb; i++)
        if ((rc = rigid_mode(ctx, s, &cards->rb[i], model, aero_origin, aero_t)))
            return rc;
    return FL_EXIT_OK;
}
