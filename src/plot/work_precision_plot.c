/*
 * work_precision_plot.c — error against CPU time, log–log, from an accuracy run
 * directory (`bristle accuracy SCENE -o DIR`: DIR/accuracy.csv and DIR/pareto.csv).
 *
 * One panel per quantity (tip, F_N, f, s1, H, mu_cr: those the file has, in its order),
 * or only the one named by bristle_plot_options.quantity. One line with markers per
 * integrator setting family (integrator + mode: "rk4, fixed steps", "rkf45, adaptive",
 * "default table", ...) through its settings in file order (fixed steps growing,
 * tolerances shrinking); the error–time Pareto front of pareto.csv on top as a black
 * line through ringed points. Settings that failed, timed out or were skipped, and exact
 * zero errors (not drawable on a log axis), are left out and counted in a note.
 */
#include "plot/plot_kinds.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define WP_MAX_QUANTITIES 8
#define WP_MAX_GROUPS 16

static int file_exists(const char *path)
{
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static const char *error_label(const char *q, char *buf, size_t n)
{
  static const struct {
    const char *q, *label;
  } labels[] = {
    { "tip", "|\xce\x94`r`_{tip}| / `L`" },
    { "F_N", "|\xce\x94`F`_N| / `F`_N" },
    { "f", "|\xce\x94`f`| / `F`_N" },
    { "s1", "|\xce\x94`s`_1| / `L`" },
    { "H", "|\xce\x94`H`| / |`H`|" },
    { "mu_cr", "|\xce\x94`\xce\xbc`_{cr}| / `\xce\xbc`_{cr}" },
  };
  for (size_t i = 0; i < sizeof labels / sizeof *labels; i++)
    if (strcmp(q, labels[i].q) == 0)
      return labels[i].label;
  char esc[128];
  plot_escape(q, sizeof esc, esc);
  snprintf(buf, n, "error of %s", esc);
  return buf;
}

static const char *time_label(const char *q)
{
  if (strcmp(q, "H") == 0)
    return "CPU time per cycle";
  if (strcmp(q, "mu_cr") == 0)
    return "CPU time per `\xce\xbc`_{cr}";
  return "CPU time per equilibrium";
}

static void group_label(const char *integrator, const char *mode, char *buf, size_t n)
{
  char esc[64];
  plot_escape(integrator, sizeof esc, esc);
  if (strcmp(mode, "table") == 0)
    snprintf(buf, n, "default table (%s)", esc);
  else if (strcmp(mode, "fixed") == 0)
    snprintf(buf, n, "%s, fixed steps", esc);
  else
    snprintf(buf, n, "%s, %s", esc, mode);
}

bristle_figure *plot_work_precision_figure(const char *dir, const bristle_plot_options *opt,
                                           size_t errlen, char *err)
{
  char apath[4200], ppath[4200];
  snprintf(apath, sizeof apath, "%s/accuracy.csv", dir);
  snprintf(ppath, sizeof ppath, "%s/pareto.csv", dir);
  if (!file_exists(apath)) {
    plot_err(errlen, err,
             "%s: missing: work-precision needs an accuracy run directory (make one with: "
             "bristle accuracy SCENE -o %s)", apath, dir);
    return NULL;
  }
  if (!file_exists(ppath)) {
    plot_err(errlen, err, "%s: missing: the accuracy run directory is incomplete (re-run: "
             "bristle accuracy SCENE -o %s)", ppath, dir);
    return NULL;
  }
  io_csv acc, par;
  if (io_csv_read(apath, &acc, errlen, err))
    return NULL;
  if (io_csv_read(ppath, &par, errlen, err)) {
    io_csv_free(&acc);
    return NULL;
  }
  bristle_figure *fig = NULL;
  double *err_col = NULL, *time_col = NULL, *perr = NULL, *ptime = NULL, *xs = NULL, *ys = NULL;
  const char *need[] = { "integrator", "mode", "quantity", "error", "time_s", "status" };
  int col[6];
  for (int i = 0; i < 6; i++)
    if ((col[i] = io_csv_col(&acc, need[i])) < 0) {
      plot_err(errlen, err, "%s:%zu: no column '%s' in the header", acc.name, acc.line[0], need[i]);
      goto done;
    }
  int pq = io_csv_col(&par, "quantity");
  if (pq < 0) {
    plot_err(errlen, err, "%s:%zu: no column 'quantity' in the header", par.name, par.line[0]);
    goto done;
  }
  size_t n = acc.nrows, np = par.nrows;
  err_col = malloc((n + 1) * sizeof *err_col);
  time_col = malloc((n + 1) * sizeof *time_col);
  perr = malloc((np + 1) * sizeof *perr);
  ptime = malloc((np + 1) * sizeof *ptime);
  xs = malloc((n + np + 1) * sizeof *xs);
  ys = malloc((n + np + 1) * sizeof *ys);
  if (!err_col || !time_col || !perr || !ptime || !xs || !ys) {
    plot_err(errlen, err, "out of memory");
    goto done;
  }
  /* error is empty on the rows that failed: convert only the ok rows */
  for (size_t k = 0; k < n; k++) {
    err_col[k] = time_col[k] = NAN;
    if (strcmp(io_csv_cell(&acc, k, col[5]), "ok") != 0)
      continue;
    const char *cells[2] = { io_csv_cell(&acc, k, col[3]), io_csv_cell(&acc, k, col[4]) };
    double *dst[2] = { &err_col[k], &time_col[k] };
    for (int c = 0; c < 2; c++) {
      char *end;
      double v = strtod(cells[c], &end);
      if (!*cells[c] || *end || !isfinite(v) || v < 0) {
        plot_err(errlen, err, "%s:%zu: column '%s': '%s' is not a finite number >= 0", acc.name,
                 acc.line[k + 1], need[3 + c], cells[c]);
        goto done;
      }
      *dst[c] = v;
    }
  }
  if (io_csv_numbers(&par, "error", perr, errlen, err) ||
      io_csv_numbers(&par, "time_s", ptime, errlen, err))
    goto done;

  /* quantities and groups, in first-seen order */
  const char *quantities[WP_MAX_QUANTITIES];
  size_t nq = 0;
  const char *gi[WP_MAX_GROUPS], *gm[WP_MAX_GROUPS];
  size_t ng = 0;
  for (size_t k = 0; k < n; k++) {
    const char *q = io_csv_cell(&acc, k, col[2]);
    size_t j = 0;
    while (j < nq && strcmp(quantities[j], q) != 0)
      j++;
    if (j == nq && nq < WP_MAX_QUANTITIES)
      quantities[nq++] = q;
    const char *in = io_csv_cell(&acc, k, col[0]), *md = io_csv_cell(&acc, k, col[1]);
    for (j = 0; j < ng && (strcmp(gi[j], in) != 0 || strcmp(gm[j], md) != 0); j++)
      ;
    if (j == ng && ng < WP_MAX_GROUPS) {
      gi[ng] = in;
      gm[ng] = md;
      ng++;
    }
  }
  if (nq == 0) {
    plot_err(errlen, err, "%s: no rows: nothing to plot", acc.name);
    goto done;
  }
  if (opt->quantity && *opt->quantity) {
    size_t j = 0;
    while (j < nq && strcmp(quantities[j], opt->quantity) != 0)
      j++;
    if (j == nq) {
      char list[256] = "";
      for (size_t i = 0; i < nq; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", quantities[i]);
      plot_err(errlen, err, "%s: no quantity '%s' (this run has %s)", acc.name, opt->quantity, list);
      goto done;
    }
    quantities[0] = quantities[j];
    nq = 1;
  }
  double height = nq == 1 ? opt->height_pt : opt->height_pt * (0.25 + 0.55 * (double)nq);
  double width = opt->width_pt + 110; /* the legend sits beside the panels */
  fig = bristle_figure_alloc(width, fmin(height, 7200), (int)nq);
  if (!fig) {
    plot_err(errlen, err, "bad figure size %g x %g pt", width, height);
    goto done;
  }
  bristle_figure_title(fig, nq == 1 ? "Work\xe2\x80\x93precision" : "Work\xe2\x80\x93precision: error against CPU time");
  static const bristle_marker markers[] = { BRISTLE_MARKER_CIRCLE, BRISTLE_MARKER_SQUARE,
                                            BRISTLE_MARKER_TRIANGLE, BRISTLE_MARKER_DIAMOND,
                                            BRISTLE_MARKER_CROSS, BRISTLE_MARKER_PLUS };
  int status = BRISTLE_OK;
  for (size_t p = 0; p < nq && status == BRISTLE_OK; p++) {
    const char *q = quantities[p];
    char lbuf[160];
    bristle_figure_axis(fig, (int)p, 'x', time_label(q), "s", BRISTLE_AXIS_LOG);
    bristle_figure_axis(fig, (int)p, 'y', error_label(q, lbuf, sizeof lbuf), "", BRISTLE_AXIS_LOG);
    bristle_figure_legend(fig, (int)p, p == 0 ? BRISTLE_LEGEND_OUTSIDE_RIGHT : BRISTLE_LEGEND_NONE);
    /* the Pareto front of this quantity */
    size_t m = 0; /* drawn first: the rings sit behind the settings' markers */
    for (size_t k = 0; k < np; k++) {
      if (strcmp(io_csv_cell(&par, k, pq), q) != 0 || !(perr[k] > 0) || !(ptime[k] > 0))
        continue;
      xs[m] = ptime[k];
      ys[m] = perr[k];
      m++;
    }
    if (m && status == BRISTLE_OK) {
      bristle_plot_style front;
      bristle_plot_style_default(6, &front);
      front.color = (bristle_rgb){ 0, 0, 0 };
      front.line_width = 0.8;
      front.dash = BRISTLE_DASH_DASHED;
      front.marker = BRISTLE_MARKER_CIRCLE;
      front.marker_open = 1;
      front.marker_size = 7.5;
      front.alpha = 0.85;
      front.label = p == 0 ? "Pareto front" : NULL;
      status = bristle_figure_line(fig, (int)p, xs, ys, m, &front);
    }
    size_t skipped = 0, zeros = 0, drawn = 0;
    for (size_t g = 0; g < ng && status == BRISTLE_OK; g++) {
      size_t m = 0;
      for (size_t k = 0; k < n; k++) {
        if (strcmp(io_csv_cell(&acc, k, col[2]), q) != 0 ||
            strcmp(io_csv_cell(&acc, k, col[0]), gi[g]) != 0 ||
            strcmp(io_csv_cell(&acc, k, col[1]), gm[g]) != 0)
          continue;
        if (!isfinite(err_col[k])) {
          skipped++;
          continue;
        }
        if (!(err_col[k] > 0) || !(time_col[k] > 0)) {
          zeros++;
          continue;
        }
        xs[m] = time_col[k];
        ys[m] = err_col[k];
        m++;
      }
      drawn += m;
      bristle_plot_style st;
      plot_case_style(g, &st);
      st.line_width = 1.0;
      st.marker = markers[g % 6];
      st.marker_size = 3.6;
      st.marker_open = g >= 6 && g < 12;
      char label[128];
      group_label(gi[g], gm[g], label, sizeof label);
      st.label = p == 0 ? label : NULL;
      status = bristle_figure_line(fig, (int)p, xs, ys, m, &st);
    }
    if (status == BRISTLE_OK && drawn == 0) {
      plot_err(errlen, err, "%s: quantity '%s': no setting succeeded with an error > 0: nothing to "
               "plot on log axes", acc.name, q);
      bristle_figure_free(fig);
      fig = NULL;
      goto done;
    }
    char note[160] = "";
    if (skipped)
      snprintf(note, sizeof note, "%zu failed or skipped", skipped);
    if (zeros)
      snprintf(note + strlen(note), sizeof note - strlen(note), "%s%zu with error 0", *note ? ", " : "",
               zeros);
    if (*note && status == BRISTLE_OK) {
      snprintf(note + strlen(note), sizeof note - strlen(note), ": not drawn");
      bristle_rgb grey = { 0.35, 0.35, 0.35 };
      status = bristle_figure_note(fig, (int)p, BRISTLE_LEGEND_TOP_RIGHT, note, &grey);
    }
  }
  if (status != BRISTLE_OK) {
    plot_err(errlen, err, "%s", bristle_figure_error(fig));
    bristle_figure_free(fig);
    fig = NULL;
  }
done:
  free(err_col);
  free(time_col);
  free(perr);
  free(ptime);
  free(xs);
  free(ys);
  io_csv_free(&acc);
  io_csv_free(&par);
  return fig;
}
