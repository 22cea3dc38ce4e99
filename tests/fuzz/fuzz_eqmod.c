/*
 * fuzz_eqmod.c - libFuzzer target for eqmod's script language (eqmod_run_script, eqmod/ops.c, docs/eqmod.md):
 * SET, ADD, DERIV, DERIVS, SCALE, DYNPRES, ADDCOORD, BACKUP, RHS, AXES and CONTROL with its netlist
 * (eqmod/netlist.c), run on equations and load equations made here in memory.
 *
 * The equations (kind eom, docs/equations-file.md) are those of a free airplane with a flap: coordinates
 * plunge (free: no stiffness, no steady aerodynamic force, so AXES BODY can succeed), pitch, flap; KHH, BHH,
 * MHH; QHH, M4, M5, C3 at k = 0 and 0.1 (QHH = -(M4 + i omega M5) / q); M4QS, M5QS, C3QS, GUSTDELAY; ASTATE,
 * BSTATE; COORDS. The load equations (kind loads, docs/loads.md 6): rows CG D3, CG V3, CG A3 (AVD rows of the
 * plunge, the sensors of the shipped netlists) and WR1 MX (aerodynamic), LM1..LM3, LM4, LM5, LC3 per k, the
 * QS forms, LOADDEF and LOAD1G. Labels, attributes and flight condition (MACH 0.2, VEL 50, RHO 1, Q 1250,
 * REFC 1, SET SYM) as eom and loads write them.
 *
 * Input: the script text, optionally followed by files: a line "%%% NAME" starts the file NAME (letters,
 * digits, '.', '_', '-'), whose text runs to the next such line; they are written to a private scratch
 * directory next to the script (its path, for messages, is SCRATCH/fuzz.eqs), so `CONTROL NAME` and
 * `DERIVS NAME` read them. A CONTROL or DERIVS argument with a '/' skips the input (no file outside the
 * scratch directory is ever opened), and so does a script of more than 64 lines (below). A first script
 * line "#fuzz: WORD..." (an eqmod comment) selects a variant of the files: noloads (no load equations),
 * nobhh (no BHH), sparse (KHH, MHH, M4 and LM1 stored sparse), noqs (no QS forms, GUSTDELAY, ASTATE,
 * BSTATE), noload1g.
 *
 * Invariants beyond "no sanitizer report, no leak": a refusal has a documented exit code (never
 * FL_EXIT_INTERNAL) and a message "SCRIPT:LINE: ..." naming a line of the script that holds an operation (out
 * of memory under the fuzzers' allocation cap excepted); an accepted script leaves every n x n matrix (KHH,
 * BHH, MHH, QHH, M4, M5, M4QS, M5QS) n x n with KHH's coordinate labels on rows and columns, C3 and C3QS with
 * n rows, every load matrix with n columns labelled by the coordinates and LM1's rows, unique non-empty
 * labels, NLU* over the coordinates, COORDS with a row per coordinate, every value finite; the files written
 * (fl_matfile_write) are read back by fl_eqs_read as rha and ths read them; the same script run again on
 * fresh files gives the same matrices bit for bit.
 */
#include "fuzz_common.h"
#include "eqmod.h"
#include "fl_eqs.h"

#include <math.h>
#include <stdbool.h>

enum { N = 3, NL = 4, NK = 2 };
static const char *const COORD[N] = {"plunge", "pitch", "flap"};
static const char *const LROW[NL] = {"CG D3", "CG V3", "CG A3", "WR1 MX"};
static const double KF[NK] = {0.0, 0.1};
int eqmod_tokens(char *line, char **tok, int maxtok);   /* eqmod/netlist.c */

static const double VEL = 50.0, REFC = 1.0, QBAR = 1250.0, RHO = 1.0;

typedef struct variant {
    bool noloads, nobhh, sparse, noqs, noload1g;
} variant;

static void die(const char *what)
{
    fprintf(stderr, "fuzz_eqmod: cannot build the test files: %s\n", what);
    abort();
}

/* A matrix with the flight condition's attributes (KFREQ when k >= 0), rows and columns labelled (NULL:
 * none), values re or cx (column major; NULL: zero). */
static fl_matrix *mk(fl_ctx *c, const char *name, fl_field field, size_t nr, size_t nc, const double *re,
                     const double complex *cx, const char *const *rl, const char *const *cl, double k)
{
    fl_matrix *m = fl_matrix_new_dense(c, name, field, nr, nc);
    if (!m)
        die(name);
    for (size_t j = 0; j < nc; j++)
        for (size_t i = 0; i < nr; i++)
            fl_matrix_set(m, i, j, field == FL_REAL ? (re ? re[i + j * nr] : 0.0) : (cx ? cx[i + j * nr] : 0.0));
    int r = fl_matrix_set_real(c, m, "MACH", 0.2) || fl_matrix_set_real(c, m, "VEL", VEL) ||
            fl_matrix_set_real(c, m, "RHO", RHO) || fl_matrix_set_real(c, m, "Q", QBAR) ||
            fl_matrix_set_real(c, m, "REFC", REFC) || fl_matrix_set_str(c, m, "SET", "SYM") ||
            (k >= 0 && fl_matrix_set_real(c, m, "KFREQ", k));
    for (size_t i = 0; rl && i < nr && !r; i++)
        r = fl_matrix_set_row_label(c, m, i, "%s", rl[i]);
    for (size_t j = 0; cl && j < nc && !r; j++)
        r = fl_matrix_set_col_label(c, m, j, "%s", cl[j]);
    if (r)
        die(name);
    return m;
}

static void add(fl_ctx *c, fl_matfile *f, fl_matrix *m, bool sparse)
{
    if (sparse) {
        fl_matrix *s = fl_matrix_to_sparse(c, m);
        if (!s)
            die("sparse");
        fl_matrix_free(m);
        m = s;
    }
    if (fl_matfile_add(c, f, m))
        die("add");
}

static const char *const GUST[1] = {"gust angle"};

static fl_matfile *make_eqs(fl_ctx *c, const variant *v)
{
    fl_matfile *f = fl_matfile_new(c, "eom", "eom", "0.1.0", 0, NULL);
    if (!f)
        die("eom file");
    /* column major: element (i, j) at i + 3 j; the plunge column (j = 0) of KHH, M4(k = 0), M4QS is zero */
    static const double K[9] = {0, 0, 0, 0, 80, 0, 0, -3, 40};
    static const double B[9] = {0.4, 0, 0, 0, 0.2, 0, 0, 0, 0.01};
    static const double M[9] = {2, 0.1, 0.05, 0.1, 1.5, 0.02, 0.05, 0.02, 0.1};
    static const double M4[NK][9] = {{0, 0, 0, 30, -8, 1, -5, 2, 0.5}, {0.3, -0.1, 0.02, 29, -7.5, 1.1, -4.8, 2.1, 0.45}};
    static const double M5[NK][9] = {{0.2, 0.05, 0.01, 0.1, 0.3, 0.02, 0.01, 0.02, 0.05},
                                     {0.19, 0.05, 0.01, 0.11, 0.28, 0.02, 0.01, 0.02, 0.05}};
    static const double complex C3[NK][3] = {{1.5, -0.4, 0.1}, {1.4 - 0.2 * I, -0.38 + 0.05 * I, 0.1}};
    add(c, f, mk(c, "KHH", FL_REAL, N, N, K, NULL, COORD, COORD, -1), v->sparse);
    if (!v->nobhh)
        add(c, f, mk(c, "BHH", FL_REAL, N, N, B, NULL, COORD, COORD, -1), false);
    add(c, f, mk(c, "MHH", FL_REAL, N, N, M, NULL, COORD, COORD, -1), v->sparse);
    for (int k = 0; k < NK; k++) {
        double om = 2.0 * KF[k] * VEL / REFC;
        double complex q[9];
        for (int e = 0; e < 9; e++)
            q[e] = -(M4[k][e] + I * om * M5[k][e]) / QBAR;
        add(c, f, mk(c, "QHH", FL_COMPLEX, N, N, NULL, q, COORD, COORD, KF[k]), false);
        add(c, f, mk(c, "M4", FL_REAL, N, N, M4[k], NULL, COORD, COORD, KF[k]), v->sparse);
        add(c, f, mk(c, "M5", FL_REAL, N, N, M5[k], NULL, COORD, COORD, KF[k]), false);
        add(c, f, mk(c, "C3", FL_COMPLEX, N, 1, NULL, C3[k], COORD, GUST, KF[k]), false);
    }
    if (!v->noqs) {
        static const double c3qs[3] = {1.5, -0.4, 0.1}, delay[1] = {0.0};
        add(c, f, mk(c, "M4QS", FL_REAL, N, N, M4[0], NULL, COORD, COORD, -1), false);
        add(c, f, mk(c, "M5QS", FL_REAL, N, N, M5[0], NULL, COORD, COORD, -1), false);
        add(c, f, mk(c, "C3QS", FL_REAL, N, 1, c3qs, NULL, COORD, GUST, -1), false);
        static const char *const DL[1] = {"delay"};
        add(c, f, mk(c, "GUSTDELAY", FL_REAL, 1, 1, delay, NULL, GUST, DL, -1), false);
        /* lag-state form without lags (ns = 2n): x = [q; q'], rows labelled as eom writes them */
        static const char *const XL[2 * N] = {"plunge", "pitch", "flap", "plunge rate", "pitch rate", "flap rate"};
        double a[36] = {0}, b[6] = {0, 0, 0, 0.7, -0.3, 0.05};
        for (int i = 0; i < N; i++) {
            a[i + (N + i) * 6] = 1.0;
            for (int j = 0; j < N; j++)
                a[N + i + j * 6] = -K[i + 3 * j] / M[i + 3 * i];
        }
        add(c, f, mk(c, "ASTATE", FL_REAL, 6, 6, a, NULL, XL, XL, -1), false);
        add(c, f, mk(c, "BSTATE", FL_REAL, 6, 1, b, NULL, XL, GUST, -1), false);
    }
    static const double co[6] = {1, 1, 2, 0, 0, 0};
    static const char *const CC[2] = {"TYPE", "HZ"};
    fl_matrix *m = mk(c, "COORDS", FL_REAL, N, 2, co, NULL, COORD, CC, -1);
    if (fl_matrix_set_str(c, m, "CODES", "0 elastic, 1 rigid body, 2 control surface, 3 polynomial"))
        die("CODES");
    add(c, f, m, false);
    return f;
}

static fl_matfile *make_loads(fl_ctx *c, const variant *v)
{
    fl_matfile *f = fl_matfile_new(c, "loads", "loads", "0.1.0", 0, NULL);
    if (!f)
        die("loads file");
    /* nl x n column major: element (row i, coordinate j) at i + 4 j */
    static const double L1[12] = {1, 0, 0, 0, 0, 0, 0, 120, 0, 0, 0, 5};
    static const double L2[12] = {0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    static const double L3[12] = {0, 0, 1, 0.5, 0, 0, 0, 0, 0, 0, 0, 0};
    static const double L4[NK][12] = {{0, 0, 0, 0, 0, 0, 0, 0.2, 0, 0, 0, 0.1}, {0, 0, 0, 0.68, 0, 0, 0, 0.21, 0, 0, 0, 0.1}};
    static const double L5[NK][12] = {{0, 0, 0, 0.1, 0, 0, 0, 0, 0, 0, 0, 0.01}, {0, 0, 0, 0.1, 0, 0, 0, 0.01, 0, 0, 0, 0.01}};
    static const double complex LC[NK][4] = {{0, 0, 0, 0.9}, {0, 0, 0, 0.85 - 0.1 * I}};
    add(c, f, mk(c, "LM1", FL_REAL, NL, N, L1, NULL, LROW, COORD, -1), v->sparse);
    add(c, f, mk(c, "LM2", FL_REAL, NL, N, L2, NULL, LROW, COORD, -1), false);
    add(c, f, mk(c, "LM3", FL_REAL, NL, N, L3, NULL, LROW, COORD, -1), false);
    for (int k = 0; k < NK; k++) {
        add(c, f, mk(c, "LM4", FL_REAL, NL, N, L4[k], NULL, LROW, COORD, KF[k]), false);
        add(c, f, mk(c, "LM5", FL_REAL, NL, N, L5[k], NULL, LROW, COORD, KF[k]), false);
        add(c, f, mk(c, "LC3", FL_COMPLEX, NL, 1, NULL, LC[k], LROW, GUST, KF[k]), false);
    }
    if (!v->noqs) {
        add(c, f, mk(c, "LM4QS", FL_REAL, NL, N, L4[0], NULL, LROW, COORD, -1), false);
        add(c, f, mk(c, "LM5QS", FL_REAL, NL, N, L5[0], NULL, LROW, COORD, -1), false);
        add(c, f, mk(c, "LC3QS", FL_COMPLEX, NL, 1, NULL, LC[0], LROW, GUST, -1), false);
    }
    static const double def[20] = {1, 1, 1, 4, 3, 3, 3, 4, 0, 0, 0, 1, 1, 1, 1, 1, 0, -1, -2, 0};
    static const char *const DC[5] = {"module", "component", "force", "length", "time"};
    fl_matrix *m = mk(c, "LOADDEF", FL_REAL, NL, 5, def, NULL, LROW, DC, -1);
    if (fl_matrix_set_str(c, m, "MODULES", "1 AVD, 2 PLDS, 3 NPLDS, 4 VBMT"))
        die("MODULES");
    add(c, f, m, false);
    if (!v->noload1g) {
        static const double g1[4] = {0, 0, 9.81, 2500};
        static const char *const GC[1] = {"1 g"};
        add(c, f, mk(c, "LOAD1G", FL_REAL, NL, 1, g1, NULL, LROW, GC, -1), false);
    }
    return f;
}

/* ---------------------------------------------------------------------------------------------------- */
/* The input: script and files                                                                           */

typedef struct input {
    char *script;
    size_t slen;             /* bytes of the script (a NUL inside: strlen(script) < slen) */
    size_t nfiles;
    char *name[16];
    char *text[16];
    size_t len[16];
} input;

static bool good_name(const uint8_t *s, size_t n)
{
    if (n == 0 || n > 40 || (s[0] == '.' && (n == 1 || (n == 2 && s[1] == '.'))))
        return false;
    for (size_t i = 0; i < n; i++)
        if (!(s[i] == '.' || s[i] == '_' || s[i] == '-' || (s[i] >= '0' && s[i] <= '9') ||
              (s[i] >= 'a' && s[i] <= 'z') || (s[i] >= 'A' && s[i] <= 'Z')))
            return false;
    return !(n == 8 && !memcmp(s, "fuzz.eqs", 8)) && !(n >= 3 && !memcmp(s, "out", 3));
}

static char *dup_n(const uint8_t *p, size_t n)
{
    char *s = malloc(n + 1);
    if (!s)
        abort();
    memcpy(s, p, n);
    s[n] = '\0';
    return s;
}

/* The text from start to end goes to dest (-1: the script, 0..15: file, -2: dropped, a bad file name). */
static void put_section(input *in, int dest, const uint8_t *data, size_t start, size_t end)
{
    char *t = dup_n(data + start, end - start);
    if (dest == -1) {
        in->script = t;
        in->slen = end - start;
    } else if (dest >= 0) {
        in->text[dest] = t;
        in->len[dest] = end - start;
    } else {
        free(t);
    }
}

static void split_input(const uint8_t *data, size_t size, input *in)
{
    memset(in, 0, sizeof *in);
    int dest = -1;
    size_t start = 0, p = 0;
    while (p < size) {
        size_t e = p;
        while (e < size && data[e] != '\n')
            e++;
        if (e - p >= 4 && memcmp(data + p, "%%% ", 4) == 0) {
            put_section(in, dest, data, start, p);
            dest = -2;
            if (in->nfiles < 16 && good_name(data + p + 4, e - p - 4)) {
                dest = (int)in->nfiles++;
                in->name[dest] = dup_n(data + p + 4, e - p - 4);
            }
            start = e < size ? e + 1 : size;
        }
        p = e + 1;
    }
    put_section(in, dest, data, start, size);
}

static void free_input(input *in)
{
    free(in->script);
    for (size_t i = 0; i < 16; i++) {
        free(in->name[i]);
        free(in->text[i]);
    }
}

/* Does a CONTROL or DERIVS line name a path with a '/' (a file outside the scratch directory)? */
static bool names_outside(const char *script)
{
    char *copy = strdup(script);
    if (!copy)
        abort();
    bool out = false;
    for (char *p = copy; p && !out;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        char *tok[16];
        int nt = eqmod_tokens(p, tok, 16);
        if (nt >= 2 && (!strcasecmp(tok[0], "CONTROL") || !strcasecmp(tok[0], "DERIVS")))
            for (int i = 1; i < nt; i++)
                out = out || strchr(tok[i], '/') != NULL;
        p = nl ? nl + 1 : NULL;
    }
    free(copy);
    return out;
}

static variant variant_of(const char *script)
{
    variant v = {0};
    if (strncmp(script, "#fuzz:", 6) != 0)
        return v;
    const char *e = strchr(script, '\n');
    size_t n = e ? (size_t)(e - script) : strlen(script);
    char line[256];
    snprintf(line, sizeof line, "%.*s", (int)(n < 255 ? n : 255), script);
    v.noloads = strstr(line, "noloads") != NULL;
    v.nobhh = strstr(line, "nobhh") != NULL;
    v.sparse = strstr(line, "sparse") != NULL;
    v.noqs = strstr(line, "noqs") != NULL;
    v.noload1g = strstr(line, "noload1g") != NULL;
    return v;
}

/* ---------------------------------------------------------------------------------------------------- */
/* One run of the script                                                                                 */

typedef struct run {
    eqmod_job j;
    fl_ctx ctx;
    int rc;
} run;

static char script_path[600], eq_path[600], ld_path[600];

static void run_script(run *r, const variant *v, const char *script)
{
    fuzz_ctx(&r->ctx, "eqmod");
    fl_ctx c;
    fuzz_ctx(&c, "fuzz_eqmod");
    memset(&r->j, 0, sizeof r->j);
    r->j.eq = make_eqs(&c, v);
    r->j.ld = v->noloads ? NULL : make_loads(&c, v);
    r->j.prov_eq = fl_matfile_new(&c, "eom", "eqmod", "0.1.0", 0, NULL);
    r->j.prov_ld = v->noloads ? NULL : fl_matfile_new(&c, "loads", "eqmod", "0.1.0", 0, NULL);
    if (!r->j.prov_eq || (!v->noloads && !r->j.prov_ld))
        die("provenance");
    fl_ctx_done(&c);
    r->j.eq_path = "eqs.flm";
    r->j.ld_path = v->noloads ? NULL : "loads.flm";
    r->j.script_path = script_path;
    r->rc = eqmod_run_script(&r->ctx, &r->j, script);
}

static void free_run(run *r)
{
    eqmod_job_free_inputs(&r->j);
    fl_matfile_free(r->j.eq);
    fl_matfile_free(r->j.ld);
    fl_matfile_free(r->j.prov_eq);
    fl_matfile_free(r->j.prov_ld);
    fl_ctx_done(&r->ctx);
}

/* The refusal names the script and a line of it that holds an operation (or cannot be split). */
static void check_refusal(const run *r, const char *script)
{
    fuzz_check_failure(&r->ctx, r->rc);
    if (r->rc == FL_EXIT_NOMEM)   /* the allocation cap: the allocator's message */
        return;
    size_t pl = strlen(script_path);
    const char *m = r->ctx.errmsg;
    FUZZ_CHECK(strncmp(m, script_path, pl) == 0 && m[pl] == ':');
    char *end;
    long line = strtol(m + pl + 1, &end, 10);
    FUZZ_CHECK(end != m + pl + 1 && *end == ':' && line >= 1);
    const char *p = script;
    for (long i = 1; i < line && p; i++) {
        p = strchr(p, '\n');
        p = p ? p + 1 : NULL;
    }
    FUZZ_CHECK(p != NULL);   /* the line exists */
    const char *e = strchr(p, '\n');
    char *copy = dup_n((const uint8_t *)p, e ? (size_t)(e - p) : strlen(p));
    char *tok[16];
    FUZZ_CHECK(eqmod_tokens(copy, tok, 16) != 0);   /* and is not blank or a comment */
    free(copy);
}

/* ---------------------------------------------------------------------------------------------------- */
/* The invariants of an accepted script                                                                  */

static bool in_names(const char *name, const char *const *l)
{
    for (; *l; l++)
        if (!strcmp(name, *l))
            return true;
    return false;
}

/* labels (n, may be NULL = not checked) of the rows or columns of m */
static void expect_labels(const fl_matrix *m, bool rows, size_t n, char *const *lab)
{
    char *const *have = rows ? m->row_labels : m->col_labels;
    bool ok = (rows ? m->nrows : m->ncols) == n;
    for (size_t i = 0; ok && lab && i < n; i++)
        ok = have && have[i] && !strcmp(have[i], lab[i]);
    if (!ok)
        fprintf(stderr, "fuzz_eqmod: %s is %zu x %zu: its %s do not match the %zu expected labels\n", m->name, m->nrows,
                m->ncols, rows ? "rows" : "columns", n);
    FUZZ_CHECK(ok);
}

/* labels present, not empty, unique */
static void expect_unique(size_t n, char *const *lab)
{
    FUZZ_CHECK(n == 0 || lab != NULL);
    for (size_t i = 0; i < n; i++) {
        FUZZ_CHECK(lab[i] && lab[i][0]);
        for (size_t k = 0; k < i; k++)
            FUZZ_CHECK(strcmp(lab[i], lab[k]) != 0);
    }
}

static void check_finite(const fl_matrix *m)
{
    size_t i, j;
    if (fl_matrix_find_nonfinite(m, &i, &j)) {
        fprintf(stderr, "fuzz_eqmod: %s(%zu, %zu) is not finite\n", m->name, i + 1, j + 1);
        FUZZ_CHECK(!"every value of an accepted script's result is finite");
    }
}

static void check_job(const eqmod_job *j, bool edits_nlelem)
{
    static const char *const SQ[] = {"KHH", "BHH", "MHH", "QHH", "M4", "M5", "M4QS", "M5QS", NULL};
    static const char *const RHSN[] = {"C3", "C3QS", "COORDS", NULL};
    static const char *const NLU[] = {"NLU0", "NLU1", "NLU2", NULL};
    static const char *const LSQ[] = {"LM1", "LM2", "LM3", "LM4", "LM5", "LM4QS", "LM5QS", NULL};
    static const char *const LROWS[] = {"LC3", "LC3QS", "LOADDEF", "LOAD1G", NULL};
    const fl_matrix *k = fl_matfile_find(j->eq, "KHH", NULL);
    FUZZ_CHECK(k && k->field == FL_REAL && k->nrows == k->ncols);
    size_t n = k->nrows;
    char *const *cl = k->row_labels;
    expect_unique(n, cl);
    const fl_matrix *el = fl_matfile_find(j->eq, "NLELEM", NULL), *as = fl_matfile_find(j->eq, "ASTATE", NULL);
    const fl_matrix *c3 = fl_matfile_find(j->eq, "C3", NULL);
    FUZZ_CHECK(c3 && c3->ncols >= 1);
    size_t nu = fl_matfile_find(j->eq, "NLU0", NULL) ? fl_matfile_find(j->eq, "NLU0", NULL)->nrows : 0;
    for (size_t i = 0; i < j->eq->nmats; i++) {
        const fl_matrix *m = j->eq->mats[i];
        check_finite(m);
        if (in_names(m->name, SQ)) {
            FUZZ_CHECK((m->field == FL_COMPLEX) == !strcmp(m->name, "QHH"));
            expect_labels(m, true, n, cl);
            expect_labels(m, false, n, cl);
        } else if (in_names(m->name, RHSN)) {
            expect_labels(m, true, n, cl);
            if (!strcmp(m->name, "C3"))
                FUZZ_CHECK(m->ncols == c3->ncols);
        } else if (in_names(m->name, NLU)) {
            expect_labels(m, false, n, cl);
            FUZZ_CHECK(m->nrows == nu);
        } else if (!strcmp(m->name, "NLUW")) {
            FUZZ_CHECK(m->nrows == nu);
        } else if (!strcmp(m->name, "NLELEM")) {
            FUZZ_CHECK(m->ncols == 8 && m->row_labels);
            for (size_t z = 0; z < m->nrows; z++) {   /* each element's output is a coordinate, its inputs rows of NLU0 */
                FUZZ_CHECK(m->row_labels[z] && fl_matrix_find_row(k, m->row_labels[z]) >= 0);
                /* as CONTROL writes them (a script may SET NLELEM's values: ths --td checks TYPE, NIN, U0) */
                double nin = creal(fl_matrix_get(m, z, 6)), u0 = creal(fl_matrix_get(m, z, 7));
                FUZZ_CHECK(edits_nlelem || ((nin == 1 || nin == 2) && u0 >= 0 && u0 + nin <= (double)nu));
            }
        } else if (!strcmp(m->name, "ASTATE")) {
            FUZZ_CHECK(m->nrows == m->ncols && m->nrows >= 2 * n);
            for (size_t q = 0; q < n; q++)
                FUZZ_CHECK(m->row_labels && m->row_labels[q] && !strcmp(m->row_labels[q], cl[q]));
        } else if (!strcmp(m->name, "BSTATE")) {
            FUZZ_CHECK(as && m->nrows == as->nrows);
        }
    }
    FUZZ_CHECK(!el || nu > 0);
    const fl_matrix *l1 = j->ld ? fl_matfile_find(j->ld, "LM1", NULL) : NULL;
    size_t nl = l1 ? l1->nrows : 0;
    /* the netlists' external inputs follow the coordinates and the load rows (RHS INPUT copies them) */
    for (size_t i = 0; i < j->ninputs; i++) {
        FUZZ_CHECK(j->inputs[i].name && j->inputs[i].col && j->inputs[i].n == n);
        FUZZ_CHECK(!j->inputs[i].lcol || j->inputs[i].nl == nl);
        for (size_t q = 0; q < i; q++)
            FUZZ_CHECK(strcmp(j->inputs[i].name, j->inputs[q].name) != 0);
    }
    if (!j->ld)
        return;
    FUZZ_CHECK(l1 != NULL);
    expect_unique(nl, l1->row_labels);
    for (size_t i = 0; i < j->ld->nmats; i++) {
        const fl_matrix *m = j->ld->mats[i];
        check_finite(m);
        if (in_names(m->name, LSQ)) {
            FUZZ_CHECK(m->field == FL_REAL);
            expect_labels(m, true, nl, l1->row_labels);
            expect_labels(m, false, n, cl);
        } else if (in_names(m->name, LROWS)) {
            expect_labels(m, true, nl, l1->row_labels);
            if (!strcmp(m->name, "LC3"))
                FUZZ_CHECK(m->ncols == c3->ncols);
        }
    }
}

/* ---------------------------------------------------------------------------------------------------- */
/* Bit-for-bit equality of two runs                                                                      */

static bool same_str(const char *a, const char *b) { return (!a && !b) || (a && b && !strcmp(a, b)); }

static void same_labels(char *const *a, char *const *b, size_t n)
{
    FUZZ_CHECK((a == NULL) == (b == NULL));
    for (size_t i = 0; a && i < n; i++)
        FUZZ_CHECK(same_str(a[i], b[i]));
}

static void same_file(const fl_matfile *a, const fl_matfile *b)
{
    FUZZ_CHECK((a == NULL) == (b == NULL));
    if (!a)
        return;
    FUZZ_CHECK(a->nmats == b->nmats);
    for (size_t i = 0; i < a->nmats; i++) {
        const fl_matrix *x = a->mats[i], *y = b->mats[i];
        FUZZ_CHECK(!strcmp(x->name, y->name) && x->field == y->field && x->storage == y->storage);
        FUZZ_CHECK(x->nrows == y->nrows && x->ncols == y->ncols);
        size_t ne = x->storage == FL_DENSE ? x->nrows * x->ncols : x->nnz;
        if (x->storage == FL_SPARSE) {
            FUZZ_CHECK(x->nnz == y->nnz);
            FUZZ_CHECK(!memcmp(x->colptr, y->colptr, (x->ncols + 1) * sizeof *x->colptr));
            FUZZ_CHECK(ne == 0 || !memcmp(x->rowidx, y->rowidx, ne * sizeof *x->rowidx));
        }
        if (ne)
            FUZZ_CHECK(x->field == FL_REAL ? !memcmp(x->re, y->re, ne * sizeof *x->re)
                                           : !memcmp(x->cx, y->cx, ne * sizeof *x->cx));
        same_labels(x->row_labels, y->row_labels, x->nrows);
        same_labels(x->col_labels, y->col_labels, x->ncols);
        FUZZ_CHECK(x->nattrs == y->nattrs);
        for (size_t t = 0; t < x->nattrs; t++) {
            const fl_attr *p = &x->attrs[t], *q = &y->attrs[t];
            FUZZ_CHECK(!strcmp(p->key, q->key) && p->type == q->type && p->i == q->i &&
                       !memcmp(&p->r, &q->r, sizeof p->r) && same_str(p->s, q->s));
        }
    }
}

/* ---------------------------------------------------------------------------------------------------- */

/* Does the input (script or a file) hold the word w, in any case? */
static bool mentions(const uint8_t *data, size_t size, const char *w)
{
    size_t n = strlen(w);
    for (size_t i = 0; i + n <= size; i++)
        if (strncasecmp((const char *)data + i, w, n) == 0)
            return true;
    return false;
}

static char dir[512];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    /* a tmpfs makes the writer's fsync cheap */
    if (!getenv("TMPDIR") && access("/dev/shm", W_OK) == 0)
        setenv("TMPDIR", "/dev/shm", 1);
    snprintf(dir, sizeof dir, "%s", fuzz_scratch_dir());
    snprintf(script_path, sizeof script_path, "%s/fuzz.eqs", dir);
    snprintf(eq_path, sizeof eq_path, "%s/out.eqs.flm", dir);
    snprintf(ld_path, sizeof ld_path, "%s/out.loads.flm", dir);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    input in;
    split_input(data, size, &in);
    size_t nlines = 1;
    for (const char *q = in.script; *q; q++)
        nlines += *q == '\n';
    /* at most 64 script lines: each ADDCOORD grows every n x n matrix (O(n^2)), so 340 of them (a 4 KB input)
     * cost O(n^3), 20 s under the sanitizers (99 of them 3 s); an analyst's script is a few dozen lines */
    if (strlen(in.script) != in.slen || nlines > 64 || names_outside(in.script)) {
        free_input(&in);
        return 0;
    }
    char path[700];
    for (size_t i = 0; i < in.nfiles; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, in.name[i]);
        fuzz_write_file(path, in.text[i], in.len[i]);
    }
    variant v = variant_of(in.script);
    run a;
    run_script(&a, &v, in.script);
    if (a.rc) {
        check_refusal(&a, in.script);
    } else {
        check_job(&a.j, mentions(data, size, "NLELEM"));
        run b;   /* the same script on fresh files: the same result */
        run_script(&b, &v, in.script);
        FUZZ_CHECK(b.rc == FL_EXIT_OK);
        same_file(a.j.eq, b.j.eq);
        same_file(a.j.ld, b.j.ld);
        free_run(&b);
        /* written as eqmod writes them, and read as rha and ths read them */
        fl_ctx c;
        fuzz_ctx(&c, "fuzz_eqmod");
        int r = fl_matfile_write(&c, a.j.eq, eq_path);
        if (!r && a.j.ld)
            r = fl_matfile_write(&c, a.j.ld, ld_path);
        fl_eqs *e = NULL;
        if (!r)
            r = fl_eqs_read(&c, eq_path, a.j.ld ? ld_path : NULL, FL_INTERP_LINEAR, NULL, NULL, &e);
        if (r)
            fprintf(stderr, "fuzz_eqmod: the result of an accepted script: %s\n", c.errmsg ? c.errmsg : "?");
        FUZZ_CHECK(r == FL_EXIT_OK);
        FUZZ_CHECK(e->n == fl_matfile_find(a.j.eq, "KHH", NULL)->nrows);
        fl_eqs_free(e);
        fl_ctx_done(&c);
        unlink(eq_path);
        unlink(ld_path);
    }
    free_run(&a);
    for (size_t i = 0; i < in.nfiles; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, in.name[i]);
        unlink(path);
    }
    free_input(&in);
    return 0;
}
