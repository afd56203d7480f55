/*
 * bench_rk8.c — the fused fixed-step rk8pd (src/solver/rod_rk8.c) against GSL's
 * gsl_odeiv2_step_rk8pd driven with rod_rhs, step for step (not a test).
 *
 *   ./build/bench/bench_rk8 [repetitions]
 *
 * First the bits: random segments and states (a fixed seed), 0-5 tangent columns, 1-17
 * steps, every value of the fused result compared with GSL's; any difference is
 * reported and the exit status is 1. Then the time of one segment of 10 steps for the
 * shooting's three shapes: the rod alone (9 values), the tip segment with its 5 tangent
 * columns of which F_N's and f's are still zero (54), the root segment (54). Prints
 * median microseconds over the repetitions.
 */
#include "bench_util.h"
#include "solver/rod.h"
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned long long rng = 88172645463325252ULL;
static double uniform(void) /* xorshift64: the same numbers everywhere */
{
  rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
  return 2.0 * (double)(rng >> 11) / 9007199254740992.0 - 1.0;
}

static void random_case(rod_segment *seg, int ncols, int zero_tail, double *y)
{
  memset(seg, 0, sizeof *seg);
  memset(y, 0, ROD_NSTATE * (1 + ROD_MAXCOLS) * sizeof(double));
  seg->ncols = ncols;
  seg->ell = 0.55 + 0.4 * uniform();
  for (int i = 0; i < 3; i++)
    seg->n[i] = 5 * uniform();
  size_t dim = ROD_NSTATE * (size_t)(1 + ncols);
  for (size_t i = 0; i < dim; i++)
    y[i] = uniform();
  for (int j = 0; j < ncols; j++) {
    if (j >= ncols - zero_tail) { /* a column that stays zero: no start, no forcing */
      memset(y + ROD_NSTATE * (j + 1), 0, ROD_NSTATE * sizeof(double));
      continue;
    }
    seg->dell[j] = uniform();
    for (int i = 0; i < 3; i++)
      seg->dn[j][i] = uniform();
  }
}

/* st[ncols]: GSL's step works on the dimension it was allocated for */
static int gsl_steps(gsl_odeiv2_step **st, rod_segment *seg, int steps, double *y)
{
  size_t dim = ROD_NSTATE * (size_t)(1 + seg->ncols);
  gsl_odeiv2_system sys = { rod_rhs, rod_jac, dim, seg };
  double err[ROD_NSTATE * (1 + ROD_MAXCOLS)], h = 1.0 / steps;
  int status = GSL_SUCCESS;
  for (int k = 0; k < steps && status == GSL_SUCCESS; k++)
    status = gsl_odeiv2_step_apply(st[seg->ncols], k * h, h, y, err, NULL, NULL, &sys);
  return status;
}

/* Bits: returns the number of values that differ. */
static long compare(gsl_odeiv2_step **st, long *compared)
{
  long differ = 0;
  for (int trial = 0; trial < 3000; trial++) {
    int ncols = trial % 6, steps = 1 + trial % 17, zero_tail = ncols >= 2 ? trial % 3 : 0;
    rod_segment seg;
    double y[ROD_NSTATE * (1 + ROD_MAXCOLS)], z[ROD_NSTATE * (1 + ROD_MAXCOLS)];
    random_case(&seg, ncols, zero_tail, y);
    memcpy(z, y, sizeof y);
    if (gsl_steps(st, &seg, steps, y) != GSL_SUCCESS ||
        rod_rk8pd_fixed(&seg, steps, z) != GSL_SUCCESS)
      return -1;
    for (int i = 0; i < ROD_NSTATE * (1 + ncols); i++, (*compared)++)
      if (memcmp(&y[i], &z[i], sizeof(double)) != 0) {
        if (differ++ < 5)
          printf("differ: ncols %d steps %d value %d: GSL %.17g fused %.17g\n", ncols, steps,
                 i, y[i], z[i]);
      }
  }
  return differ;
}

static double time_case(gsl_odeiv2_step **st, int fused, int ncols, int zero_tail, int reps)
{
  rod_segment seg;
  double y0[ROD_NSTATE * (1 + ROD_MAXCOLS)], y[ROD_NSTATE * (1 + ROD_MAXCOLS)];
  random_case(&seg, ncols, zero_tail, y0);
  double *t = malloc((size_t)reps * sizeof *t), median;
  for (int r = 0; r < reps; r++) {
    double t0 = bench_now();
    for (int k = 0; k < 10; k++) {
      memcpy(y, y0, sizeof y);
      if (fused)
        rod_rk8pd_fixed(&seg, 10, y);
      else
        gsl_steps(st, &seg, 10, y);
    }
    t[r] = (bench_now() - t0) / 10;
  }
  bench_sort(t, (size_t)reps);
  median = t[reps / 2];
  free(t);
  return median;
}

int main(int argc, char **argv)
{
  int reps = argc > 1 ? atoi(argv[1]) : 2001;
  if (reps < 3)
    reps = 3;
  gsl_set_error_handler_off();
  if (!rod_rk8_available()) {
    printf("this build has no fused integrator (no GNU C vector extensions)\n");
    return 0;
  }
  gsl_odeiv2_step *st[ROD_MAXCOLS + 1];
  for (int j = 0; j <= ROD_MAXCOLS; j++)
    if (!(st[j] = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, ROD_NSTATE * (size_t)(1 + j))))
      return 2;
  long compared = 0, differ = compare(st, &compared);
  printf("bits: %ld values compared, %ld differ\n\n", compared, differ);
  static const struct { const char *name; int ncols, zero_tail; } cases[] = {
    { "rod alone (9 values)", 0, 0 },
    { "tip segment, 5 columns, 2 zero (54)", 5, 2 },
    { "root segment, 5 columns (54)", 5, 0 },
  };
  printf("| %-36s | %9s | %9s | %6s |\n", "one segment of 10 steps", "GSL us", "fused us", "ratio");
  printf("|--------------------------------------|-----------|-----------|--------|\n");
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    double tg = time_case(st, 0, cases[c].ncols, cases[c].zero_tail, reps);
    double tf = time_case(st, 1, cases[c].ncols, cases[c].zero_tail, reps);
    printf("| %-36s | %9.2f | %9.2f | %5.1fx |\n", cases[c].name, 1e6 * tg, 1e6 * tf, tg / tf);
  }
  for (int j = 0; j <= ROD_MAXCOLS; j++)
    gsl_odeiv2_step_free(st[j]);
  return differ == 0 ? 0 : 1;
}
