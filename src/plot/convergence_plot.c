/*
 * convergence_plot.c — what the solver did per load increment (steps.csv): Newton
 * iterations, wall time and the final residual (log axis) against the load, three
 * panels sharing the load axis. Loading filled, unloading open; increments that had to
 * be split (halvings > 0) and failed cases in red.
 */
#include "plot/plot_kinds.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const bristle_rgb RED = { 0.80, 0.08, 0.08 };

bristle_figure *plot_convergence_figure(const plot_run *run, const bristle_plot_options *opt,
                                        size_t errlen, char *err)
{
  bristle_figure *fig = bristle_figure_alloc(opt->width_pt, opt->height_pt * 1.6, 3);
  if (!fig) {
    plot_err(errlen, err, "bad figure size %g x %g pt", opt->width_pt, opt->height_pt * 1.6);
    return NULL;
  }
  char title[1024];
  plot_title_markup(run->title, sizeof title, title);
  bristle_figure_title(fig, title);
  bristle_figure_share_x(fig, 1);
  for (int p = 0; p < 3; p++)
    bristle_figure_axis(fig, p, 'x', "`P`", run->unit_force, BRISTLE_AXIS_LINEAR);
  bristle_figure_axis(fig, 0, 'y', "iterations", "", BRISTLE_AXIS_LINEAR);
  bristle_figure_axis(fig, 1, 'y', "time per increment", "s", BRISTLE_AXIS_LINEAR);
  bristle_figure_axis(fig, 2, 'y', "residual", "", BRISTLE_AXIS_LOG);
  bristle_figure_include(fig, 0, 'y', 0);
  bristle_figure_include(fig, 1, 'y', 0);
  bristle_figure_include(fig, 0, 'x', 0);
  int any_split = 0, any_down = 0, nfailed = 0;
  char failnote[600] = "";
  int status = BRISTLE_OK;
  for (size_t i = 0; i < run->ncases && status == BRISTLE_OK; i++) {
    const plot_case *c = &run->cases[i];
    const char *names[] = { "P", "iterations", "time_s", "residual", "halvings", NULL };
    double *col[5];
    if (plot_columns(&c->steps, names, col, errlen, err)) {
      bristle_figure_free(fig);
      return NULL;
    }
    size_t n = c->steps.nrows;
    int pcol = io_csv_col(&c->steps, "phase");
    /* split into loading / unloading series (NaN where the other phase is) */
    double *yu[3], *yd[3], *rx = malloc((n + 1) * sizeof *rx), *ry = malloc((n + 1) * sizeof *ry);
    double *sx = malloc((3 * n + 1) * sizeof *sx), *sy = malloc((3 * n + 1) * sizeof *sy);
    int ok = rx && ry && sx && sy;
    for (int q = 0; q < 3; q++) {
      yu[q] = malloc((n + 1) * sizeof **yu);
      yd[q] = malloc((n + 1) * sizeof **yd);
      ok = ok && yu[q] && yd[q];
    }
    if (!ok) {
      plot_err(errlen, err, "out of memory");
      status = BRISTLE_ENOMEM;
    }
    bristle_plot_style up, down, red;
    plot_case_style(i, &up);
    up.line_width = 0;
    up.marker = BRISTLE_MARKER_CIRCLE;
    up.marker_size = run->ncases > 1 ? 3.0 : 3.4;
    down = up;
    down.marker_open = 1;
    /* the residual goes on a log axis: exact zeros (the unloaded start) are not drawn,
       a negative one is a broken file (a residual is a norm) */
    for (size_t k = 0; ok && k < n && status == BRISTLE_OK; k++)
      if (col[3][k] < 0) {
        plot_err(errlen, err, "%s:%zu: column 'residual': %g is negative (a residual is a norm >= 0; "
                 "the log axis cannot show it)", c->steps.name, c->steps.line[k + 1], col[3][k]);
        status = BRISTLE_EINVAL;
      }
    for (size_t k = 0; ok && k < n && status == BRISTLE_OK; k++) {
      int is_down = pcol >= 0 && strcmp(io_csv_cell(&c->steps, k, pcol), "down") == 0;
      any_down |= is_down;
      double v[3] = { col[1][k], col[2][k], col[3][k] > 0 ? col[3][k] : NAN };
      for (int q = 0; q < 3; q++) {
        yu[q][k] = is_down ? NAN : v[q];
        yd[q][k] = is_down ? v[q] : NAN;
      }
    }
    for (int q = 0; ok && q < 3 && status == BRISTLE_OK; q++) {
      char label[512] = "";
      if (q == 1 && run->ncases > 1)
        plot_case_label(c->name, sizeof label, label);
      up.label = label;
      status = bristle_figure_line(fig, q, col[0], yu[q], n, &up);
      down.label = NULL;
      if (status == BRISTLE_OK)
        status = bristle_figure_line(fig, q, col[0], yd[q], n, &down);
      /* split increments: a red cross on top */
      size_t m = 0;
      for (size_t k = 0; k < n; k++) {
        double v = q == 0 ? col[1][k] : q == 1 ? col[2][k] : col[3][k];
        if (col[4][k] > 0 && (q < 2 || v > 0)) {
          rx[m] = col[0][k];
          ry[m] = v;
          m++;
        }
      }
      if (m && status == BRISTLE_OK) {
        any_split = 1;
        bristle_plot_style_default(0, &red);
        red.color = RED;
        red.line_width = 0;
        red.marker = BRISTLE_MARKER_CROSS;
        red.marker_size = 5;
        status = bristle_figure_line(fig, q, rx, ry, m, &red);
      }
    }
    if (c->failed && status == BRISTLE_OK) {
      nfailed++;
      /* the last converged increment of a failed case: a red ring on every panel */
      if (n) {
        bristle_plot_style_default(0, &red);
        red.color = RED;
        red.line_width = 0;
        red.marker = BRISTLE_MARKER_CIRCLE;
        red.marker_open = 1;
        red.marker_size = 7;
        double last[3] = { col[1][n - 1], col[2][n - 1], col[3][n - 1] > 0 ? col[3][n - 1] : NAN };
        for (int q = 0; q < 3 && status == BRISTLE_OK; q++)
          status = bristle_figure_line(fig, q, &col[0][n - 1], &last[q], 1, &red);
      }
      if (nfailed <= 2) {
        char esc[700], nm[300];
        plot_escape(c->message[0] ? c->message : "no message", sizeof esc, esc);
        plot_escape(c->name, sizeof nm, nm);
        size_t l = strlen(failnote);
        snprintf(failnote + l, sizeof failnote - l, "%sFAILED %.60s: %.160s", l ? "; " : "", nm, esc);
      }
    }
    free(rx), free(ry), free(sx), free(sy);
    for (int q = 0; q < 3; q++)
      free(yu[q]), free(yd[q]);
    plot_columns_free(col, 5);
    if (status != BRISTLE_OK && !err[0])
      plot_err(errlen, err, "%s", bristle_figure_error(fig));
  }
  if (status != BRISTLE_OK) {
    bristle_figure_free(fig);
    return NULL;
  }
  /* the key: loading / unloading / split, in black */
  bristle_plot_style k;
  bristle_plot_style_default(6, &k);
  k.line_width = 0;
  k.marker = BRISTLE_MARKER_CIRCLE;
  k.marker_size = 3.4;
  k.label = "loading";
  bristle_figure_line(fig, 1, NULL, NULL, 0, &k);
  if (any_down) {
    k.marker_open = 1;
    k.label = "unloading";
    bristle_figure_line(fig, 1, NULL, NULL, 0, &k);
  }
  if (any_split) {
    k.marker_open = 0;
    k.color = RED;
    k.marker = BRISTLE_MARKER_CROSS;
    k.marker_size = 5;
    k.label = "increment split (a solve failed)";
    bristle_figure_line(fig, 1, NULL, NULL, 0, &k);
  }
  if (nfailed)
    bristle_figure_note(fig, 2, BRISTLE_LEGEND_TOP_LEFT, failnote, &RED);
  return fig;
}
