/*
 * loop_plot.c — the f–Δξ hysteresis loop (Figs. 9a, 10a) and the load–deflection path,
 * both drawn from path.csv so that stick pieces and slip jumps (slip_start -> slip_end)
 * keep their sharp corners: stick/slide pieces solid, jumps dashed, the loop area
 * shaded, an arrow along every piece in the direction of travel, and the events of one
 * case labelled a, b, c, ...
 */
#include "plot/plot_kinds.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  size_t n;
  double *x, *y;
  int *jump_after;  /* point k -> k+1 is a slip jump */
  int *phase;       /* 0 start, 1 up, 2 down, 3 other */
  int *slipping;    /* state slip */
  int *kind;        /* 0 increment/substep, 1 slip_start, 2 slip_end */
} path_xy;

static void path_free(path_xy *p)
{
  free(p->x);
  free(p->y);
  free(p->jump_after);
  free(p->phase);
  free(p->slipping);
  free(p->kind);
  memset(p, 0, sizeof *p);
}

/* x = sx * column xcol, y = sy * column ycol */
static int path_load(const plot_case *c, const char *xcol, double sx, const char *ycol, double sy,
                     path_xy *p, size_t errlen, char *err)
{
  memset(p, 0, sizeof *p);
  const io_csv *csv = &c->path;
  const char *names[] = { xcol, ycol, NULL };
  double *cols[2];
  if (plot_columns(csv, names, cols, errlen, err))
    return 1;
  int kcol = io_csv_col(csv, "kind"), pcol = io_csv_col(csv, "phase"),
      scol = io_csv_col(csv, "state");
  if (kcol < 0) {
    plot_columns_free(cols, 2);
    return plot_err(errlen, err, "%s:%zu: no column 'kind' in the header", csv->name, csv->line[0]);
  }
  size_t n = csv->nrows;
  p->n = n;
  p->x = cols[0];
  p->y = cols[1];
  p->jump_after = calloc(n ? n : 1, sizeof *p->jump_after);
  p->phase = calloc(n ? n : 1, sizeof *p->phase);
  p->slipping = calloc(n ? n : 1, sizeof *p->slipping);
  p->kind = calloc(n ? n : 1, sizeof *p->kind);
  if (!p->jump_after || !p->phase || !p->slipping || !p->kind) {
    path_free(p);
    return plot_err(errlen, err, "out of memory");
  }
  for (size_t k = 0; k < n; k++) {
    p->x[k] *= sx;
    p->y[k] *= sy;
    const char *ph = pcol >= 0 ? io_csv_cell(csv, k, pcol) : "";
    p->phase[k] = strcmp(ph, "start") == 0 ? 0 : strcmp(ph, "up") == 0 ? 1 : strcmp(ph, "down") == 0 ? 2 : 3;
    const char *kd = io_csv_cell(csv, k, kcol);
    p->kind[k] = strcmp(kd, "slip_start") == 0 ? 1 : strcmp(kd, "slip_end") == 0 ? 2 : 0;
    p->slipping[k] = scol >= 0 && strcmp(io_csv_cell(csv, k, scol), "slip") == 0;
    if (k + 1 < n && strcmp(io_csv_cell(csv, k, kcol), "slip_start") == 0 &&
        strcmp(io_csv_cell(csv, k + 1, kcol), "slip_end") == 0)
      p->jump_after[k] = 1;
  }
  return 0;
}

/* Add one case: solid pieces (one series, NaN breaks), dashed jumps (one series), arrows. */
static int add_case(bristle_figure *fig, const path_xy *p, const bristle_plot_style *base,
                    const char *label, int shade, size_t errlen, char *err)
{
  size_t n = p->n;
  double *sx = malloc((2 * n + 2) * sizeof *sx), *sy = malloc((2 * n + 2) * sizeof *sy);
  double *jx = malloc((3 * n + 1) * sizeof *jx), *jy = malloc((3 * n + 1) * sizeof *jy);
  if (!sx || !sy || !jx || !jy) {
    free(sx), free(sy), free(jx), free(jy);
    return plot_err(errlen, err, "out of memory");
  }
  size_t ns = 0, nj = 0;
  int st = BRISTLE_OK;
  bristle_plot_style arrow = *base;
  arrow.label = NULL;
  size_t piece = 0; /* start of the current piece (for arrows) */
  for (size_t k = 0; k < n; k++) {
    sx[ns] = p->x[k];
    sy[ns] = p->y[k];
    ns++;
    int end_piece = k + 1 == n || p->jump_after[k] ||
                    (k + 1 < n && p->phase[k + 1] != p->phase[k] && p->phase[k] != 0) ||
                    (k + 1 < n && k > 0 && p->slipping[k + 1] != p->slipping[k] && p->kind[k] != 2);
    if (end_piece) {
      if (k > piece && st == BRISTLE_OK)
        st = bristle_figure_arrow(fig, 0, p->x + piece, p->y + piece, k - piece + 1, 28, &arrow);
      piece = k;
    }
    if (p->jump_after[k]) {
      sx[ns] = NAN;
      sy[ns] = NAN;
      ns++;
      jx[nj] = p->x[k];
      jy[nj] = p->y[k];
      jx[nj + 1] = p->x[k + 1];
      jy[nj + 1] = p->y[k + 1];
      jx[nj + 2] = NAN;
      jy[nj + 2] = NAN;
      nj += 3;
      if (st == BRISTLE_OK)
        st = bristle_figure_arrow(fig, 0, p->x + k, p->y + k, 2, 22, &arrow);
      piece = k + 1;
    }
  }
  if (shade && n >= 3 && st == BRISTLE_OK) {
    bristle_plot_style sh = *base;
    sh.label = NULL;
    sh.alpha = 0.08;
    st = bristle_figure_region(fig, 0, p->x, p->y, n, &sh);
  }
  bristle_plot_style solid = *base;
  solid.label = label;
  if (st == BRISTLE_OK)
    st = bristle_figure_line(fig, 0, sx, sy, ns, &solid);
  if (nj && st == BRISTLE_OK) {
    bristle_plot_style dash = *base;
    dash.label = NULL;
    dash.dash = BRISTLE_DASH_DASHED;
    dash.line_width = 1.0;
    st = bristle_figure_line(fig, 0, jx, jy, nj, &dash);
  }
  free(sx), free(sy), free(jx), free(jy);
  if (st != BRISTLE_OK)
    return plot_err(errlen, err, "%s", bristle_figure_error(fig));
  return 0;
}

/* Label the corners of case p: the start, the ends of every jump that is not tiny, and
   the load reversal. */
static int label_events(bristle_figure *fig, const path_xy *p, const bristle_plot_style *base,
                        size_t errlen, char *err)
{
  size_t n = p->n;
  if (n < 2)
    return 0;
  double xmin = p->x[0], xmax = p->x[0], ymin = p->y[0], ymax = p->y[0], cx = 0, cy = 0;
  for (size_t k = 0; k < n; k++) {
    xmin = fmin(xmin, p->x[k]);
    xmax = fmax(xmax, p->x[k]);
    ymin = fmin(ymin, p->y[k]);
    ymax = fmax(ymax, p->y[k]);
    cx += p->x[k];
    cy += p->y[k];
  }
  cx /= n;
  cy /= n;
  double tiny = 0.03 * (xmax - xmin);
  size_t *idx = malloc((2 * n + 2) * sizeof *idx);
  if (!idx)
    return plot_err(errlen, err, "out of memory");
  size_t m = 0, reversal = (size_t)-1;
  idx[m++] = 0;
  for (size_t k = 1; k < n; k++) {
    int mark = 0;
    if (p->jump_after[k - 1] && fabs(p->x[k] - p->x[k - 1]) > tiny)
      mark = 1; /* a jump ends */
    if (p->kind[k] == 1 && !(p->jump_after[k] && fabs(p->x[k + 1] - p->x[k]) <= tiny))
      mark = 1; /* slipping starts (a jump or steady sliding) */
    if (p->kind[k] == 0 && p->kind[k - 1] == 0 && p->slipping[k] != p->slipping[k - 1] &&
        !p->slipping[k] && k != reversal + 1)
      mark = 1; /* steady sliding stops */
    if (k + 1 < n && p->phase[k] == 1 && p->phase[k + 1] == 2) {
      mark = 1; /* the load reversal */
      reversal = k;
    }
    if (k + 1 == n && (fabs(p->x[k] - p->x[0]) > 0.02 * (xmax - xmin) ||
                       fabs(p->y[k] - p->y[0]) > 0.02 * (ymax - ymin)))
      mark = 1; /* the end, unless back at the start */
    if (mark && idx[m - 1] != k)
      idx[m++] = k;
  }
  /* room round the labelled loop for the letters */
  bristle_figure_include(fig, 0, 'x', xmin - 0.05 * (xmax - xmin));
  bristle_figure_include(fig, 0, 'x', xmax + 0.05 * (xmax - xmin));
  bristle_figure_include(fig, 0, 'y', ymin - 0.06 * (ymax - ymin));
  bristle_figure_include(fig, 0, 'y', ymax + 0.06 * (ymax - ymin));
  bristle_plot_style st = *base;
  st.marker_size = 3.2;
  int status = BRISTLE_OK;
  for (size_t i = 0; i < m && i < 26 && status == BRISTLE_OK; i++) {
    char text[8];
    snprintf(text, sizeof text, "`%c`", (char)('a' + i));
    status = bristle_figure_annotate(fig, 0, p->x[idx[i]], p->y[idx[i]], text, cx, cy, &st);
  }
  free(idx);
  if (status != BRISTLE_OK)
    return plot_err(errlen, err, "%s", bristle_figure_error(fig));
  return 0;
}

static bristle_figure *path_figure(const plot_run *run, const bristle_plot_options *opt, int loop,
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
  if (loop) {
    bristle_figure_axis(fig, 0, 'x', "\xce\x94`\xce\xbe`", run->unit_length, BRISTLE_AXIS_LINEAR);
    bristle_figure_axis(fig, 0, 'y', "`f`", run->unit_force, BRISTLE_AXIS_LINEAR);
  } else {
    bristle_figure_axis(fig, 0, 'x', "`u` = \xe2\x88\x92`x`_{tip}", run->unit_length,
                        BRISTLE_AXIS_LINEAR);
    bristle_figure_axis(fig, 0, 'y', "`P`", run->unit_force, BRISTLE_AXIS_LINEAR);
  }
  int labelled = !opt->labels || !loop;
  if (opt->label_case && !labelled) {
    int found = 0;
    for (size_t i = 0; i < run->ncases; i++)
      found |= strcmp(run->cases[i].name, opt->label_case) == 0;
    if (!found) {
      plot_err(errlen, err, "%s/summary.json: no case named '%s' to label", run->dir, opt->label_case);
      bristle_figure_free(fig);
      return NULL;
    }
  }
  int any_jump = 0;
  double xspan = 0, lmax = 0;
  for (size_t i = 0; i < run->ncases; i++) {
    const plot_case *c = &run->cases[i];
    path_xy p;
    int r = loop ? path_load(c, "dxi", 1, "f", 1, &p, errlen, err)
                 : path_load(c, "tip_x", -1, "P", 1, &p, errlen, err);
    if (r) {
      bristle_figure_free(fig);
      return NULL;
    }
    bristle_plot_style st;
    plot_case_style(i, &st);
    char label[512];
    plot_case_label(c->name, sizeof label, label);
    int has_jump = 0, has_slip = 0;
    for (size_t k = 0; k < p.n; k++) {
      has_jump |= p.jump_after[k];
      has_slip |= p.kind[k] == 1;
    }
    any_jump |= has_jump;
    for (size_t k = 0; k < p.n; k++)
      xspan = fmax(xspan, fabs(p.x[k]));
    if (isfinite(c->scale_length))
      lmax = fmax(lmax, c->scale_length);
    r = add_case(fig, &p, &st, run->ncases > 1 || strcmp(c->name, "case") != 0 ? label : NULL, loop,
                 errlen, err);
    int pick = opt->label_case ? strcmp(c->name, opt->label_case) == 0 : has_slip;
    if (!r && !labelled && pick) {
      r = label_events(fig, &p, &st, errlen, err);
      labelled = 1;
    }
    path_free(&p);
    if (r) {
      bristle_figure_free(fig);
      return NULL;
    }
  }
  if (loop) {
    bristle_figure_include(fig, 0, 'y', 0);
    if (xspan < 1e-12 * fmax(lmax, 1e-300) || xspan == 0) {
      /* nothing slid: a pinned contact is a vertical line at 0 */
      double w = lmax > 0 ? 0.01 * lmax : 1e-3;
      bristle_figure_limits(fig, 0, 'x', -w, w);
      bristle_rgb grey = { 0.3, 0.3, 0.3 };
      bristle_figure_note(fig, 0, BRISTLE_LEGEND_BOTTOM_RIGHT, "no slip: the contact stays pinned", &grey);
    }
  } else {
    bristle_figure_include(fig, 0, 'x', 0);
    bristle_figure_include(fig, 0, 'y', 0);
  }
  if (any_jump) {
    /* a key to the line styles */
    bristle_plot_style k;
    bristle_plot_style_default(6, &k);
    k.color = (bristle_rgb){ 0.25, 0.25, 0.25 };
    k.line_width = 1.0;
    k.label = "stick / slide";
    bristle_figure_line(fig, 0, NULL, NULL, 0, &k);
    k.dash = BRISTLE_DASH_DASHED;
    k.label = "slip jump";
    bristle_figure_line(fig, 0, NULL, NULL, 0, &k);
  }
  return fig;
}

bristle_figure *plot_loop_figure(const plot_run *run, const bristle_plot_options *opt, size_t errlen,
                                 char *err)
{
  return path_figure(run, opt, 1, errlen, err);
}

bristle_figure *plot_load_path_figure(const plot_run *run, const bristle_plot_options *opt,
                                      size_t errlen, char *err)
{
  return path_figure(run, opt, 0, errlen, err);
}
