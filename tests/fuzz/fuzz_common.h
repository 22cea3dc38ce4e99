/*
 * fuzz_common.h - helpers shared by the libFuzzer targets in tests/fuzz (built by tests/fuzz/run-fuzz.sh
 * with clang-14 -fsanitize=fuzzer,address,undefined; see docs/robustness.md).
 *
 * A target must never report a finding for correct behaviour: rejecting a hostile input with an
 * FL_EXIT_INPUT message is the expected outcome. A finding is a sanitizer report, a crash, a hang, an
 * out-of-memory, or a broken invariant checked here with FUZZ_CHECK (which aborts, so libFuzzer saves the
 * input as a crash artifact).
 */
#ifndef FUZZ_COMMON_H
#define FUZZ_COMMON_H

#include <dirent.h>
#include <stdbool.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "fl.h"

/* An invariant of the code under test; failing it is a bug, reported with its text. */
#define FUZZ_CHECK(cond)                                                                              \
    do {                                                                                              \
        if (!(cond)) {                                                                                \
            fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #cond);         \
            abort();                                                                                  \
        }                                                                                             \
    } while (0)

static char fuzz_dir[512];

/* Remove the scratch directory and its files (it holds no subdirectories) at a normal exit. */
static inline void fuzz_remove_scratch(void)
{
    DIR *d = opendir(fuzz_dir);
    if (d) {
        struct dirent *e;
        char p[1024];
        while ((e = readdir(d)))
            if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
                snprintf(p, sizeof p, "%s/%s", fuzz_dir, e->d_name);
                unlink(p);
            }
        closedir(d);
    }
    rmdir(fuzz_dir);
}

/* A private scratch directory for the process (created once, under $TMPDIR or /tmp, removed at exit);
 * the fuzzer is single-threaded, and each process has its own, so parallel fuzzers never share files. */
static inline const char *fuzz_scratch_dir(void)
{
    if (!fuzz_dir[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(fuzz_dir, sizeof fuzz_dir, "%s/flfuzz.XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(fuzz_dir)) {
            perror("fuzz: mkdtemp");
            abort();
        }
        atexit(fuzz_remove_scratch);
    }
    return fuzz_dir;
}

/* Write n bytes to `path` (replacing it); aborts on failure (a broken harness, not a finding). */
static inline void fuzz_write_file(const char *path, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    if (!fp || (n && fwrite(data, 1, n, fp) != n) || fclose(fp) != 0) {
        fprintf(stderr, "fuzz: cannot write %s: %s\n", path, strerror(errno));
        abort();
    }
}

/* A context that records messages without printing them (libFuzzer's output stays readable). */
static inline void fuzz_ctx(fl_ctx *ctx, const char *prog)
{
    fl_ctx_init(ctx, prog);
    ctx->log = NULL;
}

/* A failure must be a documented exit code and carry a message. */
static inline void fuzz_check_failure(const fl_ctx *ctx, int rc)
{
    FUZZ_CHECK(rc > FL_EXIT_OK && rc <= FL_EXIT_INTERNAL);
    FUZZ_CHECK(rc != FL_EXIT_INTERNAL);     /* hostile input is the user's problem, never "a bug" */
    FUZZ_CHECK(ctx->errmsg != NULL && ctx->errmsg[0] != '\0');
    if (getenv("FUZZ_DEBUG"))   /* FUZZ_DEBUG=1: print the refusals (how deep do the seeds get?) */
        fprintf(stderr, "refused (exit %d): %s\n", rc, ctx->errmsg);
}

/* The input as a deck read from memory (fl_deck_read_string, file name "deck.bdf"), for the targets of the
 * programs' card readers. NULL when the input mentions INCLUDE (the deck reader and its INCLUDE handling are
 * fuzz_deck's; a card reader must not open files) or when the deck reader refuses it (checked to be a
 * documented refusal). Free with fl_deck_free. */
static inline fl_deck *fuzz_deck_from_input(const uint8_t *data, size_t size, const char *prog)
{
    for (size_t i = 0; i + 7 <= size; i++)
        if (strncasecmp((const char *)data + i, "INCLUDE", 7) == 0)
            return NULL;
    char *text = malloc(size + 1);
    if (!text)
        abort();
    memcpy(text, data, size);
    text[size] = '\0';
    fl_ctx ctx;
    fuzz_ctx(&ctx, prog);
    fl_deck *d = NULL;
    int rc = fl_deck_read_string(&ctx, "deck.bdf", text, &d);
    free(text);
    if (rc) {
        fuzz_check_failure(&ctx, rc);
        d = NULL;
    }
    fl_ctx_done(&ctx);
    return d;
}

/* The deck's shared model (fl_model_read: GRID, CORD*, ...), NULL when refused (checked). */
static inline fl_model *fuzz_model_of(const fl_deck *d, const char *prog)
{
    fl_ctx ctx;
    fuzz_ctx(&ctx, prog);
    fl_model *m = NULL;
    int rc = fl_model_read(&ctx, d, &m);
    if (rc) {
        fuzz_check_failure(&ctx, rc);
        m = NULL;
    }
    fl_ctx_done(&ctx);
    return m;
}

/* The usual body of a card-reader target: the input as a deck, its shared model, then with_model(deck,
 * model) when the model is accepted and with_deck(deck) in any case (either may be NULL). */
static inline int fuzz_run_deck(const uint8_t *data, size_t size, const char *prog,
                                void (*with_model)(const fl_deck *, const fl_model *), void (*with_deck)(const fl_deck *))
{
    fl_deck *d = fuzz_deck_from_input(data, size, prog);
    if (!d)
        return 0;
    fl_model *m = fuzz_model_of(d, prog);
    if (m && with_model)
        with_model(d, m);
    fl_model_free(m);
    if (with_deck)
        with_deck(d);
    fl_deck_free(d);
    return 0;
}

/* ---- matrix files (docs/format.md) ---------------------------------------------------------------- */

/* Little-endian integer of n bytes at b. */
static inline uint64_t fuzz_get_le(const uint8_t *b, int n)
{
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; i--)
        v = v << 8 | b[i];
    return v;
}

static inline void fuzz_put_le32(uint8_t *b, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        b[i] = (uint8_t)(v >> (8 * i));
}

/* Recompute the checksums of a matrix file image in place (docs/format.md sections 3 and 4): the preamble's,
 * then each record's as far as the record lengths lead. Almost every mutation of a file dies at its CRC-32C;
 * with this the fuzzer reaches the field parsers and what the programs do with the matrices. */
static inline void fuzz_fix_crcs(uint8_t *b, size_t n)
{
    if (n < 20)
        return;
    fuzz_put_le32(b + 16, fl_crc32c(0, b, 16));
    size_t pos = 20;
    while (n - pos >= 16) {
        uint64_t blen = fuzz_get_le(b + pos + 4, 8);
        if (blen > n - pos - 16)
            break;
        size_t rlen = 12 + (size_t)blen;
        fuzz_put_le32(b + pos + rlen, fl_crc32c(0, b + pos, rlen));
        pos += rlen + 4;
    }
}

/* The magic number that starts every matrix file (docs/format.md 3). */
static const uint8_t fuzz_flm_magic[8] = {0x89, 'F', 'L', 'M', '\r', '\n', 0x1a, '\n'};

/*
 * The input of the upstream-file targets (fuzz_upstream_eqs.c, fuzz_upstream_modal.c): a control byte, then
 * one matrix file, optionally followed by a second one: the second file starts at the first occurrence of the
 * 8-byte magic number after the first byte of the first file (so a seed is `printf '\001'; cat A.flm B.flm`).
 * With bit 0 of the control byte set, the checksums of both are recomputed (fuzz_fix_crcs). The files are
 * written to path[0] and path[1] in the scratch directory ("a.flm", "b.flm"); *second is false when there is
 * no second file (path[1] is then not written). Returns the control byte, or -1 for an empty input.
 */
static inline int fuzz_upstream_files(const uint8_t *data, size_t size, const char *path[2], bool *second)
{
    static char p[2][600];
    if (!p[0][0]) {
        const char *dir = fuzz_scratch_dir();
        snprintf(p[0], sizeof p[0], "%s/a.flm", dir);
        snprintf(p[1], sizeof p[1], "%s/b.flm", dir);
    }
    path[0] = p[0];
    path[1] = p[1];
    if (size < 1)
        return -1;
    unsigned control = data[0];
    const uint8_t *f = data + 1;
    size_t n = size - 1, n1 = n;
    for (size_t i = 1; i + 8 <= n; i++)
        if (memcmp(f + i, fuzz_flm_magic, 8) == 0) {
            n1 = i;
            break;
        }
    *second = n1 < n;
    uint8_t *copy = malloc(n ? n : 1);
    if (!copy)
        abort();
    memcpy(copy, f, n);
    if (control & 1u) {
        fuzz_fix_crcs(copy, n1);
        fuzz_fix_crcs(copy + n1, n - n1);
    }
    fuzz_write_file(p[0], copy, n1);
    if (*second)
        fuzz_write_file(p[1], copy + n1, n - n1);
    free(copy);
    return (int)control;
}

#endif
