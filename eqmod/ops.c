/*
 * ops.c - the operations of an eqmod script on the equations (kind "eom") and load equations (kind
 * "loads"): control systems from netlists, element replacement/increment, derivative overwrite, scaling,
 * dynamic-pressure change, added coordinates, backup stiffness, right-hand-side swap (docs/eqmod.md).
 */
#include "eqmod.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

int eqmod_tokens(char *line, char **tok, int maxtok);   /* netlist.c */
int eqmod_number(const char *s, double *v);             /* netlist.c */

/* Matrices of the equations with n rows and n columns, with n rows, and load matrices with n columns. */
static const char *const SQ_NAMES[] = {"KHH", "BHH", "MHH", "QHH", "M4", "M5", "M4QS", "M5QS", NULL};
static const char *const ROW_NAMES[] = {"C3", "C3QS", NULL};
static const char *const LCOL_NAMES[] = {"LM1", "LM2", "LM3", "LM4", "LM5", "LM4QS", "LM5QS", NULL};
/* The nonlinear elements' input rows over the coordinates (docs/equations-file.md section 9). */
static const char *const NLCOL_NAMES[] = {"NLU0", "NLU1", "NLU2", NULL};
/* Per-unit-q aerodynamic matrices scaled by a dynamic-pressure change (eqs, loads). */
static const char *const Q_NAMES[] = {"M4", "M5", "C3", "M4QS", "M5QS", "C3QS", "LM4", "LM5", "LC3", "LM4QS",
                                      "LM5QS", "LC3QS", NULL};

static bool in_list(const char *const *l, const char *name)
{
    for (; *l; l++)
        if (!strcmp(*l, name))
            return true;
    return false;
}

int eqmod_read_text(fl_ctx *ctx, const char *path, char **text)
{
    *text = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return fl_fail(ctx, FL_EXIT_IO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 4096, len = 0;
    char *buf = fl_malloc(ctx, cap, 1);
    int r = buf ? FL_EXIT_OK : FL_EXIT_NOMEM;
    while (!r) {
        if (len + 1 >= cap) {
            char *nb = fl_realloc(ctx, buf, cap, 2);
            if (!nb) {
                r = FL_EXIT_NOMEM;
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, fp);
        len += got;
        if (got == 0) {
            if (ferror(fp))
                r = fl_fail(ctx, FL_EXIT_IO, "%s: read error", path);
            break;
        }
    }
    fclose(fp);
    if (r) {
        free(buf);
        return r;
    }
    buf[len] = '\0';
    if (strlen(buf) != len) {
        free(buf);
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: contains a NUL byte: not a text file", path);
    }
    *text = buf;
    return FL_EXIT_OK;
}

void eqmod_job_free_inputs(eqmod_job *j)
{
    for (size_t i = 0; i < j->ninputs; i++) {
        free(j->inputs[i].name);
        free(j->inputs[i].col);
        free(j->inputs[i].lcol);
    }
    free(j->inputs);
    j->inputs = NULL;
    j->ninputs = 0;
}

size_t eqmod_n(const eqmod_job *j)
{
    const fl_matrix *k = fl_matfile_find(j->eq, "KHH", NULL);
    return k ? k->nrows : 0;
}

static const fl_matrix *khh(const eqmod_job *j)
{
    return fl_matfile_find(j->eq, "KHH", NULL);
}

/* Make f->mats[i] dense (sparse storage is accepted on input). */
static int make_dense(fl_ctx *ctx, fl_matfile *f, size_t i)
{
    if (f->mats[i]->storage == FL_DENSE)
        return FL_EXIT_OK;
    fl_matrix *d = fl_matrix_to_dense(ctx, f->mats[i]);
    if (!d)
        return FL_EXIT_NOMEM;
    fl_matrix_free(f->mats[i]);
    f->mats[i] = d;
    return FL_EXIT_OK;
}

/* The equations were changed: the lag-state form no longer matches them. */
static void equations_changed(fl_ctx *ctx, eqmod_job *j)
{
    fl_matfile *f = j->eq;
    size_t w = 0;
    bool dropped = false;
    for (size_t i = 0; i < f->nmats; i++) {
        if (!strcmp(f->mats[i]->name, "ASTATE") || !strcmp(f->mats[i]->name, "BSTATE")) {
            fl_matrix_free(f->mats[i]);
            dropped = true;
            continue;
        }
        f->mats[w++] = f->mats[i];
    }
    f->nmats = w;
    if (dropped && !j->lag_dropped)
        fl_warn(ctx, "%s: the lag-state matrices ASTATE and BSTATE are removed from the output: eqmod changes the "
                "second-order equations and does not rebuild the lag-state form (docs/eqmod.md, limits)", j->eq_path);
    j->lag_dropped = j->lag_dropped || dropped;
}

/* Grow matrix i of f by ar rows and ac columns (zeros), labels of the new rows/columns from lab (ar or ac
 * strings; NULL for unlabelled). */
static int grow(fl_ctx *ctx, fl_matfile *f, size_t i, size_t ar, size_t ac, char *const *rlab, char *const *clab)
{
    int r = make_dense(ctx, f, i);
    if (r)
        return r;
    fl_matrix *m = f->mats[i];
    size_t nr = m->nrows + ar, nc = m->ncols + ac;
    fl_matrix *g = fl_matrix_new_dense(ctx, m->name, m->field, nr, nc);
    if (!g)
        return FL_EXIT_NOMEM;
    /* both dense and column major: column c of m is the top of column c of g */
    for (size_t c = 0; c < m->ncols && m->nrows; c++) {
        if (m->field == FL_REAL)
            memcpy(g->re + c * nr, m->re + c * m->nrows, m->nrows * sizeof *g->re);
        else
            memcpy(g->cx + c * nr, m->cx + c * m->nrows, m->nrows * sizeof *g->cx);
    }
    r = fl_matrix_copy_attrs(ctx, g, m);
    for (size_t q = 0; q < nr && !r; q++) {
        const char *l = q < m->nrows ? (m->row_labels ? m->row_labels[q] : NULL) : (rlab ? rlab[q - m->nrows] : NULL);
        if (l)
            r = fl_matrix_set_row_label(ctx, g, q, "%s", l);
    }
    for (size_t c = 0; c < nc && !r; c++) {
        const char *l = c < m->ncols ? (m->col_labels ? m->col_labels[c] : NULL) : (clab ? clab[c - m->ncols] : NULL);
        if (l)
            r = fl_matrix_set_col_label(ctx, g, c, "%s", l);
    }
    if (r) {
        fl_matrix_free(g);
        return r;
    }
    fl_matrix_free(m);
    f->mats[i] = g;
    return FL_EXIT_OK;
}

/* Append na coordinates (labels lab) to the equations and to the columns of the load equations. A missing
 * BHH is created (zero) so that first-order rows can be written. */
static int add_coordinates(fl_ctx *ctx, eqmod_job *j, size_t na, char *const *lab, double type_code)
{
    const fl_matrix *k = khh(j);
    size_t n = k->nrows;
    for (size_t a = 0; a < na; a++) {
        if (fl_matrix_find_row(k, lab[a]) >= 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "the coordinate label '%s' exists already", lab[a]);
        for (size_t b = 0; b < a; b++)
            if (!strcmp(lab[a], lab[b]))
                return fl_fail(ctx, FL_EXIT_INPUT, "the coordinate label '%s' is given twice", lab[a]);
    }
    if (!fl_matfile_find(j->eq, "BHH", NULL)) {
        fl_matrix *b = fl_matrix_copy(ctx, k, "BHH");
        if (!b)
            return FL_EXIT_NOMEM;
        for (size_t c = 0; c < n; c++)
            for (size_t q = 0; q < n; q++)
                fl_matrix_set(b, q, c, 0);
        int r = fl_matfile_add(ctx, j->eq, b);
        if (r)
            return r;
    }
    int r = FL_EXIT_OK;
    for (size_t i = 0; i < j->eq->nmats && !r; i++) {
        const char *nm = j->eq->mats[i]->name;
        if (in_list(SQ_NAMES, nm))
            r = grow(ctx, j->eq, i, na, na, lab, lab);
        else if (in_list(ROW_NAMES, nm))
            r = grow(ctx, j->eq, i, na, 0, lab, NULL);
        else if (in_list(NLCOL_NAMES, nm))
            r = grow(ctx, j->eq, i, 0, na, NULL, lab);
        else if (!strcmp(nm, "COORDS") && j->eq->mats[i]->nrows == n && j->eq->mats[i]->ncols >= 1) {
            /* eom's coordinate table: type code in column 1 (docs/eom.md), eqmod's codes appended */
            if (!(r = grow(ctx, j->eq, i, na, 0, lab, NULL))) {
                fl_matrix *m = j->eq->mats[i];
                for (size_t a = 0; a < na; a++)
                    fl_matrix_set(m, n + a, 0, type_code);
                const char *codes = fl_matrix_get_str(m, "CODES");
                if (codes && !strstr(codes, "eqmod")) {
                    char *nc = fl_asprintf(ctx, "%s, 4 control state (eqmod), 5 added coordinate (eqmod)", codes);
                    r = nc ? fl_matrix_set_str(ctx, m, "CODES", nc) : FL_EXIT_NOMEM;
                    free(nc);
                }
                codes = fl_matrix_get_str(m, "CODES");
                if (!r && codes && type_code == 6.0 && !strstr(codes, "6 nonlinear")) {
                    char *nc = fl_asprintf(ctx, "%s, 6 nonlinear-element output (eqmod)", codes);
                    r = nc ? fl_matrix_set_str(ctx, m, "CODES", nc) : FL_EXIT_NOMEM;
                    free(nc);
                }
            }
        }
    }
    for (size_t i = 0; j->ld && i < j->ld->nmats && !r; i++)
        if (in_list(LCOL_NAMES, j->ld->mats[i]->name))
            r = grow(ctx, j->ld, i, 0, na, NULL, lab);
    for (size_t i = 0; i < j->ninputs && !r; i++) {
        double *c = fl_realloc(ctx, j->inputs[i].col, n + na, sizeof *c);
        if (!c)
            return FL_EXIT_NOMEM;
        memset(c + n, 0, na * sizeof *c);
        j->inputs[i].col = c;
        j->inputs[i].n = n + na;
    }
    return r;   /* the caller calls equations_changed (with messages on) */
}

/* add_coordinates with its message prefixed by the script line and the operation (printed once). */
static int add_coordinates_at(fl_ctx *ctx, eqmod_job *j, const char *where, const char *what, size_t na,
                              char *const *lab, double type_code)
{
    FILE *log = ctx->log;
    ctx->log = NULL;
    int r = add_coordinates(ctx, j, na, lab, type_code);
    ctx->log = log;
    if (r) {
        char *msg = fl_strdup(ctx, ctx->errmsg);
        r = fl_fail(ctx, r, "%s: %s: %s", where, what, msg ? msg : "");
        free(msg);
    }
    return r;
}

/* Add v to element (i, jcol) of every matrix called name in f. */
static int add_all(fl_ctx *ctx, fl_matfile *f, const char *name, size_t i, size_t jc, double v)
{
    for (size_t m = 0; m < f->nmats; m++)
        if (!strcmp(f->mats[m]->name, name)) {
            int r = make_dense(ctx, f, m);
            if (r)
                return r;
            fl_matrix_set(f->mats[m], i, jc, fl_matrix_get(f->mats[m], i, jc) + v);
        }
    return FL_EXIT_OK;
}

/* Zero row i of every matrix called name in f. */
static int zero_row(fl_ctx *ctx, fl_matfile *f, const char *name, size_t i)
{
    for (size_t m = 0; m < f->nmats; m++)
        if (!strcmp(f->mats[m]->name, name)) {
            int r = make_dense(ctx, f, m);
            if (r)
                return r;
            for (size_t c = 0; c < f->mats[m]->ncols; c++)
                fl_matrix_set(f->mats[m], i, c, 0);
        }
    return FL_EXIT_OK;
}

/* Rows of the load equations for a control system (docs/eqmod.md §2): nr rows labelled lab, with
 * LM1/LM2/LM3 values v[0..2] (nr x ncols each, column major), zero in every other per-row matrix (LOAD1G, the
 * 1 g loads an analyst added: zero, the control signals' increments are what rha reports); LOADDEF
 * module 5 (control signal), units not known (exponents 0). Inputs' LC3 columns get zero rows. */
static int add_load_rows(fl_ctx *ctx, eqmod_job *j, size_t nr, char *const *lab, const double *const v[3])
{
    static const char *const ROWS[] = {"LM1", "LM2", "LM3", "LM4", "LM5", "LM4QS", "LM5QS", "LC3", "LC3QS",
                                       "LOADDEF", "LOAD1G", NULL};
    int r = FL_EXIT_OK;
    const fl_matrix *l1 = fl_matfile_find(j->ld, "LM1", NULL);
    if (!l1)
        return FL_EXIT_OK;
    size_t nl = l1->nrows, nc = l1->ncols;
    for (size_t i = 0; i < j->ld->nmats && !r; i++) {
        const char *nm = j->ld->mats[i]->name;
        if (!in_list(ROWS, nm) || j->ld->mats[i]->nrows != nl)
            continue;
        int d = !strcmp(nm, "LM1") ? 0 : !strcmp(nm, "LM2") ? 1 : !strcmp(nm, "LM3") ? 2 : -1;
        bool def = !strcmp(nm, "LOADDEF");
        if ((r = grow(ctx, j->ld, i, nr, 0, lab, NULL)))   /* frees the old matrix and its name */
            break;
        fl_matrix *m = j->ld->mats[i];
        if (d >= 0 && m->ncols == nc)
            for (size_t a = 0; a < nr; a++)
                for (size_t c = 0; c < nc; c++)
                    fl_matrix_set(m, nl + a, c, v[d][a + c * nr]);
        if (def && m->ncols >= 1) {
            for (size_t a = 0; a < nr; a++)
                fl_matrix_set(m, nl + a, 0, 5.0);
            const char *mods = fl_matrix_get_str(m, "MODULES");
            if (mods && !strstr(mods, "eqmod")) {
                char *nmods = fl_asprintf(ctx, "%s, 5 control signal (eqmod)", mods);
                r = nmods ? fl_matrix_set_str(ctx, m, "MODULES", nmods) : FL_EXIT_NOMEM;
                free(nmods);
            }
        }
    }
    for (size_t i = 0; i < j->ninputs && !r; i++) {
        double *c = fl_realloc(ctx, j->inputs[i].lcol, nl + nr, sizeof *c);
        if (!c)
            return FL_EXIT_NOMEM;
        if (!j->inputs[i].lcol)
            memset(c, 0, nl * sizeof *c);
        memset(c + nl, 0, nr * sizeof *c);
        j->inputs[i].lcol = c;
        j->inputs[i].nl = nl + nr;
    }
    return r;
}

/* ---------------------------------------------------------------------------------------------------- */
/* CONTROL: a netlist                                                                                    */

static char *relative_path(fl_ctx *ctx, const char *script, const char *name)
{
    if (name[0] == '/' || !strchr(script, '/'))
        return fl_strdup(ctx, name);
    size_t dl = (size_t)(strrchr(script, '/') - script);
    return fl_asprintf(ctx, "%.*s/%s", (int)dl, script, name);
}

/* A new real matrix of the equations file with KHH's attributes, added to it. */
static fl_matrix *nl_matrix(fl_ctx *ctx, eqmod_job *j, const char *name, size_t nr, size_t nc)
{
    fl_matrix *m = fl_matrix_new_dense(ctx, name, FL_REAL, nr, nc);
    if (!m)
        return NULL;
    if (fl_matrix_copy_attrs(ctx, m, khh(j)) || fl_matfile_add(ctx, j->eq, m)) {
        fl_matrix_free(m);
        return NULL;
    }
    return m;
}

/* The nonlinear elements of a netlist (docs/netlist.md "Nonlinear elements", docs/equations-file.md section 9):
 * each output z is the coordinate 'nl NAME' (column n + nx + z) whose row is the small-signal form
 * z - sum_k g_k u_k = 0 (rate limiter, hysteresis: TF z' + z - u = 0); the inputs u (NLU0, NLU1, NLU2 over the
 * coordinates, NLUW over the external inputs) and the elements (NLELEM, NLTAB) are recorded for ths --td, which
 * closes the loop through the true nonlinear functions. S: the sensor rows S0, S1, S2 (ny x n each). */
static int nl_rows(fl_ctx *ctx, eqmod_job *j, const char *netname, const eqmod_ss *s, size_t n, const double *const S[3])
{
    static const char *const MAT[3] = {"KHH", "BHH", "MHH"};
    size_t nx = s->nx, ny = s->ny, nz = s->nz, nu = s->nu, nw = s->nw, nn = n + nx + nz;
    int r = FL_EXIT_OK;
    fl_matrix *u[3];
    static const char *const UN[3] = {"NLU0", "NLU1", "NLU2"};
    for (int d = 0; d < 3; d++)
        if (!(u[d] = nl_matrix(ctx, j, UN[d], nu, nn)) || fl_matrix_copy_col_labels(ctx, u[d], khh(j)))
            return ctx->status ? ctx->status : FL_EXIT_NOMEM;
    fl_matrix *uw = nw ? nl_matrix(ctx, j, "NLUW", nu, nw) : NULL;
    fl_matrix *el = nl_matrix(ctx, j, "NLELEM", nz, 8);
    if ((nw && !uw) || !el)
        return ctx->status ? ctx->status : FL_EXIT_NOMEM;
    static const char *const EC[8] = {"TYPE", "LO", "HI", "TF", "G1", "G2", "NIN", "U0"};
    for (int c = 0; c < 8 && !r; c++)
        r = fl_matrix_set_col_label(ctx, el, (size_t)c, "%s", EC[c]);
    for (size_t w = 0; w < nw && !r; w++)
        r = fl_matrix_set_col_label(ctx, uw, w, "%s", s->wlabel[w]);
    if (!r)
        r = fl_matrix_set_str(ctx, el, "NETLIST", netname);
    for (size_t z = 0; z < nz && !r; z++) {
        const eqmod_nl *e = &s->nl[z];
        size_t row = n + nx + z;
        double par[8] = {(double)e->type, e->lo, e->hi, e->tf, e->g[0], e->g[1], (double)e->nin, (double)e->u0};
        for (int c = 0; c < 8; c++)
            fl_matrix_set(el, z, (size_t)c, par[c]);
        if ((r = fl_matrix_set_row_label(ctx, el, z, "nl %s", e->name)))
            break;
        r = add_all(ctx, j->eq, "KHH", row, row, 1.0);
        if (!r && (e->type == EQMOD_NL_RATE || e->type == EQMOD_NL_HYST))
            r = add_all(ctx, j->eq, "BHH", row, row, e->tf);
        for (size_t k = 0; k < e->nin && !r; k++) {
            size_t ui = e->u0 + k;
            double g = e->g[k];
            for (int d = 0; d < 3 && !r; d++)
                r = e->nin > 1 ? fl_matrix_set_row_label(ctx, u[d], ui, "nl %s %zu", e->name, k + 1)
                               : fl_matrix_set_row_label(ctx, u[d], ui, "nl %s", e->name);
            if (!r && uw)
                r = e->nin > 1 ? fl_matrix_set_row_label(ctx, uw, ui, "nl %s %zu", e->name, k + 1)
                               : fl_matrix_set_row_label(ctx, uw, ui, "nl %s", e->name);
            for (size_t c = 0; c < nx && !r; c++) {
                double v = s->ux[ui + c * nu];
                fl_matrix_set(u[0], ui, n + c, v);
                if (v != 0 && g != 0)
                    r = add_all(ctx, j->eq, "KHH", row, n + c, -g * v);
            }
            for (size_t c = 0; c < nz && !r; c++) {
                double v = s->uz[ui + c * nu];
                fl_matrix_set(u[0], ui, n + nx + c, v);
                if (v != 0 && g != 0)
                    r = add_all(ctx, j->eq, "KHH", row, n + nx + c, -g * v);
            }
            for (int d = 0; d < 3 && !r; d++)
                for (size_t q = 0; q < n && !r; q++) {
                    double v = 0;
                    for (size_t y = 0; y < ny; y++)
                        v += s->uy[ui + y * nu] * S[d][y + q * ny];
                    fl_matrix_set(u[d], ui, q, v);
                    if (v != 0 && g != 0)
                        r = add_all(ctx, j->eq, MAT[d], row, q, -g * v);
                }
            for (size_t w = 0; w < nw && !r; w++)
                fl_matrix_set(uw, ui, w, s->uw[ui + w * nu]);
        }
        if (!r && e->type == EQMOD_NL_TABLE) {
            fl_matrix *tb = nl_matrix(ctx, j, "NLTAB", e->ntab, 2);
            if (!tb)
                return ctx->status ? ctx->status : FL_EXIT_NOMEM;
            for (size_t p = 0; p < e->ntab; p++) {
                fl_matrix_set(tb, p, 0, e->tx[p]);
                fl_matrix_set(tb, p, 1, e->ty[p]);
            }
            if (!(r = fl_matrix_set_col_label(ctx, tb, 0, "X")) && !(r = fl_matrix_set_col_label(ctx, tb, 1, "Y"))) {
                char *lb = fl_asprintf(ctx, "nl %s", e->name);
                r = lb ? fl_matrix_set_str(ctx, tb, "ELEMENT", lb) : FL_EXIT_NOMEM;
                free(lb);
            }
        }
    }
    return r;
}

static int op_control(fl_ctx *ctx, eqmod_job *j, const char *where, const char *netname)
{
    char *path = relative_path(ctx, j->script_path, netname), *text = NULL;
    eqmod_ss s = {0};
    double *sens = NULL;      /* 3 x (ny x n): S0, S1, S2 */
    FILE *log0 = ctx->log;
    ctx->log = NULL;
    int r = path ? eqmod_read_text(ctx, path, &text) : FL_EXIT_NOMEM;
    ctx->log = log0;
    if (r) {
        char *msg = fl_strdup(ctx, ctx->errmsg);
        fl_fail(ctx, r, "%s: CONTROL %s: cannot read the netlist: %s", where, netname, msg ? msg : "");
        free(msg);
        goto out;
    }
    FILE *log = ctx->log;
    ctx->log = NULL;            /* the message is printed once, with the script's line in front */
    r = eqmod_netlist_parse(ctx, path, text, &s);
    ctx->log = log;
    if (r) {
        char *msg = fl_strdup(ctx, ctx->errmsg);
        r = fl_fail(ctx, r, "%s: CONTROL %s: %s", where, netname, msg ? msg : "netlist error");
        free(msg);
        goto out;
    }
    char hash[FL_HASH_HEX];
    fl_sha256_hex(text, strlen(text), hash);
    if ((r = fl_matfile_add_upstream(ctx, j->prov_eq, path, hash, "eqmod-netlist")) ||
        (j->prov_ld && (r = fl_matfile_add_upstream(ctx, j->prov_ld, path, hash, "eqmod-netlist"))))
        goto out;
    if (s.nz && fl_matfile_find(j->eq, "NLELEM", NULL)) {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: the equations have nonlinear elements of an earlier CONTROL "
                    "already (one netlist with nonlinear elements per set of equations)", where, netname);
        goto out;
    }
    const fl_matrix *k = khh(j);
    size_t n = k->nrows, nx = s.nx, ny = s.ny, nz = s.nz, nn = n + nx + nz;
    /* sensors: rows of the load equations */
    if (ny && !j->ld) {
        r = fl_fail(ctx, FL_EXIT_USAGE, "%s: CONTROL %s: %s:%d: the netlist has sensors but no load equations were "
                    "given (eqmod SCRIPT EOM LOADS)", where, netname, path, s.yline[0]);
        goto out;
    }
    sens = fl_calloc(ctx, 3 * ny * n + 1, sizeof *sens);
    if (!sens) {
        r = FL_EXIT_NOMEM;
        goto out;
    }
    for (size_t y = 0; y < ny; y++) {
        static const char *const lm[3] = {"LM1", "LM2", "LM3"};
        for (int d = 0; d < 3; d++) {
            const fl_matrix *m = fl_matfile_find(j->ld, lm[d], NULL);
            if (!m) {
                r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: %s has no %s", where, netname, j->ld_path, lm[d]);
                goto out;
            }
            if (m->ncols != n) {
                r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: %s %s has %zu columns, the equations %zu coordinates",
                            where, netname, j->ld_path, lm[d], m->ncols, n);
                goto out;
            }
            long row = fl_matrix_find_row(m, s.ylabel[y]);
            if (row < 0) {
                r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: %s:%d: sensor row '%s' is not in the load equations %s "
                            "(AVD rows are named like 'NAME A3')", where, netname, path, s.yline[y], s.ylabel[y],
                            j->ld_path);
                goto out;
            }
            for (size_t q = 0; q < n; q++)
                sens[(size_t)d * ny * n + y + q * ny] = creal(fl_matrix_get(m, (size_t)row, q));
        }
        /* a sensor of the AVD kind has no aerodynamic terms */
        for (size_t im = 0; im < j->ld->nmats; im++) {
            const fl_matrix *m = j->ld->mats[im];
            if (strcmp(m->name, "LM4") && strcmp(m->name, "LM5") && strcmp(m->name, "LC3"))
                continue;
            long row = fl_matrix_find_row(m, s.ylabel[y]);
            for (size_t c = 0; row >= 0 && c < m->ncols; c++)
                if (fl_matrix_get(m, (size_t)row, c) != 0) {
                    r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: %s:%d: sensor row '%s' has aerodynamic terms (%s): a "
                                "sensor is an AVD row (displacement, velocity, acceleration)", where, netname, path,
                                s.yline[y], s.ylabel[y], m->name);
                    goto out;
                }
        }
    }
    /* surfaces */
    size_t *surf = fl_calloc(ctx, s.nd, sizeof *surf);
    if (!surf) {
        r = FL_EXIT_NOMEM;
        goto out;
    }
    for (size_t d = 0; d < s.nd; d++) {
        long row = fl_matrix_find_row(k, s.dsurf[d]);
        if (row < 0) {
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: %s:%d: surface '%s' is not a generalized coordinate of %s",
                        where, netname, path, s.dline[d], s.dsurf[d], j->eq_path);
            free(surf);
            goto out;
        }
        surf[d] = (size_t)row;
    }
    char **lab = fl_calloc(ctx, nx + nz + 1, sizeof *lab);
    if (!lab) {
        free(surf);
        r = FL_EXIT_NOMEM;
        goto out;
    }
    for (size_t i = 0; i < nx && !r; i++)
        if (!(lab[i] = fl_asprintf(ctx, "ctrl %s", s.xlabel[i])))
            r = FL_EXIT_NOMEM;
    for (size_t i = 0; i < nz && !r; i++)
        if (!(lab[nx + i] = fl_asprintf(ctx, "nl %s", s.nl[i].name)))
            r = FL_EXIT_NOMEM;
    if (!r) {
        FILE *log = ctx->log;
        ctx->log = NULL;
        r = add_coordinates(ctx, j, nx, lab, 4.0);
        if (!r && nz)
            r = add_coordinates(ctx, j, nz, lab + nx, 6.0);
        ctx->log = log;
        if (r) {
            char *msg = fl_strdup(ctx, ctx->errmsg);
            fl_fail(ctx, r, "%s: CONTROL %s: %s", where, netname, msg ? msg : "");
            free(msg);
        } else {
            equations_changed(ctx, j);
        }
    }
    for (size_t i = 0; i < nx + nz; i++)
        free(lab[i]);
    free(lab);
    if (r) {
        free(surf);
        goto out;
    }
    const double *S[3] = {sens, sens + ny * n, sens + 2 * ny * n};
    static const char *const MAT[3] = {"KHH", "BHH", "MHH"};
    /* state rows: x' - A x - By (S0 q + S1 q' + S2 q'') = 0 */
    for (size_t i = 0; i < nx && !r; i++) {
        size_t row = n + i;
        r = add_all(ctx, j->eq, "BHH", row, row, 1.0);
        for (size_t c = 0; c < nx && !r; c++)
            if (s.a[i + c * nx] != 0)
                r = add_all(ctx, j->eq, "KHH", row, n + c, -s.a[i + c * nx]);
        for (int d = 0; d < 3 && !r; d++)
            for (size_t q = 0; q < n && !r; q++) {
                double v = 0;
                for (size_t y = 0; y < ny; y++)
                    v += s.by[i + y * nx] * S[d][y + q * ny];
                if (v != 0)
                    r = add_all(ctx, j->eq, MAT[d], row, q, -v);
            }
        for (size_t z = 0; z < nz && !r; z++)
            if (s.bz[i + z * nx] != 0)
                r = add_all(ctx, j->eq, "KHH", row, n + nx + z, -s.bz[i + z * nx]);
    }
    /* drives: replace: u - delta = 0 written as delta - u = 0; stiffness K: + K delta - K u */
    for (size_t d = 0; d < s.nd && !r; d++) {
        size_t row = surf[d];
        double g = 1.0;
        if (s.dmode[d] == EQMOD_DRIVE_REPLACE) {
            for (size_t m = 0; SQ_NAMES[m] && !r; m++)
                r = zero_row(ctx, j->eq, SQ_NAMES[m], row);
            for (size_t m = 0; ROW_NAMES[m] && !r; m++)
                r = zero_row(ctx, j->eq, ROW_NAMES[m], row);
            for (size_t i = 0; i < j->ninputs && !r; i++)
                j->inputs[i].col[row] = 0;
            if (!r)
                r = add_all(ctx, j->eq, "KHH", row, row, 1.0);
        } else {
            g = s.dstiff[d];
            r = add_all(ctx, j->eq, "KHH", row, row, g);
        }
        for (size_t c = 0; c < nx && !r; c++)
            if (s.cu[d + c * s.nd] != 0)
                r = add_all(ctx, j->eq, "KHH", row, n + c, -g * s.cu[d + c * s.nd]);
        for (size_t z = 0; z < nz && !r; z++)
            if (s.dz[d + z * s.nd] != 0)
                r = add_all(ctx, j->eq, "KHH", row, n + nx + z, -g * s.dz[d + z * s.nd]);
        for (int dd = 0; dd < 3 && !r; dd++)
            for (size_t q = 0; q < n && !r; q++) {
                double v = 0;
                for (size_t y = 0; y < ny; y++)
                    v += s.du[d + y * s.nd] * S[dd][y + q * ny];
                if (v != 0)
                    r = add_all(ctx, j->eq, MAT[dd], row, q, -g * v);
            }
    }
    if (!r && nz)
        r = nl_rows(ctx, j, netname, &s, n, S);
    /* external inputs: their columns of the right-hand side */
    for (size_t w = 0; w < s.nw && !r; w++) {
        for (size_t i = 0; i < j->ninputs; i++)
            if (!strcmp(j->inputs[i].name, s.wlabel[w])) {
                r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: input '%s' exists already (an earlier CONTROL)", where,
                            netname, s.wlabel[w]);
                break;
            }
        if (r)
            break;
        eqmod_input *ni = fl_realloc(ctx, j->inputs, j->ninputs + 1, sizeof *ni);
        if (!ni) {
            r = FL_EXIT_NOMEM;
            break;
        }
        j->inputs = ni;
        eqmod_input *in = &ni[j->ninputs];
        in->name = fl_strdup(ctx, s.wlabel[w]);
        in->col = fl_calloc(ctx, nn, sizeof *in->col);
        in->n = nn;
        in->lcol = NULL;
        in->nl = 0;
        j->ninputs++;
        if (!in->name || !in->col) {
            r = FL_EXIT_NOMEM;
            break;
        }
        for (size_t i = 0; i < nx; i++)
            in->col[n + i] = s.bw[i + w * nx];
        for (size_t d = 0; d < s.nd; d++)
            in->col[surf[d]] += (s.dmode[d] == EQMOD_DRIVE_REPLACE ? 1.0 : s.dstiff[d]) * s.dw[d + w * s.nd];
        for (size_t z = 0; z < nz; z++)
            for (size_t kk = 0; kk < s.nl[z].nin; kk++)
                in->col[n + nx + z] += s.nl[z].g[kk] * s.uw[s.nl[z].u0 + kk + w * s.nu];
    }
    /* load equations: one row per state ("ctrl NAME") and per command ("cmd SURFACE") */
    if (!r && j->ld) {
        size_t nr = nx + nz + s.nd;
        char **rl = fl_calloc(ctx, nr + 1, sizeof *rl);
        double *v = fl_calloc(ctx, 3 * nr * nn + 1, sizeof *v);
        if (!rl || !v)
            r = FL_EXIT_NOMEM;
        for (size_t i = 0; i < nx && !r; i++) {
            if (!(rl[i] = fl_asprintf(ctx, "ctrl %s", s.xlabel[i])))
                r = FL_EXIT_NOMEM;
            else
                v[i + (n + i) * nr] = 1.0;
        }
        for (size_t z = 0; z < nz && !r; z++) {
            if (!(rl[nx + z] = fl_asprintf(ctx, "nl %s", s.nl[z].name)))
                r = FL_EXIT_NOMEM;
            else
                v[nx + z + (n + nx + z) * nr] = 1.0;
        }
        for (size_t d = 0; d < s.nd && !r; d++) {
            size_t a = nx + nz + d;
            if (!(rl[a] = fl_asprintf(ctx, "cmd %s", s.dsurf[d]))) {
                r = FL_EXIT_NOMEM;
                break;
            }
            for (size_t c = 0; c < nx; c++)
                v[a + (n + c) * nr] = s.cu[d + c * s.nd];
            for (size_t z = 0; z < nz; z++)
                v[a + (n + nx + z) * nr] = s.dz[d + z * s.nd];
            for (int dd = 0; dd < 3; dd++)
                for (size_t q = 0; q < n; q++) {
                    double x = 0;
                    for (size_t y = 0; y < ny; y++)
                        x += s.du[d + y * s.nd] * S[dd][y + q * ny];
                    v[(size_t)dd * nr * nn + a + q * nr] += x;
                }
        }
        const double *vv[3] = {v, v + nr * nn, v + 2 * nr * nn};
        const fl_matrix *l1 = fl_matfile_find(j->ld, "LM1", NULL);
        size_t nl0 = l1 ? l1->nrows : 0;
        bool have_lm1 = l1 != NULL;
        for (size_t i = 0; i < nr && !r; i++)
            if (l1 && fl_matrix_find_row(l1, rl[i]) >= 0)
                r = fl_fail(ctx, FL_EXIT_INPUT, "%s: CONTROL %s: the load equations have a row '%s' already", where,
                            netname, rl[i]);
        if (!r)
            r = add_load_rows(ctx, j, nr, rl, vv);
        /* the commands' part of the external inputs (RHS INPUT then sets LC3 of these rows) */
        for (size_t w = 0; w < s.nw && !r && have_lm1; w++) {
            eqmod_input *in = &j->inputs[j->ninputs - s.nw + w];
            for (size_t d = 0; d < s.nd; d++)
                in->lcol[nl0 + nx + nz + d] = s.dw[d + w * s.nd];
        }
        for (size_t i = 0; rl && i < nr; i++)
            free(rl[i]);
        free(rl);
        free(v);
    }
    free(surf);
    if (!r)
        fl_info(ctx, "%s: CONTROL %s: %zu states, %zu sensors, %zu inputs, %zu drives; %zu coordinates now", where,
                netname, nx, ny, s.nw, s.nd, nn);
out:
    free(sens);
    free(text);
    free(path);
    eqmod_ss_free(&s);
    return r;
}

/* ---------------------------------------------------------------------------------------------------- */
/* Element operations                                                                                    */

/* Index from a 1-based number or a label (rows: row labels; columns: column labels). */
static int index_of(fl_ctx *ctx, const char *where, const fl_matrix *m, const char *tok, bool row, size_t *out)
{
    size_t lim = row ? m->nrows : m->ncols;
    char *end;
    errno = 0;
    long long v = strtoll(tok, &end, 10);
    if (end != tok && !*end) {
        if (v < 1 || (unsigned long long)v > lim || errno)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s index %s out of range: %s is %zu x %zu", where,
                           row ? "row" : "column", tok, m->name, m->nrows, m->ncols);
        *out = (size_t)(v - 1);
        return FL_EXIT_OK;
    }
    long i = row ? fl_matrix_find_row(m, tok) : fl_matrix_find_col(m, tok);
    if (i < 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s has no %s labelled '%s'", where, m->name, row ? "row" : "column", tok);
    *out = (size_t)i;
    return FL_EXIT_OK;
}

/* A real value "X" or a complex value "X,Y" (X + iY). */
static int parse_value(fl_ctx *ctx, const char *where, const char *tok, bool cplx, double complex *v)
{
    char buf[128];
    if (strlen(tok) >= sizeof buf)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: value '%.40s...' too long", where, tok);
    strcpy(buf, tok);
    char *comma = strchr(buf, ',');
    double re, im = 0;
    if (comma)
        *comma = '\0';
    if (eqmod_number(buf, &re) || (comma && eqmod_number(comma + 1, &im)))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: '%s' is not a number%s", where, tok, cplx ? " (complex: RE,IM)" : "");
    if (comma && !cplx)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: '%s': a complex value for a real matrix", where, tok);
    *v = re + I * im;
    return FL_EXIT_OK;
}

/* The file holding matrix `name` (equations first). */
static fl_matfile *file_of(eqmod_job *j, const char *name)
{
    if (fl_matfile_find(j->eq, name, NULL))
        return j->eq;
    if (j->ld && fl_matfile_find(j->ld, name, NULL))
        return j->ld;
    return NULL;
}

enum { EL_SET = 1, EL_ADD = 2, EL_SCALE = 3 };

static int op_element(fl_ctx *ctx, eqmod_job *j, const char *where, int what, const char *name, const char *rtok,
                      const char *ctok, const char *vtok, const char *sel)
{
    fl_matfile *f = file_of(j, name);
    if (!f)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no matrix %s in %s%s%s", where, name, j->eq_path, j->ld ? " or " : "",
                       j->ld ? j->ld_path : "");
    int r;
    if (sel) {
        FILE *log = ctx->log;
        ctx->log = NULL;
        r = fl_matfile_check_select(ctx, sel);
        ctx->log = log;
        if (r)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: selection '%s': expected KEY=VALUE[,KEY=VALUE...]", where, sel);
    }
    size_t count = 0;
    for (long i = fl_matfile_find_index(f, name, sel, 0); i >= 0; i = fl_matfile_find_index(f, name, sel, i + 1)) {
        if ((r = make_dense(ctx, f, (size_t)i)))
            return r;
        fl_matrix *m = f->mats[i];
        double complex v = 0;
        if ((r = parse_value(ctx, where, vtok, m->field == FL_COMPLEX, &v)))
            return r;
        if (what == EL_SCALE) {
            for (size_t c = 0; c < m->ncols; c++)
                for (size_t q = 0; q < m->nrows; q++)
                    fl_matrix_set(m, q, c, fl_matrix_get(m, q, c) * v);
        } else {
            size_t ri, ci;
            if ((r = index_of(ctx, where, m, rtok, true, &ri)) || (r = index_of(ctx, where, m, ctok, false, &ci)))
                return r;
            double complex nv = what == EL_SET ? v : fl_matrix_get(m, ri, ci) + v;
            if (!isfinite(creal(nv)) || !isfinite(cimag(nv)))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: ADD: %s(%zu, %zu) becomes infinite: the numbers overflow", where,
                               m->name, ri + 1, ci + 1);
            fl_matrix_set(m, ri, ci, nv);
        }
        count++;
    }
    if (!count)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no matrix %s where %s", where, name, sel);
    if (f == j->eq)
        equations_changed(ctx, j);
    return FL_EXIT_OK;
}

/* DYNPRES Q2: aerodynamic matrices scaled by Q2/Q1 at constant Mach number and speed; RHO = 2 Q2 / V^2. */
static int op_dynpres(fl_ctx *ctx, eqmod_job *j, const char *where, const char *qtok)
{
    double q2, q1, vel;
    if (eqmod_number(qtok, &q2) || !(q2 > 0))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: DYNPRES '%s': expected a positive dynamic pressure", where, qtok);
    const fl_matrix *k = khh(j);
    if (!fl_matrix_get_real(k, "Q", &q1) || !fl_matrix_get_real(k, "VEL", &vel) || !(q1 > 0) || !(vel > 0))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: DYNPRES: KHH of %s has no positive Q and VEL attributes", where,
                       j->eq_path);
    double ratio = q2 / q1, rho = 2.0 * q2 / (vel * vel);
    fl_matfile *fs[2] = {j->eq, j->ld};
    for (int t = 0; t < 2; t++) {
        fl_matfile *f = fs[t];
        for (size_t i = 0; f && i < f->nmats; i++) {
            fl_matrix *m = f->mats[i];
            const char *rhs = fl_matrix_get_str(m, "RHS");
            bool control_rhs = rhs && !strcmp(rhs, "CONTROL");
            if (in_list(Q_NAMES, m->name) && !control_rhs) {
                int r = make_dense(ctx, f, i);
                if (r)
                    return r;
                m = f->mats[i];
                size_t ne = m->nrows * m->ncols;
                for (size_t e = 0; e < ne; e++) {
                    if (m->field == FL_REAL)
                        m->re[e] *= ratio;
                    else
                        m->cx[e] *= ratio;
                }
            }
            double dummy;
            if (fl_matrix_get_real(m, "Q", &dummy) &&
                (fl_matrix_set_real(ctx, m, "Q", q2) || fl_matrix_set_real(ctx, m, "RHO", rho)))
                return FL_EXIT_NOMEM;
        }
    }
    equations_changed(ctx, j);
    fl_info(ctx, "%s: DYNPRES: Q %g -> %g (ratio %.10g), RHO -> %g at VEL %g", where, q1, q2, ratio, rho, vel);
    return FL_EXIT_OK;
}

/* RHS SURFACE label / RHS INPUT name: the right-hand side becomes a unit control input. */
static int op_rhs(fl_ctx *ctx, eqmod_job *j, const char *where, const char *kind, const char *name)
{
    const fl_matrix *k = khh(j);
    size_t n = k->nrows;
    double *col = fl_calloc(ctx, n, sizeof *col);
    if (!col)
        return FL_EXIT_NOMEM;
    int r = FL_EXIT_OK;
    long row = -1;
    const double *lcol = NULL;   /* LC3 of the input's command rows */
    size_t nlcol = 0;
    if (!strcasecmp(kind, "SURFACE")) {
        row = fl_matrix_find_row(k, name);
        if (row < 0)
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: RHS SURFACE: '%s' is not a generalized coordinate of %s", where, name,
                        j->eq_path);
        else
            col[row] = 1.0;
    } else if (!strcasecmp(kind, "INPUT")) {
        size_t i;
        for (i = 0; i < j->ninputs; i++)
            if (!strcmp(j->inputs[i].name, name))
                break;
        if (i == j->ninputs)
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: RHS INPUT: no input '%s' in the control systems added so far (netlist "
                        "'input NAME')", where, name);
        else {
            memcpy(col, j->inputs[i].col, n * sizeof *col);
            lcol = j->inputs[i].lcol;
            nlcol = j->inputs[i].nl;
        }
    } else {
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: RHS %s: expected RHS SURFACE COORDINATE or RHS INPUT NAME", where, kind);
    }
    /* surface: its row becomes delta = delta_c (the deflection is prescribed) */
    if (!r && row >= 0) {
        for (size_t m = 0; SQ_NAMES[m] && !r; m++)
            r = zero_row(ctx, j->eq, SQ_NAMES[m], (size_t)row);
        if (!r)
            r = add_all(ctx, j->eq, "KHH", (size_t)row, (size_t)row, 1.0);
    }
    size_t nc3 = 0;
    for (size_t i = 0; i < j->eq->nmats && !r; i++) {
        if (strcmp(j->eq->mats[i]->name, "C3") != 0)
            continue;
        if ((r = make_dense(ctx, j->eq, i)))
            break;
        fl_matrix *m = j->eq->mats[i];
        for (size_t q = 0; q < n; q++)
            fl_matrix_set(m, q, 0, col[q]);
        if ((r = fl_matrix_set_col_label(ctx, m, 0, "%s", name)) || (r = fl_matrix_set_str(ctx, m, "RHS", "CONTROL")))
            break;
        nc3++;
    }
    for (size_t i = 0; j->ld && i < j->ld->nmats && !r; i++) {
        if (strcmp(j->ld->mats[i]->name, "LC3") != 0)
            continue;
        if ((r = make_dense(ctx, j->ld, i)))
            break;
        fl_matrix *m = j->ld->mats[i];
        for (size_t q = 0; q < m->nrows; q++)
            fl_matrix_set(m, q, 0, lcol && q < nlcol ? lcol[q] : 0);
        if ((r = fl_matrix_set_col_label(ctx, m, 0, "%s", name)) || (r = fl_matrix_set_str(ctx, m, "RHS", "CONTROL")))
            break;
    }
    /* the gust-penetration forms are not a control input */
    if (!r) {
        fl_matfile *fs[2] = {j->eq, j->ld};
        for (int t = 0; t < 2; t++) {
            fl_matfile *f = fs[t];
            size_t w = 0;
            for (size_t i = 0; f && i < f->nmats; i++) {
                const char *nm = f->mats[i]->name;
                if (!strcmp(nm, "C3QS") || !strcmp(nm, "LC3QS") || !strcmp(nm, "GUSTDELAY")) {
                    fl_matrix_free(f->mats[i]);
                    continue;
                }
                f->mats[w++] = f->mats[i];
            }
            if (f)
                f->nmats = w;
        }
    }
    if (!r && nc3 == 0)
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: RHS: %s has no C3 (right-hand side) to replace", where, j->eq_path);
    free(col);
    if (!r)
        equations_changed(ctx, j);
    return r;
}

/* ---------------------------------------------------------------------------------------------------- */
/* AXES BODY: inertial (mean) axes to body-fixed axes (docs/eqmod.md, section "Axes")                    */

/* One translation coordinate t replaced by the body-axis velocity u = t' - c V r (r the rotation coupled to
 * it, or none): t' = u + c V r. */
typedef struct axes_pair {
    const char *trans, *rot, *newlab;
    double c;
} axes_pair;

/* Largest |entry| of column c (0 for a missing matrix). */
static double col_max(const fl_matrix *m, size_t c)
{
    double v = 0;
    for (size_t i = 0; m && i < m->nrows; i++)
        v = fmax(v, cabs(fl_matrix_get(m, i, c)));
    return v;
}

static double mat_max(const fl_matrix *m)
{
    double v = 0;
    for (size_t c = 0; m && c < m->ncols; c++)
        v = fmax(v, col_max(m, c));
    return v;
}

/* The matrix of f called name at (MACH, KFREQ) = (mach, k) (per-k matrices), or the only one (k < 0). */
static fl_matrix *find_at(fl_matfile *f, const char *name, double mach, double k)
{
    for (size_t i = 0; f && i < f->nmats; i++) {
        fl_matrix *m = f->mats[i];
        if (strcmp(m->name, name) != 0)
            continue;
        double mk, mm;
        if (k < 0)
            return m;
        if (fl_matrix_get_real(m, "KFREQ", &mk) && fabs(mk - k) <= 1e-12 * fmax(k, 1e-300) &&
            (!fl_matrix_get_real(m, "MACH", &mm) || fabs(mm - mach) <= 1e-12 * fmax(fabs(mach), 1.0)))
            return m;
    }
    return NULL;
}

/* Structural triple (lo, mid, hi) = (M1, M2, M3) or (LM1, LM2, LM3): the column t moves up one derivative.
 * M1's column must vanish (a free translation); LM1's (displacement rows) is returned in saved. */
static int axes_struct(fl_ctx *ctx, const char *where, fl_matrix *lo, fl_matrix *mid, fl_matrix *hi, size_t t,
                       long rr, double cv, double *saved)
{
    if (!lo || !mid || !hi)
        return FL_EXIT_OK;
    if (saved)   /* load equations: displacement rows keep the translation (saved: lo->nrows) */
        for (size_t i = 0; i < lo->nrows; i++)
            saved[i] = creal(fl_matrix_get(lo, i, t));
    else if (col_max(lo, t) > 1e-9 * fmax(mat_max(lo), 1e-300))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES: %s has stiffness in the column '%s' (largest %g): a rigid-body "
                       "translation has none; body axes need a free airplane", where, lo->name, lo->col_labels[t],
                       col_max(lo, t));
    for (size_t i = 0; i < lo->nrows; i++) {
        double b = creal(fl_matrix_get(mid, i, t)), m = creal(fl_matrix_get(hi, i, t));
        fl_matrix_set(lo, i, t, b);
        fl_matrix_set(mid, i, t, m);
        fl_matrix_set(hi, i, t, 0);
        if (rr >= 0) {
            fl_matrix_set(lo, i, (size_t)rr, creal(fl_matrix_get(lo, i, (size_t)rr)) + cv * b);
            fl_matrix_set(mid, i, (size_t)rr, creal(fl_matrix_get(mid, i, (size_t)rr)) + cv * m);
        }
    }
    return FL_EXIT_OK;
}

/* Aerodynamic pair (A4, A5) at circular frequency omega, A = A4 + i omega A5 acting on t = (u + c V r)/(i omega):
 * A4'(u) = A5(t), A5'(u) = -A4(t)/omega^2 (omega = 0: the held value h0, n rows, from the lowest k > 0);
 * quasi-steady pairs (qs): A4(t) must vanish, A5'(u) = 0. */
static int axes_aero(fl_ctx *ctx, const char *where, fl_matrix *a4, fl_matrix *a5, size_t t, long rr, double cv,
                     double omega, const double *h0, bool qs)
{
    if (!a4 || !a5)
        return FL_EXIT_OK;
    bool steady = qs || !(omega > 0);
    if (steady && col_max(a4, t) > 1e-9 * fmax(mat_max(a4), 1e-300))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES: %s%s has a force proportional to the displacement '%s' (largest "
                       "%g): steady aerodynamics of a rigid translation must have none", where, a4->name,
                       qs ? "" : " at k = 0", a4->col_labels[t], col_max(a4, t));
    for (size_t i = 0; i < a4->nrows; i++) {
        double d4 = creal(fl_matrix_get(a4, i, t)), d5 = creal(fl_matrix_get(a5, i, t));
        double n5 = qs ? 0.0 : steady ? (h0 ? h0[i] : 0.0) : -d4 / (omega * omega);
        fl_matrix_set(a4, i, t, d5);
        fl_matrix_set(a5, i, t, n5);
        if (rr >= 0) {
            fl_matrix_set(a4, i, (size_t)rr, creal(fl_matrix_get(a4, i, (size_t)rr)) + cv * d5);
            fl_matrix_set(a5, i, (size_t)rr, creal(fl_matrix_get(a5, i, (size_t)rr)) + cv * n5);
        }
    }
    return FL_EXIT_OK;
}

/* Rename row/column label `from` to `to` in every matrix of f (rows only when rows is true). */
static int relabel(fl_ctx *ctx, fl_matfile *f, const char *from, const char *to, bool rows)
{
    for (size_t i = 0; f && i < f->nmats; i++) {
        fl_matrix *m = f->mats[i];
        long c = fl_matrix_find_col(m, from), q = rows ? fl_matrix_find_row(m, from) : -1;
        int r = FL_EXIT_OK;
        if (c >= 0)
            r = fl_matrix_set_col_label(ctx, m, (size_t)c, "%s", to);
        if (!r && q >= 0)
            r = fl_matrix_set_row_label(ctx, m, (size_t)q, "%s", to);
        if (r)
            return r;
    }
    return FL_EXIT_OK;
}

/* Transform all per-k aerodynamic pairs (name4, name5) of f for translation t. */
static int axes_aero_all(fl_ctx *ctx, const char *where, fl_matfile *f, const char *name4, const char *name5,
                         size_t t, long rr, double cv, double vel, double refc)
{
    int r = FL_EXIT_OK;
    double *h0 = NULL;
    for (size_t i = 0; f && i < f->nmats && !r; i++) {
        fl_matrix *m4 = f->mats[i];
        double k, mach = 0;
        if (strcmp(m4->name, name4) != 0 || !fl_matrix_get_real(m4, "KFREQ", &k))
            continue;
        fl_matrix_get_real(m4, "MACH", &mach);
        fl_matrix *m5 = find_at(f, name5, mach, k);
        if (!m5) {
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES: %s at MACH %g, KFREQ %g has no %s (both are needed)",
                        where, name4, mach, k, name5);
            break;
        }
        if ((r = make_dense(ctx, f, i)))
            break;
        m4 = f->mats[i];
        for (size_t l = 0; l < f->nmats; l++)
            if (f->mats[l] == m5 && (r = make_dense(ctx, f, l)) == FL_EXIT_OK)
                m5 = f->mats[l];
        if (r)
            break;
        free(h0);
        h0 = NULL;
        if (!(k > 0)) {
            /* omega = 0: hold the apparent-mass column -A4(t)/omega^2 of the lowest k > 0 of this Mach number */
            double kmin = INFINITY;
            const fl_matrix *lo = NULL;
            for (size_t l = 0; l < f->nmats; l++) {
                double kk, mm = 0;
                if (strcmp(f->mats[l]->name, name4) != 0 || !fl_matrix_get_real(f->mats[l], "KFREQ", &kk))
                    continue;
                fl_matrix_get_real(f->mats[l], "MACH", &mm);
                if (kk > 0 && kk < kmin && fabs(mm - mach) <= 1e-12 * fmax(fabs(mach), 1.0)) {
                    kmin = kk;
                    lo = f->mats[l];
                }
            }
            if (lo) {
                double om = 2.0 * kmin * vel / refc;
                if (!(h0 = fl_malloc(ctx, lo->nrows, sizeof *h0))) {
                    r = FL_EXIT_NOMEM;
                    break;
                }
                for (size_t q = 0; q < lo->nrows; q++)
                    h0[q] = -creal(fl_matrix_get(lo, q, t)) / (om * om);
            }
        }
        r = axes_aero(ctx, where, m4, m5, t, rr, cv, 2.0 * k * vel / refc, h0, false);
    }
    free(h0);
    return r;
}

/* QHH = -(M4 + i omega M5) / qbar at every (MACH, KFREQ) (docs/equations-file.md). */
static int axes_regen_qhh(fl_ctx *ctx, const char *where, fl_matfile *f, double vel, double refc, double qbar)
{
    for (size_t i = 0; i < f->nmats; i++) {
        fl_matrix *q = f->mats[i];
        double k, mach = 0;
        if (strcmp(q->name, "QHH") != 0 || !fl_matrix_get_real(q, "KFREQ", &k))
            continue;
        fl_matrix_get_real(q, "MACH", &mach);
        const fl_matrix *m4 = find_at(f, "M4", mach, k), *m5 = find_at(f, "M5", mach, k);
        if (!m4 || !m5)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES: QHH at MACH %g, KFREQ %g has no M4/M5 pair to transform",
                           where, mach, k);
        int r = make_dense(ctx, f, i);
        if (r)
            return r;
        q = f->mats[i];
        double om = 2.0 * k * vel / refc;
        for (size_t c = 0; c < q->ncols; c++)
            for (size_t l = 0; l < q->nrows; l++)
                fl_matrix_set(q, l, c, -(creal(fl_matrix_get(m4, l, c)) + I * om * creal(fl_matrix_get(m5, l, c))) /
                                           qbar);
    }
    return FL_EXIT_OK;
}

static double col_max_vec(size_t n, const double *v)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(v[i]));
    return m;
}

/* Displacement rows of the load equations (AVD D-rows) need the translation itself: it is kept as an added
 * coordinate (label trans) with the kinematic row  trans' - u - c V r = 0  (first order, no inertia), and
 * LM1's old column (ld, nl rows) moves to it. */
static int axes_keep_displacement(fl_ctx *ctx, eqmod_job *j, const char *where, const char *trans, size_t u,
                                  long rr, double cv, const double *ld, size_t nl)
{
    char *lab[1] = {(char *)trans};
    int r = add_coordinates_at(ctx, j, where, "AXES: keeping the displacement", 1, lab, 1.0);
    if (r)
        return r;
    size_t n = khh(j)->nrows, d = n - 1;
    if ((r = add_all(ctx, j->eq, "BHH", d, d, 1.0)) || (r = add_all(ctx, j->eq, "KHH", d, u, -1.0)))
        return r;
    if (rr >= 0 && (r = add_all(ctx, j->eq, "KHH", d, (size_t)rr, -cv)))
        return r;
    for (size_t i = 0; i < j->ld->nmats; i++)
        if (!strcmp(j->ld->mats[i]->name, "LM1")) {
            if ((r = make_dense(ctx, j->ld, i)))
                return r;
            for (size_t q = 0; q < nl && q < j->ld->mats[i]->nrows; q++)
                fl_matrix_set(j->ld->mats[i], q, d, ld[q]);
        }
    fl_info(ctx, "%s: AXES BODY: the load equations have displacement rows: '%s' is kept as a coordinate with its "
            "kinematic row", where, trans);
    return FL_EXIT_OK;
}

static int op_axes(fl_ctx *ctx, eqmod_job *j, const char *where, const char *to)
{
    if (strcasecmp(to, "BODY") != 0)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES '%s': expected AXES BODY", where, to);
    const fl_matrix *k = khh(j);
    const char *done = fl_matrix_get_str(k, "AXES");
    if (done && !strcmp(done, "BODY"))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES BODY: %s is in body axes already", where, j->eq_path);
    if (fl_matfile_find(j->eq, "NLELEM", NULL))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES BODY: the equations have nonlinear control elements (NLELEM): "
                       "change the axes before the CONTROL that adds them", where);
    double vel, refc, qbar;
    if (!fl_matrix_get_real(k, "VEL", &vel) || !fl_matrix_get_real(k, "REFC", &refc) ||
        !fl_matrix_get_real(k, "Q", &qbar) || !(vel > 0) || !(refc > 0) || !(qbar > 0))
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES: KHH of %s needs positive VEL, REFC and Q attributes", where,
                       j->eq_path);
    /* docs/conventions.md, eqmod: w = h' - V theta (z up, theta nose up, flight towards -x); v = y' + V psi (psi
     * nose to port); u = x' (first order) */
    static const axes_pair PAIRS[] = {{"surge", NULL, "u-body", 0.0},
                                      {"plunge", "pitch", "w-body", 1.0},
                                      {"side", "yaw", "v-body", -1.0}};
    static const char *const SQ3[3] = {"KHH", "BHH", "MHH"}, *const LQ3[3] = {"LM1", "LM2", "LM3"};
    int r = FL_EXIT_OK, nconv = 0;
    for (size_t p = 0; p < sizeof PAIRS / sizeof PAIRS[0] && !r; p++) {
        long t = fl_matrix_find_col(khh(j), PAIRS[p].trans);
        if (t < 0)
            continue;
        if (fl_matrix_find_row(khh(j), PAIRS[p].newlab) >= 0) {
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES BODY: '%s' would become '%s', but %s has a coordinate '%s' "
                        "already (labels are unique)", where, PAIRS[p].trans, PAIRS[p].newlab, j->eq_path,
                        PAIRS[p].newlab);
            break;
        }
        long rr = PAIRS[p].rot ? fl_matrix_find_col(khh(j), PAIRS[p].rot) : -1;
        double cv = PAIRS[p].c * vel;
        double *lsaved = NULL;   /* LM1's column of the translation (displacement rows) */
        fl_matfile *fs[2] = {j->eq, j->ld};
        const char *const *tri[2] = {SQ3, LQ3};
        for (int f = 0; f < 2 && !r; f++) {
            if (!fs[f])
                continue;
            if (f == 1 && fl_matrix_find_col(fl_matfile_find(fs[1], "LM1", NULL), PAIRS[p].trans) != t) {
                r = fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES: the load equations' columns do not match the coordinates "
                            "(no '%s' in column %ld of LM1)", where, PAIRS[p].trans, t + 1);
                break;
            }
            fl_matrix *m3[3] = {NULL, NULL, NULL};
            for (int d = 0; d < 3 && !r; d++)
                for (size_t i = 0; i < fs[f]->nmats; i++)
                    if (!strcmp(fs[f]->mats[i]->name, tri[f][d])) {
                        if ((r = make_dense(ctx, fs[f], i)))
                            break;
                        m3[d] = fs[f]->mats[i];
                    }
            if (!r && f == 0 && !m3[1]) {
                /* a file without BHH: create it (zero) for the velocity column */
                fl_matrix *b = fl_matrix_copy(ctx, m3[0], "BHH");
                if (!b)
                    r = FL_EXIT_NOMEM;
                for (size_t c = 0; b && c < b->ncols; c++)
                    for (size_t q = 0; q < b->nrows; q++)
                        fl_matrix_set(b, q, c, 0);
                if (!r && !(r = fl_matfile_add(ctx, fs[f], b)))
                    m3[1] = b;
            }
            if (!r && f == 1 && m3[0] && !(lsaved = fl_calloc(ctx, m3[0]->nrows, sizeof *lsaved)))
                r = FL_EXIT_NOMEM;
            if (!r)
                r = axes_struct(ctx, where, m3[0], m3[1], m3[2], (size_t)t, rr, cv, f == 1 ? lsaved : NULL);
            const char *a4 = f == 0 ? "M4" : "LM4", *a5 = f == 0 ? "M5" : "LM5";
            if (!r)
                r = axes_aero_all(ctx, where, fs[f], a4, a5, (size_t)t, rr, cv, vel, refc);
            const char *q4 = f == 0 ? "M4QS" : "LM4QS", *q5 = f == 0 ? "M5QS" : "LM5QS";
            fl_matrix *qa = fl_matfile_find(fs[f], q4, NULL), *qb = fl_matfile_find(fs[f], q5, NULL);
            if (!r && qa && qb)
                r = axes_aero(ctx, where, qa, qb, (size_t)t, rr, cv, 0.0, NULL, true);
            if (!r)
                r = relabel(ctx, fs[f], PAIRS[p].trans, PAIRS[p].newlab, f == 0);
        }
        for (size_t i = 0; !r && i < j->eq->nmats; i++) {
            fl_matrix *m = j->eq->mats[i];
            if (!strcmp(m->name, "COORDS") && m->nrows == khh(j)->nrows && m->ncols >= 1) {   /* KHH: made dense above */
                fl_matrix_set(m, (size_t)t, 0, 6.0);
                const char *codes = fl_matrix_get_str(m, "CODES");
                if (codes && !strstr(codes, "AXES")) {
                    char *nc = fl_asprintf(ctx, "%s, 6 body-axis velocity (eqmod AXES)", codes);
                    r = nc ? fl_matrix_set_str(ctx, m, "CODES", nc) : FL_EXIT_NOMEM;
                    free(nc);
                }
            }
        }
        if (!r && lsaved) {
            const fl_matrix *l1 = fl_matfile_find(j->ld, "LM1", NULL);
            if (col_max_vec(l1->nrows, lsaved) > 0)
                r = axes_keep_displacement(ctx, j, where, PAIRS[p].trans, (size_t)t, rr, cv, lsaved, l1->nrows);
        }
        free(lsaved);
        if (!r) {
            nconv++;
            fl_info(ctx, "%s: AXES BODY: '%s' becomes the body-axis velocity '%s' = %s'%s%s", where, PAIRS[p].trans,
                    PAIRS[p].newlab, PAIRS[p].trans, PAIRS[p].rot && rr >= 0 ? (PAIRS[p].c > 0 ? " - V " : " + V ") : "",
                    PAIRS[p].rot && rr >= 0 ? PAIRS[p].rot : "");
        }
    }
    if (!r && nconv == 0)
        r = fl_fail(ctx, FL_EXIT_INPUT, "%s: AXES BODY: %s has no rigid-body translation (surge, plunge or side, named "
                    "by eom's EOMRB card)", where, j->eq_path);
    if (!r)
        r = axes_regen_qhh(ctx, where, j->eq, vel, refc, qbar);
    fl_matfile *fs[2] = {j->eq, j->ld};
    for (int f = 0; f < 2 && !r; f++)
        for (size_t i = 0; fs[f] && i < fs[f]->nmats && !r; i++)
            r = fl_matrix_set_str(ctx, fs[f]->mats[i], "AXES", "BODY");
    if (!r)
        equations_changed(ctx, j);
    return r;
}

/* ---------------------------------------------------------------------------------------------------- */
/* The script                                                                                            */

static int run_line(fl_ctx *ctx, eqmod_job *j, const char *where, char **tok, int nt, bool derivs_only);

/* DERIVS FILE: lines "MATRIX ROW COL VALUE [SELECTION]" (stability derivatives from outside). */
static int op_derivs(fl_ctx *ctx, eqmod_job *j, const char *where, const char *name)
{
    char *path = relative_path(ctx, j->script_path, name), *text = NULL;
    FILE *log0 = ctx->log;
    ctx->log = NULL;
    int r = path ? eqmod_read_text(ctx, path, &text) : FL_EXIT_NOMEM;
    ctx->log = log0;
    if (r) {
        char *msg = fl_strdup(ctx, ctx->errmsg);
        fl_fail(ctx, r, "%s: DERIVS %s: cannot read the file: %s", where, name, msg ? msg : "");
        free(msg);
        free(path);
        return r;
    }
    char hash[FL_HASH_HEX];
    fl_sha256_hex(text, strlen(text), hash);
    r = fl_matfile_add_upstream(ctx, j->prov_eq, path, hash, "eqmod-derivatives");
    int lineno = 0;
    for (char *p = text; p && !r;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        char *line = p;
        p = nl ? nl + 1 : NULL;
        lineno++;
        char *tok[16];
        int nt = eqmod_tokens(line, tok, 16);
        char w2[600];
        snprintf(w2, sizeof w2, "%s: DERIVS %s:%d", where, path, lineno);
        if (nt < 0)
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: cannot split the line (quote or more than 16 fields)", w2);
        else if (nt > 0)
            r = run_line(ctx, j, w2, tok, nt, true);
    }
    free(text);
    free(path);
    return r;
}

static int run_line(fl_ctx *ctx, eqmod_job *j, const char *where, char **tok, int nt, bool derivs_only)
{
    const char *op = tok[0];
    if (derivs_only) {
        if (nt != 4 && nt != 5)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'MATRIX ROW COLUMN VALUE [KEY=VALUE,...]'", where);
        return op_element(ctx, j, where, EL_SET, tok[0], tok[1], tok[2], tok[3], nt == 5 ? tok[4] : NULL);
    }
    if (!strcasecmp(op, "SET") || !strcasecmp(op, "ADD") || !strcasecmp(op, "DERIV")) {
        if (nt != 5 && nt != 6)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected '%s MATRIX ROW COLUMN VALUE [KEY=VALUE,...]'", where, op);
        return op_element(ctx, j, where, !strcasecmp(op, "ADD") ? EL_ADD : EL_SET, tok[1], tok[2], tok[3], tok[4],
                          nt == 6 ? tok[5] : NULL);
    }
    if (!strcasecmp(op, "SCALE")) {
        if (nt != 3 && nt != 4)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'SCALE MATRIX FACTOR [KEY=VALUE,...]'", where);
        return op_element(ctx, j, where, EL_SCALE, tok[1], NULL, NULL, tok[2], nt == 4 ? tok[3] : NULL);
    }
    if (!strcasecmp(op, "DYNPRES")) {
        if (nt != 2)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'DYNPRES Q'", where);
        return op_dynpres(ctx, j, where, tok[1]);
    }
    if (!strcasecmp(op, "CONTROL")) {
        if (nt != 2)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'CONTROL NETLIST-FILE'", where);
        return op_control(ctx, j, where, tok[1]);
    }
    if (!strcasecmp(op, "DERIVS")) {
        if (nt != 2)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'DERIVS FILE'", where);
        return op_derivs(ctx, j, where, tok[1]);
    }
    if (!strcasecmp(op, "ADDCOORD")) {
        if (nt != 2 || !*tok[1])
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'ADDCOORD LABEL'", where);
        int r = add_coordinates_at(ctx, j, where, "ADDCOORD", 1, &tok[1], 5.0);
        if (!r)
            equations_changed(ctx, j);
        return r;
    }
    if (!strcasecmp(op, "BACKUP")) {
        double kb;
        if (nt != 3)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'BACKUP COORDINATE STIFFNESS'", where);
        if (eqmod_number(tok[2], &kb) || !(kb >= 0))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: BACKUP stiffness '%s': expected a number >= 0", where, tok[2]);
        long row = fl_matrix_find_row(khh(j), tok[1]);
        if (row < 0)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: BACKUP: '%s' is not a generalized coordinate of %s", where, tok[1],
                           j->eq_path);
        int r = add_all(ctx, j->eq, "KHH", (size_t)row, (size_t)row, kb);
        if (!r && !isfinite(creal(fl_matrix_get(khh(j), (size_t)row, (size_t)row))))
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: BACKUP: KHH('%s', '%s') becomes infinite: the numbers overflow", where,
                        tok[1], tok[1]);
        if (!r)
            equations_changed(ctx, j);
        return r;
    }
    if (!strcasecmp(op, "RHS")) {
        if (nt != 3)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'RHS SURFACE COORDINATE' or 'RHS INPUT NAME'", where);
        return op_rhs(ctx, j, where, tok[1], tok[2]);
    }
    if (!strcasecmp(op, "AXES")) {
        if (nt != 2)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: expected 'AXES BODY'", where);
        return op_axes(ctx, j, where, tok[1]);
    }
    return fl_fail(ctx, FL_EXIT_INPUT, "%s: unknown operation '%s' (CONTROL, SET, ADD, DERIV, DERIVS, SCALE, DYNPRES, "
                   "ADDCOORD, BACKUP, RHS, AXES)", where, op);
}

int eqmod_check_inputs(fl_ctx *ctx, const eqmod_job *j)
{
    const fl_matrix *k = khh(j);
    if (!k)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: no matrix KHH", j->eq_path);
    size_t n = k->nrows;
    if (n == 0 || k->ncols != n)
        return fl_fail(ctx, FL_EXIT_INPUT, "%s: KHH is %zu x %zu, expected square and not empty", j->eq_path,
                       k->nrows, k->ncols);
    /* the equations' own matrices over the coordinates */
    for (size_t i = 0; i < j->eq->nmats; i++) {
        const fl_matrix *m = j->eq->mats[i];
        bool sq = in_list(SQ_NAMES, m->name), rows = sq || in_list(ROW_NAMES, m->name);
        if (rows && (m->nrows != n || (sq && m->ncols != n)))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s (record %zu) is %zu x %zu, but KHH has %zu generalized "
                           "coordinates", j->eq_path, m->name, i + 1, m->nrows, m->ncols, n);
    }
    if (!j->ld)
        return FL_EXIT_OK;
    /* the load equations' columns must be the same coordinates, in the same order (docs/loads.md 6) */
    for (size_t i = 0; i < j->ld->nmats; i++) {
        const fl_matrix *m = j->ld->mats[i];
        if (!in_list(LCOL_NAMES, m->name))
            continue;
        if (m->ncols != n)
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s (record %zu) has %zu columns, but the equations %s have %zu "
                           "generalized coordinates (KHH): inconsistent generalized coordinates (load equations of "
                           "other equations?)", j->ld_path, m->name, i + 1, m->ncols, j->eq_path, n);
        for (size_t c = 0; k->row_labels && c < n; c++) {
            const char *want = k->row_labels[c], *have = m->col_labels ? m->col_labels[c] : NULL;
            if (want && (!have || strcmp(have, want) != 0))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s column %zu is labelled '%s', but coordinate %zu of the "
                               "equations %s is '%s': inconsistent generalized coordinates (load equations of other "
                               "equations?)", j->ld_path, m->name, c + 1, have ? have : "(none)", c + 1, j->eq_path,
                               want);
        }
    }
    return FL_EXIT_OK;
}

/* Every value and real attribute of f finite after the operation at `where` (an overflow of the script's
 * numbers: SCALE, DYNPRES, a netlist's gains times a stiffness...): the matrix-file writer would refuse the file
 * later without naming the line. Called after the operations that cost a pass over the files anyway (SCALE,
 * DYNPRES, CONTROL, RHS, AXES); ADD and BACKUP check the one element they change, SET and ADDCOORD cannot
 * overflow. */
static int check_finite_after(fl_ctx *ctx, const char *where, const char *op, const fl_matfile *f, const char *path)
{
    for (size_t i = 0; f && i < f->nmats; i++) {
        const fl_matrix *m = f->mats[i];
        size_t r, c;
        if (fl_matrix_find_nonfinite(m, &r, &c))
            return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s: %s of %s becomes %s at row %zu ('%s'), column %zu ('%s'): "
                           "the numbers overflow", where, op, m->name, path,
                           isnan(creal(fl_matrix_get(m, r, c))) || isnan(cimag(fl_matrix_get(m, r, c))) ? "NaN"
                                                                                                  : "infinite",
                           r + 1, m->row_labels && m->row_labels[r] ? m->row_labels[r] : "",
                           c + 1, m->col_labels && m->col_labels[c] ? m->col_labels[c] : "");
        for (size_t a = 0; a < m->nattrs; a++)
            if (m->attrs[a].type == FL_ATTR_REAL && !isfinite(m->attrs[a].r))
                return fl_fail(ctx, FL_EXIT_INPUT, "%s: %s: attribute %s of %s in %s becomes %g: the numbers overflow",
                               where, op, m->attrs[a].key, m->name, path, m->attrs[a].r);
    }
    return FL_EXIT_OK;
}

int eqmod_run_script(fl_ctx *ctx, eqmod_job *j, const char *text)
{
    int r0 = eqmod_check_inputs(ctx, j);
    if (r0)
        return r0;
    char *copy = fl_strdup(ctx, text);
    if (!copy)
        return FL_EXIT_NOMEM;
    int r = FL_EXIT_OK, lineno = 0, nops = 0;
    for (char *p = copy; p && !r;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        char *line = p;
        p = nl ? nl + 1 : NULL;
        lineno++;
        char *tok[16];
        int nt = eqmod_tokens(line, tok, 16);
        char where[512];
        snprintf(where, sizeof where, "%s:%d", j->script_path, lineno);
        if (nt == -1)
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: unterminated quote", where);
        else if (nt == -2)
            r = fl_fail(ctx, FL_EXIT_INPUT, "%s: more than 16 fields", where);
        else if (nt > 0) {
            r = run_line(ctx, j, where, tok, nt, false);
            static const char *const SCAN[] = {"SCALE", "DYNPRES", "CONTROL", "RHS", "AXES", NULL};
            bool scan = false;
            for (size_t s = 0; SCAN[s]; s++)
                scan = scan || !strcasecmp(tok[0], SCAN[s]);
            if (!r && scan)
                r = check_finite_after(ctx, where, tok[0], j->eq, j->eq_path);
            if (!r && scan)
                r = check_finite_after(ctx, where, tok[0], j->ld, j->ld_path);
            nops++;
        }
    }
    free(copy);
    if (!r && nops == 0)
        fl_warn(ctx, "%s: the script has no operation: the files are copied unchanged", j->script_path);
    return r;
}
