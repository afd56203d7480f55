/*
 * read.h — private: bounded readers for the files a run directory holds, used by
 * `bristle plot` (src/plot/run_reader.c) and `bristle merge` (src/cli/cmd_merge.c).
 *
 *   io_csv:  a header row and rows of cells kept as strings; numbers are converted on
 *            request, so text columns (phase, state, kind) cost nothing; every error
 *            names FILE:LINE and the column.
 *   io_jdoc: a small JSON DOM (nodes in one array, strings in one pool), depth-limited.
 *
 * Nothing here crashes or reads without bound on malformed input: files are capped at
 * IO_READ_MAX_FILE bytes, CSV lines at IO_CSV_MAX_LINE, columns at IO_CSV_MAX_COLS,
 * JSON nesting at IO_JDOC_MAX_DEPTH.
 */
#ifndef BRISTLE_IO_READ_H
#define BRISTLE_IO_READ_H
#include <stddef.h>
#include "io/io.h"

/* vsnprintf into err (when err and errlen), returning 1: `return io_err(...)` reports a
 * failure in one line. */
int io_err(size_t errlen, char *err, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#define IO_READ_MAX_FILE ((size_t)256 << 20)
#define IO_CSV_MAX_LINE ((size_t)1 << 16)
#define IO_CSV_MAX_COLS 256
#define IO_JDOC_MAX_DEPTH 64

typedef struct {
  char name[512];     /* file name for messages */
  size_t ncols, nrows;
  char *pool;         /* every cell, NUL-terminated */
  size_t *cell;       /* [(nrows + 1) * ncols] offsets into pool; row 0 = header */
  size_t *line;       /* [nrows + 1] line number of each row */
} io_csv;

/* Parse text (len bytes) named `name`. 0 on success; nonzero with err filled. */
int io_csv_parse(const char *name, const char *text, size_t len, io_csv *csv, size_t errlen,
                   char *err);
int io_csv_read(const char *path, io_csv *csv, size_t errlen, char *err);
void io_csv_free(io_csv *csv);
/* column index, or -1 */
int io_csv_col(const io_csv *csv, const char *name);
/* cell text of data row r (0-based) */
const char *io_csv_cell(const io_csv *csv, size_t row, int col);
/* The column as finite numbers into out[nrows]. 0, or nonzero with "FILE:LINE: column
   'name': 'text' is not a finite number" (or "no column 'name'"). */
int io_csv_numbers(const io_csv *csv, const char *name, double *out, size_t errlen, char *err);

typedef enum { IO_J_NULL, IO_J_BOOL, IO_J_NUMBER, IO_J_STRING, IO_J_ARRAY, IO_J_OBJECT } io_jdoc_type;

#define IO_J_NONE ((size_t)-1)

typedef struct {
  io_jdoc_type type;
  double num;         /* number, bool */
  size_t str;         /* string: offset in pool */
  size_t key;         /* member of an object: key offset in pool, else IO_J_NONE */
  size_t first;       /* array/object: first child or IO_J_NONE */
  size_t next;        /* next sibling or IO_J_NONE */
  size_t count;       /* array/object: children */
} io_jdoc_node;

typedef struct {
  io_jdoc_node *nodes;
  size_t n, cap;
  char *pool;
  size_t pool_n, pool_cap;
} io_jdoc;

int io_jdoc_parse(const char *name, const char *text, size_t len, io_jdoc *js, size_t errlen,
                    char *err);
int io_jdoc_read(const char *path, io_jdoc *js, size_t errlen, char *err);
void io_jdoc_free(io_jdoc *js);
/* member `key` of object node `obj`, or IO_J_NONE */
size_t io_jdoc_get(const io_jdoc *js, size_t obj, const char *key);
/* the k-th element of an array (or member of an object), or IO_J_NONE */
size_t io_jdoc_at(const io_jdoc *js, size_t arr, size_t k);
size_t io_jdoc_count(const io_jdoc *js, size_t node);
/* number (or bool) value, else dflt (null -> dflt) */
double io_jdoc_number(const io_jdoc *js, size_t node, double dflt);
/* string value, else dflt */
const char *io_jdoc_string(const io_jdoc *js, size_t node, const char *dflt);

/* Write node (and everything under it) with the streaming writer, as member `key` (NULL
 * inside arrays): a document read back and written again is the text io_json wrote. */
void io_jdoc_write(const io_jdoc *js, size_t node, const char *key, io_json *j);

#endif
