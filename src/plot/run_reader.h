/*
 * run_reader.h — private to src/plot: a finished run directory read back, summary.json
 * plus each case's steps.csv / path.csv, through the bounded readers of io/read.h.
 */
#ifndef BRISTLE_PLOT_RUN_READER_H
#define BRISTLE_PLOT_RUN_READER_H

#include "io/read.h"

/* ---- a run directory ---- */

typedef struct {
  char name[256];
  double mu_s, mu_k, lay_angle, lbar, p_max;
  double hysteresis, work_load, work_friction;
  double scale_length, scale_force; /* L and EI/L^2 in the run's units (NaN if absent) */
  int failed;
  char message[512];
  io_csv steps, path;
  int have_steps, have_path;
} plot_case;

typedef struct {
  char dir[4096];
  char title[512];
  char unit_length[32], unit_force[32], unit_energy[32];
  plot_case *cases;
  size_t ncases;
} plot_run;

enum { PLOT_NEED_STEPS = 1, PLOT_NEED_PATH = 2 };

/* Read DIR/summary.json and, per `need`, each case's CSV files. 0 or nonzero + err. */
int plot_run_load(const char *dir, int need, plot_run *run, size_t errlen, char *err);
void plot_run_free(plot_run *run);

#endif
