/*
 * plots.c — the [plot] figures of a finished run directory, OUT/plots/<kind>.<format>,
 * drawn by `bristle run` after summary.json and by `bristle merge` for the joined run
 * (the same bristle_plot_run as `bristle plot`).
 */
#include "cli/cli.h"
#include "io/io.h"
#ifdef BRISTLE_HAVE_PLOT
#include "bristle/plot.h"
#endif
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int cli_plots_check(const char *scene_path, const bristle_case *c)
{
#ifndef BRISTLE_HAVE_PLOT
  if (c->plot.enabled) {
    fprintf(stderr,
            "%s:%d: section [plot]: expected a build with plots: this build has none (install "
            "libcairo2-dev fonts-dejavu-core and reconfigure), or remove the section\n",
            scene_path, c->plot.line);
    return EXIT_BADINPUT;
  }
#else
  (void)scene_path;
  (void)c;
#endif
  return EXIT_OK;
}

#ifdef BRISTLE_HAVE_PLOT
/* "bristle WHO: MESSAGE" on stderr, and to on_error */
static void plots_error(const char *who, void (*on_error)(void *, const char *), void *ctx,
                        const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static void plots_error(const char *who, void (*on_error)(void *, const char *), void *ctx,
                        const char *fmt, ...)
{
  char msg[1200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (on_error)
    on_error(ctx, msg);
  fprintf(stderr, "bristle %s: %s\n", who, msg);
}
#endif

int cli_write_plots(const char *who, const char *out, const char *shown,
                    const bristle_plot_settings *ps, int quiet,
                    void (*on_error)(void *ctx, const char *message), void *ctx)
{
#ifndef BRISTLE_HAVE_PLOT
  (void)who, (void)out, (void)shown, (void)ps, (void)quiet, (void)on_error, (void)ctx;
  return EXIT_OK;
#else
  char dir[4400];
  snprintf(dir, sizeof dir, "%s/plots", out);
  int err = io_mkdir_p(dir);
  if (err) {
    plots_error(who, on_error, ctx, "cannot create %s/plots: %s", shown, strerror(err));
    return EXIT_BADINPUT;
  }
  bristle_plot_options opt;
  bristle_plot_options_default(&opt);
  opt.width_pt = ps->width_pt;
  opt.height_pt = ps->height_pt;
  opt.dpi = ps->dpi;
  opt.formats = ps->formats;
  opt.labels = ps->labels;
  int worst = EXIT_OK;
  for (int k = 0; k <= BRISTLE_PLOT_VALIDATION; k++) {
    if (!(ps->kinds & (1u << k)))
      continue;
    const char *kind = bristle_plot_kind_name((bristle_plot_kind)k);
    char base[4500], msg[1024] = "";
    snprintf(base, sizeof base, "%s/%s", dir, kind);
    int st = bristle_plot_run(out, (bristle_plot_kind)k, &opt, base, sizeof msg, msg);
    if (st != BRISTLE_OK) {
      plots_error(who, on_error, ctx, "plot %s: %s", kind, msg);
      worst = EXIT_RENDER;
    } else if (!quiet) {
      fprintf(stderr, "bristle %s: wrote %s/plots/%s.{%s%s%s%s%s}\n", who, shown, kind,
              ps->formats & 1 ? "png" : "", ps->formats & 1 && ps->formats & 6 ? "," : "",
              ps->formats & 2 ? "svg" : "", ps->formats & 2 && ps->formats & 4 ? "," : "",
              ps->formats & 4 ? "pdf" : "");
    }
  }
  if (worst != EXIT_OK)
    rmdir(dir); /* only when empty: no figure could be drawn, so leave no plots/ behind */
  return worst;
#endif
}
