/*
 * fl_matrix.h - the in-memory matrix: real or complex double, dense (column major) or sparse (compressed
 * column), with a name (Nastran DMAP name where one exists), optional row and column labels and typed
 * attributes. This is what the matrix file (fl_matfile.h, docs/format.md) stores, one per record.
 */
#ifndef FL_MATRIX_H
#define FL_MATRIX_H

#include <complex.h>
#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "fl_msg.h"

typedef enum fl_field { FL_REAL = 0, FL_COMPLEX = 1 } fl_field;
typedef enum fl_storage { FL_DENSE = 0, FL_SPARSE = 1 } fl_storage;
typedef enum fl_attr_type { FL_ATTR_INT = 1, FL_ATTR_REAL = 2, FL_ATTR_STR = 3 } fl_attr_type;

/* A typed attribute, e.g. MACH (real), KFREQ (real), SYMXZ (int), UNITS (string). Keys are ASCII
 * upper case by convention; at most one attribute per key in a matrix. */
typedef struct fl_attr {
    char *key;
    fl_attr_type type;
    int64_t i;      /* FL_ATTR_INT  */
    double r;       /* FL_ATTR_REAL */
    char *s;        /* FL_ATTR_STR (owned) */
} fl_attr;

typedef struct fl_matrix {
    char *name;             /* e.g. "AJJ", "QHH", "PHIG" (owned)                                    */
    fl_field field;
    fl_storage storage;
    size_t nrows, ncols;
    /* Dense: exactly one of re / cx is non-NULL, nrows*ncols elements, column major:
     *   element (i, j) is re[i + j*nrows] (0-based).
     * Sparse: colptr[ncols+1], rowidx[nnz] (row indices increasing within a column, 0-based), and
     *   re[nnz] or cx[nnz] values; nnz == colptr[ncols]. */
    double *re;
    double complex *cx;
    int64_t *colptr;
    int64_t *rowidx;
    size_t nnz;             /* sparse only: number of stored entries (capacity of rowidx/values)   */
    char **row_labels;      /* NULL, or nrows owned strings (each may be NULL = unlabelled)          */
    char **col_labels;      /* NULL, or ncols owned strings                                          */
    fl_attr *attrs;         /* nattrs attributes (owned)                                             */
    size_t nattrs;
} fl_matrix;

/* New dense matrix, all zero. NULL (and a message in ctx) on failure. */
fl_matrix *fl_matrix_new_dense(fl_ctx *ctx, const char *name, fl_field field, size_t nrows, size_t ncols);
/* New sparse matrix with room for nnz entries; colptr all zero (an empty matrix) until filled. */
fl_matrix *fl_matrix_new_sparse(fl_ctx *ctx, const char *name, fl_field field, size_t nrows, size_t ncols,
                                size_t nnz);
/* Deep copy (new name if `name` is not NULL). */
fl_matrix *fl_matrix_copy(fl_ctx *ctx, const fl_matrix *m, const char *name);
void fl_matrix_free(fl_matrix *m);

/* Rename. */
int fl_matrix_rename(fl_ctx *ctx, fl_matrix *m, const char *name);

/* Labels: printf-style; allocates the label array on first use. Index 0-based. */
int fl_matrix_set_row_label(fl_ctx *ctx, fl_matrix *m, size_t i, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
int fl_matrix_set_col_label(fl_ctx *ctx, fl_matrix *m, size_t j, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Copy all row (or column) labels from src (rows of src -> rows of dst, or columns). Sizes must agree. */
int fl_matrix_copy_row_labels(fl_ctx *ctx, fl_matrix *dst, const fl_matrix *src);
int fl_matrix_copy_col_labels(fl_ctx *ctx, fl_matrix *dst, const fl_matrix *src);
/* Index of the row/column with exactly this label, or -1. */
long fl_matrix_find_row(const fl_matrix *m, const char *label);
long fl_matrix_find_col(const fl_matrix *m, const char *label);
/* The first of n label pairs that differ where both lists are given: a and b are label arrays (row or column
 * labels, either may be NULL: nothing to compare); a NULL entry differs from a non-NULL one. -1 when they agree.
 * For checking that two matrices of a file are over the same generalized coordinates. */
long fl_labels_differ(char *const *a, char *const *b, size_t n);

/* Attributes: set replaces an existing key. get returns false when the key is absent or of another
 * type (get_real accepts an INT attribute and converts it). */
int fl_matrix_set_int(fl_ctx *ctx, fl_matrix *m, const char *key, int64_t v);
int fl_matrix_set_real(fl_ctx *ctx, fl_matrix *m, const char *key, double v);
int fl_matrix_set_str(fl_ctx *ctx, fl_matrix *m, const char *key, const char *v);
const fl_attr *fl_matrix_attr(const fl_matrix *m, const char *key);
bool fl_matrix_get_int(const fl_matrix *m, const char *key, int64_t *v);
bool fl_matrix_get_real(const fl_matrix *m, const char *key, double *v);
const char *fl_matrix_get_str(const fl_matrix *m, const char *key);
/* Copy every attribute of src to dst (replacing same keys). */
int fl_matrix_copy_attrs(fl_ctx *ctx, fl_matrix *dst, const fl_matrix *src);

/* Element access for either storage (sparse: binary search in the column; absent entries are 0). */
double complex fl_matrix_get(const fl_matrix *m, size_t i, size_t j);
/* Dense only: set element (for a real matrix the imaginary part must be 0 and is ignored). */
void fl_matrix_set(fl_matrix *m, size_t i, size_t j, double complex v);

/* First non-finite element: returns true and (i, j) if one exists. Every program calls
 * fl_matrix_check_finite before writing (docs/conventions.md: no NaN or Inf ever reaches a file). */
bool fl_matrix_find_nonfinite(const fl_matrix *m, size_t *i, size_t *j);
int fl_matrix_check_finite(fl_ctx *ctx, const fl_matrix *m);

/* Structural checks for a sparse matrix (colptr monotone, rowidx in range and increasing): used by the
 * file reader and after assembly. Returns FL_EXIT_OK or an FL_EXIT_INPUT failure naming the matrix. */
int fl_matrix_check_sparse(fl_ctx *ctx, const fl_matrix *m);

/* Dense copy of a sparse matrix (or a copy of a dense one). */
fl_matrix *fl_matrix_to_dense(fl_ctx *ctx, const fl_matrix *m);
/* Sparse copy of a dense matrix, dropping exact zeros. */
fl_matrix *fl_matrix_to_sparse(fl_ctx *ctx, const fl_matrix *m);
/* The values of m (dense or sparse) as a new column-major array *out of nrows x ncols doubles (the real parts) or
 * complex doubles; at least one element is allocated, so an empty matrix gives a valid pointer. */
int fl_matrix_copy_real(fl_ctx *ctx, const fl_matrix *m, double **out);
int fl_matrix_copy_complex(fl_ctx *ctx, const fl_matrix *m, double complex **out);

/* Bytes of the numerical payload (for messages and benchmarks). */
size_t fl_matrix_bytes(const fl_matrix *m);

#endif
