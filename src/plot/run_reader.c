/*
 * run_reader.c — the run-directory loader (run_reader.h). Every failure is a message
 * naming FILE:LINE, never a crash.
 */
#include "plot/run_reader.h"
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void plot_run_free(plot_run *run)
{
  if (!run)
    return;
  for (size_t i = 0; i < run->ncases; i++) {
    io_csv_free(&run->cases[i].steps);
    io_csv_free(&run->cases[i].path);
  }
  free(run->cases);
  memset(run, 0, sizeof *run);
}

/* a case name must be one path component */
static int safe_name(const char *s)
{
  if (!*s || strcmp(s, ".") == 0 || strcmp(s, "..") == 0)
    return 0;
  for (; *s; s++)
    if (*s == '/' || *s == '\\')
      return 0;
  return 1;
}

int plot_run_load(const char *dir, int need, plot_run *run, size_t errlen, char *err)
{
  memset(run, 0, sizeof *run);
  struct stat st;
  if (!dir || !*dir)
    return io_err(errlen, err, "no run directory given");
  if (stat(dir, &st) != 0)
    return io_err(errlen, err, "run directory %s: %s (make one with: bristle run SCENE -o %s)", dir,
                   strerror(errno), dir);
  if (!S_ISDIR(st.st_mode))
    return io_err(errlen, err, "%s is not a directory (expected a run directory from bristle run)", dir);
  snprintf(run->dir, sizeof run->dir, "%s", dir);
  char path[4400];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  io_jdoc js;
  if (io_jdoc_read(path, &js, errlen, err)) {
    if (stat(path, &st) != 0)
      io_err(errlen, err, "%s: missing (not a finished run directory? bristle run writes it last)",
              path);
    return 1;
  }
  size_t root = 0;
  if (js.nodes[root].type != IO_J_OBJECT) {
    io_jdoc_free(&js);
    return io_err(errlen, err, "%s:1: expected a JSON object", path);
  }
  snprintf(run->title, sizeof run->title, "%s", io_jdoc_string(&js, io_jdoc_get(&js, root, "title"), ""));
  size_t units = io_jdoc_get(&js, root, "units");
  snprintf(run->unit_length, sizeof run->unit_length, "%s",
           io_jdoc_string(&js, io_jdoc_get(&js, units, "length"), ""));
  snprintf(run->unit_force, sizeof run->unit_force, "%s",
           io_jdoc_string(&js, io_jdoc_get(&js, units, "force"), ""));
  snprintf(run->unit_energy, sizeof run->unit_energy, "%s",
           io_jdoc_string(&js, io_jdoc_get(&js, units, "energy"), ""));
  size_t cases = io_jdoc_get(&js, root, "cases");
  if (cases == IO_J_NONE || js.nodes[cases].type != IO_J_ARRAY) {
    io_jdoc_free(&js);
    return io_err(errlen, err, "%s: no \"cases\" array", path);
  }
  size_t n = io_jdoc_count(&js, cases);
  if (n == 0) {
    io_jdoc_free(&js);
    return io_err(errlen, err, "%s: \"cases\" is empty: nothing to plot", path);
  }
  if (n > 100000) {
    io_jdoc_free(&js);
    return io_err(errlen, err, "%s: %zu cases (at most 100000)", path, n);
  }
  run->cases = calloc(n, sizeof *run->cases);
  if (!run->cases) {
    io_jdoc_free(&js);
    return io_err(errlen, err, "out of memory");
  }
  size_t k = 0;
  for (size_t c = js.nodes[cases].first; c != IO_J_NONE; c = js.nodes[c].next, k++) {
    plot_case *pc = &run->cases[k];
    run->ncases = k + 1;
    const char *name = io_jdoc_string(&js, io_jdoc_get(&js, c, "name"), NULL);
    if (!name || !safe_name(name) || strlen(name) >= sizeof pc->name) {
      io_jdoc_free(&js);
      plot_run_free(run);
      return io_err(errlen, err, "%s: case %zu: missing or unusable \"name\"", path, k + 1);
    }
    snprintf(pc->name, sizeof pc->name, "%s", name);
    pc->mu_s = io_jdoc_number(&js, io_jdoc_get(&js, c, "mu_s"), NAN);
    pc->mu_k = io_jdoc_number(&js, io_jdoc_get(&js, c, "mu_k"), NAN);
    pc->lay_angle = io_jdoc_number(&js, io_jdoc_get(&js, c, "lay_angle"), NAN);
    pc->lbar = io_jdoc_number(&js, io_jdoc_get(&js, c, "lbar"), NAN);
    pc->p_max = io_jdoc_number(&js, io_jdoc_get(&js, c, "p_max"), NAN);
    pc->hysteresis = io_jdoc_number(&js, io_jdoc_get(&js, c, "hysteresis"), NAN);
    pc->work_load = io_jdoc_number(&js, io_jdoc_get(&js, c, "work_load"), NAN);
    pc->work_friction = io_jdoc_number(&js, io_jdoc_get(&js, c, "work_friction"), NAN);
    size_t scales = io_jdoc_get(&js, c, "scales");
    pc->scale_length = io_jdoc_number(&js, io_jdoc_get(&js, scales, "length"), NAN);
    pc->scale_force = io_jdoc_number(&js, io_jdoc_get(&js, scales, "force"), NAN);
    pc->failed = io_jdoc_number(&js, io_jdoc_get(&js, c, "failed"), 0) != 0;
    snprintf(pc->message, sizeof pc->message, "%s",
             io_jdoc_string(&js, io_jdoc_get(&js, c, "message"), ""));
  }
  io_jdoc_free(&js);
  for (size_t i = 0; i < run->ncases; i++) {
    plot_case *pc = &run->cases[i];
    if (need & PLOT_NEED_STEPS) {
      snprintf(path, sizeof path, "%s/%s/steps.csv", dir, pc->name);
      if (io_csv_read(path, &pc->steps, errlen, err)) {
        plot_run_free(run);
        return 1;
      }
      pc->have_steps = 1;
    }
    if (need & PLOT_NEED_PATH) {
      snprintf(path, sizeof path, "%s/%s/path.csv", dir, pc->name);
      if (io_csv_read(path, &pc->path, errlen, err)) {
        plot_run_free(run);
        return 1;
      }
      pc->have_path = 1;
    }
  }
  return 0;
}
