/*
 * io.h — private: small writers for the run outputs.
 *
 *   io_json: a streaming JSON writer that refuses non-finite numbers (it writes
 *            null and remembers, so the caller can fail instead of lying);
 *   io_file: files written to "path.tmp" and renamed into place on success, so no
 *            reader ever sees a half-written file;
 *   io_mkdir_p: create a directory and its parents; io_copy_tree: cp -r (hard links);
 *   io_outdir: a whole output directory written as OUT.tmp-XXXXXX beside OUT and
 *              renamed into place when complete (outdir.c).
 */
#ifndef BRISTLE_IO_H
#define BRISTLE_IO_H

#include <stdio.h>

typedef struct {
  FILE *fp;
  int depth;
  int first[32];  /* no element written yet at this depth */
  int nonfinite;  /* a NaN or Inf was asked for */
  int pretty;
} io_json;

void io_json_init(io_json *j, FILE *fp, int pretty);
void io_json_begin_object(io_json *j, const char *key);
void io_json_end_object(io_json *j);
void io_json_begin_array(io_json *j, const char *key);
void io_json_end_array(io_json *j);
/* key may be NULL inside arrays */
void io_json_number(io_json *j, const char *key, double v);
void io_json_int(io_json *j, const char *key, long v);
/* v with a fixed number of decimals ("%.*f"; times in logs) */
void io_json_fixed(io_json *j, const char *key, double v, int decimals);
void io_json_bool(io_json *j, const char *key, int v);
void io_json_string(io_json *j, const char *key, const char *s);
void io_json_null(io_json *j, const char *key);
void io_json_finish(io_json *j); /* newline at the end */

typedef struct {
  FILE *fp;
  char path[4096];
  char tmp[4112];
} io_file;

/* Open "path.tmp" for writing. Returns 0 or errno. */
int io_file_open(io_file *f, const char *path);
/* Close and rename into place; on any error the temporary is removed. Returns 0 or errno. */
int io_file_commit(io_file *f);
/* Close and remove the temporary. */
void io_file_abort(io_file *f);

/* mkdir -p. Returns 0 or errno. */
int io_mkdir_p(const char *path);

/* cp -r of a directory tree into dst (created; its parent must exist). Files are hard
 * links where the file system allows (run outputs are never modified in place, only
 * replaced), else copies; symbolic links are refused. Returns 0 or the first errno, with
 * msg naming the file. */
int io_copy_tree(const char *src, const char *dst, char *msg, size_t msglen);

/* rm -rf: remove a file or a directory tree (symbolic links are removed, never followed).
 * Returns 0 (also when path does not exist) or the first errno. */
int io_remove_tree(const char *path);

/*
 * A run's output directory, never seen half-written:
 *
 *   io_outdir_begin: refuse an existing OUT (unless force, or OUT is an empty directory),
 *                    create OUT's parent (mkdir -p) and the temporary OUT.tmp-XXXXXX in it
 *                    (mkdtemp, then the permissions a mkdir would give);
 *   write everything into o.tmp;
 *   io_outdir_commit: rename o.tmp to OUT; with force, an existing OUT is swapped out
 *                     (renameat2 RENAME_EXCHANGE, else renamed to OUT.old-XXXXXX first)
 *                     and removed only once the new one is in place;
 *   io_outdir_abort:  remove o.tmp and everything in it.
 *
 * begin and commit return 0, or an errno with msg saying what failed (naming OUT).
 */
typedef struct {
  char target[4096]; /* OUT without trailing slashes */
  char tmp[4200];    /* OUT.tmp-XXXXXX while writing, "" after commit/abort */
  int force;
} io_outdir;

int io_outdir_begin(io_outdir *o, const char *target, int force, char *msg, size_t msglen);
int io_outdir_commit(io_outdir *o, char *msg, size_t msglen);
void io_outdir_abort(io_outdir *o);

#endif
