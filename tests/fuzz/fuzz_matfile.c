/*
 * fuzz_matfile.c - libFuzzer target for the matrix file reader and writer (libcommon/fl_matfile.c,
 * fl_matrix.c; docs/format.md).
 *
 * Input layout: byte 0 is a control byte, the rest is the file.
 *   bit 0: recompute every CRC-32C (the preamble's and each record's) before reading. Without it almost
 *          every mutation dies at the first checksum; with it the fuzzer reaches the field parsers.
 *   bit 1: --strict for the upstream check.
 * The file is read with fl_matfile_read and with fl_matfile_read_upstream. A file that reads is checked
 * (sizes, sparse structure, finite values, unique attribute keys), searched with a few selections,
 * written back with fl_matfile_write and read again: the second reading must equal the first field by
 * field and bit for bit, and writing it again must give the same bytes; a version-1.0 input must come
 * back byte for byte (the format has one encoding, but for an absent deck hash, see deck_hash_absent).
 */
#include "fuzz_common.h"

#include <math.h>

/* Is the deck-hash string of the HEAD record (the 7th string of its body, docs/format.md 4.1) encoded as
 * absent (length 0xFFFFFFFF)? The format allows any header string to be absent, and an absent deck hash
 * reads as "" like an empty one, which the writer then encodes as length 0: the one field with two
 * encodings of the same value. */
static bool deck_hash_absent(const uint8_t *b, size_t n)
{
    size_t pos = 20 + 12;   /* preamble, then the HEAD record's tag and length */
    for (int k = 0; k < 7; k++) {
        if (n < 4 || pos > n - 4)
            return false;
        uint64_t len = fuzz_get_le(b + pos, 4);
        if (k == 6)
            return len == 0xFFFFFFFFu;
        pos += 4 + (len == 0xFFFFFFFFu ? 0 : (size_t)len);
    }
    return false;
}

static bool str_eq(const char *a, const char *b)
{
    return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

static bool labels_eq(char **a, char **b, size_t n)
{
    if (!a || !b)
        return !a && !b;
    for (size_t i = 0; i < n; i++)
        if (!str_eq(a[i], b[i]))
            return false;
    return true;
}

static void check_matrix(const fl_matrix *m)
{
    FUZZ_CHECK(m->name && m->name[0]);
    FUZZ_CHECK(m->field == FL_REAL || m->field == FL_COMPLEX);
    size_t nv = m->storage == FL_DENSE ? m->nrows * m->ncols : m->nnz;
    FUZZ_CHECK(nv == 0 || (m->field == FL_REAL ? m->re != NULL : m->cx != NULL));
    size_t i, j;
    FUZZ_CHECK(!fl_matrix_find_nonfinite(m, &i, &j));
    if (m->storage == FL_SPARSE) {
        fl_ctx q;
        fuzz_ctx(&q, "fuzz_matfile");
        FUZZ_CHECK(fl_matrix_check_sparse(&q, m) == FL_EXIT_OK);
        fl_ctx_done(&q);
        FUZZ_CHECK(m->colptr[0] == 0 && (size_t)m->colptr[m->ncols] == m->nnz);
    }
    for (size_t a = 0; a < m->nattrs; a++) {
        FUZZ_CHECK(m->attrs[a].key && m->attrs[a].key[0]);
        FUZZ_CHECK(fl_matrix_attr(m, m->attrs[a].key) == &m->attrs[a]);   /* keys unique */
        if (m->attrs[a].type == FL_ATTR_REAL)
            FUZZ_CHECK(isfinite(m->attrs[a].r));
        if (m->attrs[a].type == FL_ATTR_STR)
            FUZZ_CHECK(m->attrs[a].s != NULL);
    }
    /* element access at the corners must stay in bounds */
    if (m->nrows && m->ncols) {
        (void)fl_matrix_get(m, 0, 0);
        (void)fl_matrix_get(m, m->nrows - 1, m->ncols - 1);
    }
}

static void check_same(const fl_matfile *a, const fl_matfile *b)
{
    FUZZ_CHECK(a->major == b->major);
    FUZZ_CHECK(str_eq(a->kind, b->kind) && str_eq(a->program, b->program) && str_eq(a->version, b->version));
    FUZZ_CHECK(str_eq(a->cmdline, b->cmdline) && str_eq(a->created, b->created));
    FUZZ_CHECK(str_eq(a->deck_path, b->deck_path) && strcmp(a->deck_hash, b->deck_hash) == 0);
    FUZZ_CHECK(a->nup == b->nup);
    for (size_t k = 0; k < a->nup; k++) {
        FUZZ_CHECK(str_eq(a->up[k].path, b->up[k].path) && str_eq(a->up[k].kind, b->up[k].kind));
        FUZZ_CHECK(strcmp(a->up[k].hash, b->up[k].hash) == 0);
    }
    FUZZ_CHECK(a->nmats == b->nmats);
    for (size_t k = 0; k < a->nmats; k++) {
        const fl_matrix *x = a->mats[k], *y = b->mats[k];
        FUZZ_CHECK(strcmp(x->name, y->name) == 0 && x->field == y->field && x->storage == y->storage);
        FUZZ_CHECK(x->nrows == y->nrows && x->ncols == y->ncols);
        size_t nv = x->storage == FL_DENSE ? x->nrows * x->ncols : x->nnz;
        if (x->storage == FL_SPARSE) {
            FUZZ_CHECK(x->nnz == y->nnz);
            FUZZ_CHECK(memcmp(x->colptr, y->colptr, (x->ncols + 1) * sizeof *x->colptr) == 0);
            FUZZ_CHECK(nv == 0 || memcmp(x->rowidx, y->rowidx, nv * sizeof *x->rowidx) == 0);
        }
        if (nv)
            FUZZ_CHECK(x->field == FL_REAL ? memcmp(x->re, y->re, nv * sizeof *x->re) == 0
                                           : memcmp(x->cx, y->cx, nv * sizeof *x->cx) == 0);
        FUZZ_CHECK(labels_eq(x->row_labels, y->row_labels, x->nrows));
        FUZZ_CHECK(labels_eq(x->col_labels, y->col_labels, x->ncols));
        FUZZ_CHECK(x->nattrs == y->nattrs);
        for (size_t q = 0; q < x->nattrs; q++) {
            const fl_attr *p = &x->attrs[q], *r = &y->attrs[q];
            FUZZ_CHECK(strcmp(p->key, r->key) == 0 && p->type == r->type);
            FUZZ_CHECK(p->type != FL_ATTR_INT || p->i == r->i);
            FUZZ_CHECK(p->type != FL_ATTR_REAL || memcmp(&p->r, &r->r, sizeof p->r) == 0);
            FUZZ_CHECK(p->type != FL_ATTR_STR || strcmp(p->s, r->s) == 0);
        }
    }
}

static uint8_t *slurp(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    FUZZ_CHECK(fp != NULL);
    fseek(fp, 0, SEEK_END);
    long len = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    uint8_t *b = malloc((size_t)len + 1);
    FUZZ_CHECK(b && fread(b, 1, (size_t)len, fp) == (size_t)len);
    fclose(fp);
    *n = (size_t)len;
    return b;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    static char in_path[600], out_path[600], out2_path[600];
    if (!in_path[0]) {
        const char *dir = fuzz_scratch_dir();
        snprintf(in_path, sizeof in_path, "%s/in.flm", dir);
        snprintf(out_path, sizeof out_path, "%s/out.flm", dir);
        snprintf(out2_path, sizeof out2_path, "%s/out2.flm", dir);
    }
    unsigned control = data[0];
    size_t n = size - 1;
    uint8_t *file = malloc(n ? n : 1);
    if (!file)
        abort();
    memcpy(file, data + 1, n);
    if (control & 1u)
        fuzz_fix_crcs(file, n);
    fuzz_write_file(in_path, file, n);
    free(file);

    fl_ctx ctx;
    fuzz_ctx(&ctx, "fuzz_matfile");
    fl_matfile *f = NULL;
    char hash[FL_HASH_HEX];
    int rc = fl_matfile_read(&ctx, in_path, &f, hash);
    if (rc) {
        fuzz_check_failure(&ctx, rc);
        FUZZ_CHECK(f == NULL);
        fl_ctx_done(&ctx);
        return 0;
    }
    FUZZ_CHECK(f->major == FL_MATFILE_MAJOR);
    for (size_t k = 0; k < f->nmats; k++)
        check_matrix(f->mats[k]);

    /* Selections, as flmat --where and programs use them. */
    static const char *sel[] = {NULL, "", "MACH=0.5", "KFREQ=0.1,MACH=0.8", "UNITS=SI", "X=1e400", "=", "A=1,"};
    for (size_t s = 0; s < sizeof sel / sizeof *sel; s++) {
        fl_ctx q;
        fuzz_ctx(&q, "fuzz_matfile");
        int ok = fl_matfile_check_select(&q, sel[s]);
        long at = fl_matfile_find_index(f, f->nmats ? f->mats[0]->name : "QHH", sel[s], 0);
        FUZZ_CHECK(at >= -1 && at < (long)f->nmats);
        (void)ok;
        fl_ctx_done(&q);
    }

    /* The upstream check, as a downstream program makes it. */
    {
        fl_ctx u;
        fuzz_ctx(&u, "fuzz_matfile");
        u.strict = (control & 2u) != 0;
        fl_matfile *into = fl_matfile_new(&u, "test", "fuzz", "0", 0, NULL);
        FUZZ_CHECK(into != NULL);
        fl_matfile *up = NULL;
        int r = fl_matfile_read_upstream(&u, in_path, (control & 4u) ? "eom" : NULL,
                                         "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef", into,
                                         &up);
        if (r)
            fuzz_check_failure(&u, r);
        else
            FUZZ_CHECK(into->nup == 1 && strcmp(into->up[0].hash, hash) == 0);
        fl_matfile_free(up);
        fl_matfile_free(into);
        fl_ctx_done(&u);
    }

    /* Round trip: write, read back, compare; write again, same bytes. */
    rc = fl_matfile_write(&ctx, f, out_path);
    FUZZ_CHECK(rc == FL_EXIT_OK);
    fl_matfile *g = NULL;
    char hash2[FL_HASH_HEX];
    rc = fl_matfile_read(&ctx, out_path, &g, hash2);
    FUZZ_CHECK(rc == FL_EXIT_OK);
    check_same(f, g);
    rc = fl_matfile_write(&ctx, g, out2_path);
    FUZZ_CHECK(rc == FL_EXIT_OK);
    size_t n1, n2;
    uint8_t *b1 = slurp(out_path, &n1), *b2 = slurp(out2_path, &n2);
    FUZZ_CHECK(n1 == n2 && memcmp(b1, b2, n1) == 0);
    /* A file this writer produced from a version-1.0 reading has one encoding: the input itself, when it
     * was a 1.0 file, must come back byte for byte. */
    if (f->minor == FL_MATFILE_MINOR) {
        size_t n0;
        uint8_t *b0 = slurp(in_path, &n0);
        FUZZ_CHECK((n0 == n1 && memcmp(b0, b1, n0) == 0) || deck_hash_absent(b0, n0));
        free(b0);
    }
    free(b1);
    free(b2);
    fl_matfile_free(g);
    fl_matfile_free(f);
    fl_ctx_done(&ctx);
    return 0;
}
