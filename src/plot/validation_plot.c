/*
 * validation_plot.c — the paper's Figs. 6 and 8: nondimensional tip deflections against
 * P̄ from steps.csv (docs/validation.md: v̄ = tip_x/L along the load, ū = tip_y/L
 * lateral; signs kept), the nonlinear solution solid with its increments marked, Howell &
 * Lattimer's linear solution dashed (bristle_reference_linear_tip with the case's L̄ and
 * lay angle), and the loads where the linear slopes reach 0.1 rad dotted.
 */
#include "plot/plot_kinds.h"
#include "bristle/solver.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NLIN 121

bristle_figure *plot_validation_figure(const plot_run *run, const bristle_plot_options *opt,
                                       size_t errlen, char *err)
{
  bristle_figure *fig = bristle_figure_alloc(opt->width_pt, opt->height_pt, 1);
  if (!fig) {
    plot_err(errlen, err, "bad figure size %g x %g pt", opt->width_pt, opt->height_pt);
    return NULL;
  }
  char title[1024];
  plot_title_markup(run->title, sizeof title, title);
  bristle_figure_title(fig, title);
  bristle_figure_axis(fig, 0, 'x', "`P\xcc\x84` = `PL`^2/`EI`", "", BRISTLE_AXIS_LINEAR);
  bristle_figure_axis(fig, 0, 'y', "tip deflection / `L`", "", BRISTLE_AXIS_LINEAR);
  bristle_figure_include(fig, 0, 'x', 0);
  bristle_figure_include(fig, 0, 'y', 0);
  int multi = run->ncases > 1, status = BRISTLE_OK;
  double marks[2] = { NAN, NAN }, pmax_all = 0;
  for (size_t i = 0; i < run->ncases && status == BRISTLE_OK; i++) {
    const plot_case *c = &run->cases[i];
    const char *names[] = { "Pbar", "tip_x_bar", "tip_y_bar", NULL };
    double *col[3];
    if (plot_columns(&c->steps, names, col, errlen, err)) {
      bristle_figure_free(fig);
      return NULL;
    }
    size_t n = c->steps.nrows, m = 0;
    int pcol = io_csv_col(&c->steps, "phase");
    /* the loading branch only (start and up) */
    for (size_t k = 0; k < n; k++) {
      const char *ph = pcol >= 0 ? io_csv_cell(&c->steps, k, pcol) : "up";
      if (strcmp(ph, "down") == 0)
        continue;
      col[0][m] = col[0][k];
      col[1][m] = col[1][k];
      col[2][m] = col[2][k];
      m++;
    }
    double pmax = 0;
    for (size_t k = 0; k < m; k++)
      pmax = fmax(pmax, col[0][k]);
    pmax_all = fmax(pmax_all, pmax);
    char cl[512], lab[700];
    plot_case_label(c->name, sizeof cl, cl);
    bristle_plot_style su, sv;
    plot_case_style(multi ? i : 0, &su);
    plot_case_style(multi ? i : 1, &sv);
    su.marker = BRISTLE_MARKER_CIRCLE;
    sv.marker = BRISTLE_MARKER_SQUARE;
    su.marker_size = sv.marker_size = 3.6;
    snprintf(lab, sizeof lab, "`u\xcc\x84` = `y`_{tip}/`L`%s%s", multi ? ", " : "", multi ? cl : "");
    su.label = lab;
    status = bristle_figure_line(fig, 0, col[0], col[2], m, &su);
    snprintf(lab, sizeof lab, "`v\xcc\x84` = `x`_{tip}/`L`%s%s", multi ? ", " : "", multi ? cl : "");
    sv.label = lab;
    if (status == BRISTLE_OK)
      status = bristle_figure_line(fig, 0, col[0], col[1], m, &sv);
    /* linear theory */
    double theta = c->lay_angle * M_PI / 180, lbar = c->lbar;
    if (status == BRISTLE_OK && isfinite(theta) && isfinite(lbar) && lbar > 0 && lbar < 1 && pmax > 0) {
      double px[NLIN], pu[NLIN], pv[NLIN];
      for (int k = 0; k < NLIN; k++) {
        px[k] = pmax * k / (NLIN - 1);
        bristle_reference_linear_tip(lbar, theta, px[k], &pu[k], &pv[k]);
      }
      su.marker = sv.marker = BRISTLE_MARKER_NONE;
      su.dash = sv.dash = BRISTLE_DASH_DASHED;
      su.line_width = sv.line_width = 1.0;
      su.label = sv.label = NULL;
      int lateral = fabs(sin(theta)) > 1e-12;
      if (lateral)
        status = bristle_figure_line(fig, 0, px, pu, NLIN, &su);
      if (status == BRISTLE_OK)
        status = bristle_figure_line(fig, 0, px, pv, NLIN, &sv);
      if (i == 0) {
        /* linear slopes of 0.1 rad: tip P(1-L)(2-L)/4, lateral P^2 tan(t) L^2 (3-L)(1-L)/16 */
        marks[0] = 0.4 / ((1 - lbar) * (2 - lbar));
        if (lateral)
          marks[1] = sqrt(1.6 / (fabs(tan(theta)) * lbar * lbar * (3 - lbar) * (1 - lbar)));
      }
    }
    plot_columns_free(col, 3);
  }
  if (status == BRISTLE_OK) {
    bristle_plot_style k; /* the key to the dashed lines */
    bristle_plot_style_default(6, &k);
    k.color = (bristle_rgb){ 0.25, 0.25, 0.25 };
    k.dash = BRISTLE_DASH_DASHED;
    k.line_width = 1.0;
    k.label = "linear theory";
    status = bristle_figure_line(fig, 0, NULL, NULL, 0, &k);
  }
  if (status == BRISTLE_OK) {
    bristle_plot_style r;
    bristle_plot_style_default(6, &r);
    r.color = (bristle_rgb){ 0.35, 0.35, 0.35 };
    r.line_width = 0.8;
    r.dash = BRISTLE_DASH_DOTTED;
    if (isfinite(marks[0]) && marks[0] <= pmax_all)
      status = bristle_figure_refline(fig, 0, 'x', marks[0], "tip slope 0.1 rad (linear)", &r);
    if (status == BRISTLE_OK && isfinite(marks[1]) && marks[1] <= pmax_all)
      status = bristle_figure_refline(fig, 0, 'x', marks[1], "lateral slope 0.1 rad (linear)", &r);
  }
  if (status != BRISTLE_OK) {
    plot_err(errlen, err, "%s", bristle_figure_error(fig));
    bristle_figure_free(fig);
    return NULL;
  }
  return fig;
}
