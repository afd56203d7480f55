/*
 * cmd_run.c — `bristle run SCENE [-o DIR]`: every case over its load path.
 *
 * Writes DIR/<case>/steps.csv (one row per load, scene units beside nondimensional
 * values) and DIR/<case>/path.csv (every equilibrium visited, slip events included) per
 * case, and DIR/summary.json (energy, slips, failures per case). A failing case keeps its converged steps, is marked failed, and the
 * other cases still run; the exit code is then 3.
 *
 * With an enabled [render] section, each case's frames go to DIR/<case>/frames/
 * (run_frames.c), rendered while the case's solver workspace is still alive; a render
 * failure exits 4 (the CSVs and the summary are still written).
 *
 * With a [plot] section, the figures of the finished run directory go to
 * DIR/plots/<kind>.<format> (bristle_plot_run, the same as `bristle plot`), after
 * summary.json; a figure that cannot be drawn exits 4. Without [plot]: no figure.
 *
 * When a case's solve fails, the debug bundle of the failing increment (cmd_debug.c:
 * every Newton iterate, a residual plot, ghost frames) goes to DIR/<case>/debug/ and
 * the message names it.
 *
 * Safe outputs (io.h io_outdir): everything is written into DIR.tmp-XXXXXX beside DIR
 * and renamed to DIR at the end, so no reader ever sees a half-written run. An existing
 * DIR (other than an empty directory) is refused (exit 2) unless --force, which replaces
 * it only once the new run is complete. A file that cannot be written (full disk,
 * unwritable directory) is exit 2 with the temporary removed: no partial files.
 *
 * SIGINT / SIGTERM: the handler only sets a flag; the cycle stops at the next increment
 * boundary (bristle_cycle_run_hooked, BRISTLE_EINTERRUPTED), the cases not started are
 * skipped, no frames or figures are drawn after it, everything reached is written with
 * "interrupted": true in summary.json, DIR is renamed into place and the exit code is
 * 130. A second signal kills at once (the temporary DIR.tmp-XXXXXX then remains).
 *
 * Progress: a bar on stderr when it is a terminal (not with --quiet); --log-json FILE
 * (or - for stderr) writes one JSON event per line (run_progress.c, docs/logging.md).
 *
 * Parallel cases (--jobs N, default: the number of cores): the cases are solved on N
 * threads and finished (files, debug bundle, frames) on the main thread in case order
 * (run_pool.c), so every file and message is that of a serial run; only time_s differs.
 *
 * Shards (--shard K/N, docs/scaling.md): only the cases i of the scene with
 * i mod N = K - 1 are run; summary.json records the shard and each case's index in the
 * scene, and `bristle merge` (cmd_merge.c) joins the shards into one run directory.
 */
#include "cli/cli.h"
#include "cli/run_frames.h"
#include "cli/run_pool.h"
#include "cli/run_progress.h"
#include "io/io.h"
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  size_t index;      /* the case's index in the scene (0-based) */
  bristle_case c;
  run_case_progress progress;
  bristle_edge edge;
  bristle_scales sc;
  bristle_cycle cyc; /* freed once the case's files are written; summary below stays */
  bristle_solver *w; /* the case's workspace, kept until its frames are drawn */
  int status;
  double max_abs_dxi;
  size_t nsteps;
  char message[1024]; /* the cycle's message (512), perhaps "; debug bundle: PATH" */
  double time_s;
  bristle_energy energy;
  bristle_slip *slips; /* owned copy for summary.json */
  size_t nslips;
} case_result;

static void write_steps_csv(FILE *fp, const case_result *r)
{
  fputs("step,phase,P,Pbar,F_N,f,xi,dxi,s1,tip_x,tip_y,tip_z,state,iterations,residual,"
        "F_N_bar,f_bar,dxi_bar,s1_bar,tip_x_bar,tip_y_bar,tip_z_bar,balance_error,condition,"
        "halvings,time_s\n", fp);
  for (size_t k = 0; k < r->cyc.n; k++) {
    const bristle_step *st = &r->cyc.steps[k];
    const bristle_equilibrium *eq = &st->eq;
    cli_dimensional d;
    cli_dimensionalise(eq, &r->edge, &r->sc, &d);
    fprintf(fp, "%d,%s,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%s,%d,%.3e,",
            st->index, bristle_phase_name(st->phase), d.P, eq->load, d.F_N, d.f, d.xi, d.dxi,
            d.s1, d.tip[0], d.tip[1], d.tip[2], bristle_state_name(st->state), eq->iterations,
            eq->residual);
    fprintf(fp, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.3e,%.3e,%d,%.3e\n", eq->F_N, eq->f,
            eq->xi, eq->s1, eq->tip[0], eq->tip[1], eq->tip[2], eq->balance_error,
            eq->condition, st->halvings, st->time_s);
  }
}

/* Every equilibrium of the traced path, events included: the loop with sharp corners. */
static void write_path_csv(FILE *fp, const case_result *r)
{
  fputs("point,kind,step,phase,state,P,Pbar,F_N,f,dxi,s1,tip_x,tip_y,tip_z,F_N_bar,f_bar,"
        "dxi_bar,s1_bar,strain_energy_bar,contact_cos\n", fp);
  for (size_t k = 0; k < r->cyc.npath; k++) {
    const bristle_point *pt = &r->cyc.path[k];
    const bristle_equilibrium *eq = &pt->eq;
    cli_dimensional d;
    cli_dimensionalise(eq, &r->edge, &r->sc, &d);
    fprintf(fp, "%zu,%s,%d,%s,%s,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,", k,
            bristle_point_kind_name(pt->kind), pt->step, bristle_phase_name(pt->phase),
            bristle_state_name(pt->state), d.P, eq->load, d.F_N, d.f, d.dxi, d.s1, d.tip[0],
            d.tip[1], d.tip[2]);
    fprintf(fp, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", eq->F_N, eq->f, eq->xi, eq->s1,
            eq->energy, eq->contact_cos);
  }
}

/* "bristle run: MESSAGE" on stderr, and an error event (of case c, may be NULL) in the log. */
static void run_error(run_progress *prog, const run_case_progress *c, const char *fmt, ...)
  __attribute__((format(printf, 3, 4)));
static void run_error(run_progress *prog, const run_case_progress *c, const char *fmt, ...)
{
  char msg[1200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  run_progress_error(prog, c, msg);
  fprintf(stderr, "bristle run: %s\n", msg);
}

/* path: where the file goes (inside the temporary directory); shown: what messages name */
static int write_file(run_progress *prog, const run_case_progress *c, const char *path,
                      const char *shown, void (*body)(FILE *, const void *), const void *ctx)
{
  io_file f;
  int err = io_file_open(&f, path);
  if (err) {
    run_error(prog, c, "cannot write %s: %s", shown, strerror(err));
    return EXIT_BADINPUT;
  }
  body(f.fp, ctx);
  err = io_file_commit(&f);
  if (err) {
    run_error(prog, c, "cannot write %s: %s", shown, strerror(err));
    return EXIT_BADINPUT;
  }
  return EXIT_OK;
}

static void steps_body(FILE *fp, const void *ctx) { write_steps_csv(fp, ctx); }
static void path_body(FILE *fp, const void *ctx) { write_path_csv(fp, ctx); }

typedef struct {
  const char *scene_path;
  const char *scene_digest; /* of the scene file's bytes: merge checks shards share it */
  const char *title;
  case_result *cases;
  size_t n;          /* cases run (all of them unless interrupted) */
  size_t total;      /* cases of the scene */
  int shard_index, shard_count; /* 1 of 1 when not sharded */
  int interrupted;
  int nonfinite;
} summary_ctx;

static void summary_slips(io_json *j, const case_result *r)
{
  double F = r->sc.force, L = r->sc.length;
  io_json_begin_array(j, "slips");
  for (size_t k = 0; k < r->nslips; k++) {
    const bristle_slip *sl = &r->slips[k];
    io_json_begin_object(j, NULL);
    io_json_int(j, "step", sl->step);
    io_json_string(j, "phase", bristle_phase_name(sl->phase));
    io_json_number(j, "P", sl->load * F);
    io_json_number(j, "f", sl->f_before * F);
    io_json_number(j, "F_N", sl->F_N_before * F);
    io_json_number(j, "dxi_before", sl->xi_before * L);
    io_json_number(j, "dxi_after", sl->xi_after * L);
    io_json_number(j, "f_after", sl->f_after * F);
    io_json_number(j, "F_N_after", sl->F_N_after * F);
    io_json_bool(j, "jump", sl->jump);
    io_json_number(j, "energy_released", sl->released * r->sc.energy);
    io_json_number(j, "kinetic_friction_work", sl->kinetic * r->sc.energy);
    io_json_end_object(j);
  }
  io_json_end_array(j);
}

static void summary_case(io_json *j, const case_result *r)
{
  const bristle_energy *en = &r->energy;
  double E = r->sc.energy;
  io_json_begin_object(j, NULL);
  io_json_int(j, "index", (long)r->index);
  io_json_string(j, "name", r->c.name);
  io_json_number(j, "mu_s", r->c.friction ? r->c.mu_s : 0);
  io_json_number(j, "mu_k", r->c.friction ? r->c.mu_k : 0);
  io_json_number(j, "lay_angle", r->c.lay_angle_deg);
  io_json_number(j, "lbar", r->edge.lbar);
  io_json_number(j, "p_max", r->c.p_max);
  io_json_int(j, "steps", (long)r->nsteps);
  io_json_int(j, "increments", (long)r->c.nloads);
  io_json_number(j, "hysteresis", en->hysteresis * E);
  io_json_number(j, "work_load", en->work_load * E);
  io_json_number(j, "work_friction", en->work_friction * E);
  io_json_number(j, "work_friction_stick", en->work_friction_stick * E);
  io_json_number(j, "jump_energy_released", en->jump_released * E);
  io_json_number(j, "jump_kinetic_friction_work", en->jump_kinetic * E);
  io_json_number(j, "jump_energy_excess", (en->jump_released + en->jump_kinetic) * E);
  io_json_number(j, "strain_energy_end", en->strain_end * E);
  io_json_number(j, "energy_residual", en->energy_residual);
  io_json_number(j, "paper_energy_residual", en->paper_residual);
  io_json_number(j, "max_abs_dxi", r->max_abs_dxi);
  summary_slips(j, r);
  io_json_bool(j, "failed", r->status != BRISTLE_OK && r->status != BRISTLE_EINTERRUPTED);
  io_json_bool(j, "interrupted", r->status == BRISTLE_EINTERRUPTED);
  io_json_string(j, "message", r->status != BRISTLE_OK ? r->message : "");
  io_json_number(j, "time_s", r->time_s);
  io_json_begin_object(j, "nondimensional");
  io_json_number(j, "hysteresis", en->hysteresis);
  io_json_number(j, "work_load", en->work_load);
  io_json_number(j, "work_friction", en->work_friction);
  io_json_end_object(j);
  io_json_begin_object(j, "scales");
  io_json_number(j, "length", r->sc.length);
  io_json_number(j, "force", r->sc.force);
  io_json_number(j, "energy", r->sc.energy);
  io_json_end_object(j);
  io_json_end_object(j);
}

static void summary_body(FILE *fp, const void *ctx_)
{
  summary_ctx *ctx = (summary_ctx *)ctx_;
  io_json j;
  io_json_init(&j, fp, 1);
  io_json_begin_object(&j, NULL);
  io_json_string(&j, "bristle_version", BRISTLE_VERSION_STRING);
  io_json_string(&j, "scene", ctx->scene_path);
  io_json_string(&j, "scene_digest", ctx->scene_digest);
  io_json_string(&j, "title", ctx->title);
  io_json_bool(&j, "interrupted", ctx->interrupted);
  io_json_int(&j, "cases_total", (long)ctx->total);
  io_json_begin_object(&j, "shard");
  io_json_int(&j, "index", ctx->shard_index);
  io_json_int(&j, "count", ctx->shard_count);
  io_json_end_object(&j);
  const bristle_scales *sc = ctx->n ? &ctx->cases[0].sc : NULL;
  io_json_begin_object(&j, "units");
  io_json_string(&j, "length", sc ? sc->length_unit : "");
  io_json_string(&j, "force", sc ? sc->force_unit : "");
  io_json_string(&j, "energy", sc ? sc->energy_unit : "");
  io_json_end_object(&j);
  io_json_begin_array(&j, "cases");
  for (size_t i = 0; i < ctx->n; i++)
    summary_case(&j, &ctx->cases[i]);
  io_json_end_array(&j);
  io_json_end_object(&j);
  io_json_finish(&j);
  ctx->nonfinite = j.nonfinite;
}

static volatile sig_atomic_t g_stop; /* the signal that asked to stop, 0: none */

static void on_signal(int sig)
{
  if (g_stop) { /* a second signal: stop now */
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  g_stop = sig;
}

/* Everything one run shares between its cases (read-only while cases solve, except
 * the totals, which only the main thread's finish_case writes). */
typedef struct {
  const char *scene_path;
  const bristle_scene *scene;
  case_result *cases;
  int quiet;
  run_progress *prog;
  const char *work;       /* where everything is written until the rename */
  const char *shown;      /* what messages name: the final directory */
  int jobs;
  int worst, render_worst, io_failed;
} run_ctx;

/* Solve one case over its load path; r->w stays allocated for the frames. */
static int run_case(case_result *r)
{
  r->status = bristle_case_problem(&r->c, &r->edge, &r->sc);
  if (r->status != BRISTLE_OK) {
    snprintf(r->message, sizeof r->message, "edge does not cross the undeformed fiber");
    return r->status;
  }
  bristle_solver *w = bristle_solver_alloc(&r->edge, &r->c.solver);
  double *pbar = malloc(r->c.nloads * sizeof *pbar);
  if (!w || !pbar) {
    bristle_solver_free(w);
    free(pbar);
    snprintf(r->message, sizeof r->message, "out of memory (solver workspace)");
    return r->status = BRISTLE_ENOMEM;
  }
  for (size_t k = 0; k < r->c.nloads; k++)
    pbar[k] = r->c.loads[k] / r->sc.force;
  bristle_friction fr = { r->c.friction ? r->c.mu_s : 0, r->c.friction ? r->c.mu_k : 0 };
  bristle_cycle_hooks hooks = { &g_stop, run_progress_cycle, &r->progress };
  r->status = bristle_cycle_run_hooked(w, pbar, r->c.nloads, &fr, &hooks, &r->cyc);
  free(pbar);
  for (size_t k = 0; k < r->cyc.npath; k++)
    r->max_abs_dxi = fmax(r->max_abs_dxi, fabs(r->cyc.path[k].eq.xi) * r->sc.length);
  r->nsteps = r->cyc.n;
  r->time_s = r->cyc.time_s;
  r->energy = r->cyc.energy;
  snprintf(r->message, sizeof r->message, "%s", r->cyc.message);
  if (r->cyc.nslips && (r->slips = malloc(r->cyc.nslips * sizeof *r->slips)) != NULL) {
    memcpy(r->slips, r->cyc.slips, r->cyc.nslips * sizeof *r->slips);
    r->nslips = r->cyc.nslips;
  }
  r->w = w; /* freed once the frames are drawn */
  return r->status;
}

static const char *case_status(int status)
{
  return status == BRISTLE_OK ? "ok" : status == BRISTLE_EINTERRUPTED ? "interrupted" : "failed";
}

/* run_pool's solve: on a worker thread; touches only its own case_result. */
static void solve_case(size_t i, void *ctx_)
{
  run_ctx *ctx = ctx_;
  case_result *r = &ctx->cases[i];
  bristle_scene_case(ctx->scene, r->index, &r->c);
  bristle_cycle_init(&r->cyc);
  run_progress_case_start(ctx->prog, &r->progress, r->index + 1, r->c.name, r->c.nloads);
  int status = run_case(r);
  run_progress_case_end(&r->progress, r->nsteps, case_status(status),
                        status != BRISTLE_OK ? r->message : "",
                        r->energy.hysteresis * r->sc.energy, r->time_s);
  if (status != BRISTLE_OK && status != BRISTLE_EINTERRUPTED)
    run_progress_error(ctx->prog, &r->progress, r->message);
}

static void report_case(const case_result *r)
{
  fprintf(stderr, "bristle run: case %s: %zu/%zu increments, %.3f s%s%s\n", r->c.name, r->nsteps,
          r->c.nloads, r->time_s,
          r->status == BRISTLE_EINTERRUPTED ? ": "
          : r->status                       ? ": FAILED: "
                                            : "",
          r->status ? r->message : "");
  if (r->nslips)
    fprintf(stderr, "bristle run: case %s: %zu slips, H = %.6g %s, energy balance %.1e\n",
            r->c.name, r->nslips, r->energy.hysteresis * r->sc.energy, r->sc.energy_unit,
            r->energy.energy_residual);
}

/* The debug bundle of the increment a failed case stopped at; its path joins the message. */
static void write_debug_bundle(run_ctx *ctx, case_result *r, const char *dir, const char *sdir)
{
  char ddir[4600], sddir[4600], dmsg[1024];
  snprintf(ddir, sizeof ddir, "%s/debug", dir);
  snprintf(sddir, sizeof sddir, "%s/debug", sdir);
  int dc = cli_debug_bundle(ctx->scene_path, &r->c, (int)r->cyc.n, ddir, r->c.render.enabled, 1,
                            dmsg, sizeof dmsg);
  if (dc == EXIT_OK) {
    fprintf(stderr, "bristle run: case %s: increment %zu failed; debug bundle: %s\n", r->c.name,
            r->cyc.n, sddir);
    size_t l = strlen(r->message);
    snprintf(r->message + l, sizeof r->message - l, "; debug bundle: %s", sddir);
  } else {
    fprintf(stderr, "bristle run: case %s: no debug bundle: %s\n", r->c.name, dmsg);
  }
}

/* steps.csv and path.csv of a case; nonzero when a file could not be written. */
static int write_case_files(run_ctx *ctx, const case_result *r, const char *dir,
                            const char *sdir)
{
  char file[4500], sfile[4500];
  if (!r->c.write_csv)
    return 0;
  snprintf(file, sizeof file, "%s/steps.csv", dir);
  snprintf(sfile, sizeof sfile, "%s/steps.csv", sdir);
  if (write_file(ctx->prog, &r->progress, file, sfile, steps_body, r) != EXIT_OK)
    return 1;
  snprintf(file, sizeof file, "%s/path.csv", dir);
  snprintf(sfile, sizeof sfile, "%s/path.csv", sdir);
  return write_file(ctx->prog, &r->progress, file, sfile, path_body, r) != EXIT_OK;
}

static void draw_case_frames(run_ctx *ctx, case_result *r, const char *dir, const char *sdir)
{
  /* frames are drawn on this thread (and llvmpipe's); the other cores encode */
  int encoders = ctx->jobs > 2 ? ctx->jobs - 1 : 1;
  run_frames_job job = { ctx->scene_path, &r->c, bristle_scene_case_count(ctx->scene), r->w,
                         &r->edge, &r->sc, &r->cyc, dir, sdir, run_progress_frame,
                         &r->progress, encoders };
  int rc = run_frames(&job, ctx->quiet);
  if (rc != EXIT_OK) {
    ctx->render_worst = rc; /* later cases still solve, but draw nothing more */
    run_progress_error(ctx->prog, &r->progress,
                       rc == EXIT_RENDER ? "render failure (frames or video)"
                                         : "bad render options");
  }
}

/* run_pool's finish: on the main thread, in case order. Nonzero: stop the run (a file
 * could not be written). */
static int finish_case(size_t i, void *ctx_)
{
  run_ctx *ctx = ctx_;
  case_result *r = &ctx->cases[i];
  if (!ctx->quiet)
    report_case(r);
  if (r->status != BRISTLE_OK && r->status != BRISTLE_EINTERRUPTED && ctx->worst == EXIT_OK)
    ctx->worst = cli_exit_code(r->status);
  char dir[4400], sdir[4400];
  snprintf(dir, sizeof dir, "%s/%s", ctx->work, r->c.name);
  snprintf(sdir, sizeof sdir, "%s/%s", ctx->shown, r->c.name);
  int err = io_mkdir_p(dir);
  if (err) {
    run_error(ctx->prog, &r->progress, "cannot create %s: %s", sdir, strerror(err));
    ctx->io_failed = 1;
  } else if (write_case_files(ctx, r, dir, sdir)) {
    ctx->io_failed = 1;
  }
  if (!ctx->io_failed && r->cyc.failed && r->cyc.failed != BRISTLE_EINTERRUPTED && r->cyc.n >= 1 &&
      r->cyc.n < r->c.nloads && !g_stop)
    write_debug_bundle(ctx, r, dir, sdir);
  if (!ctx->io_failed && r->c.render.enabled && r->w && ctx->render_worst == EXIT_OK && !g_stop)
    draw_case_frames(ctx, r, dir, sdir);
  bristle_solver_free(r->w);
  r->w = NULL;
  bristle_cycle_free(&r->cyc); /* a large sweep keeps only its summaries */
  return ctx->io_failed;
}

static void install_handlers(struct sigaction *old_int, struct sigaction *old_term)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; /* file writes are never cut short by EINTR */
  sigaction(SIGINT, &sa, old_int);
  sigaction(SIGTERM, &sa, old_term);
}

static void restore_handlers(const struct sigaction *old_int, const struct sigaction *old_term)
{
  sigaction(SIGINT, old_int, NULL);
  sigaction(SIGTERM, old_term, NULL);
}

/* A refused scene's diagnostics, and figures that cannot be drawn, also go to the log. */
static void log_error(void *prog, const char *message)
{
  run_progress_error(prog, NULL, message);
}

typedef struct {
  const char *path, *out, *log_path;
  int quiet, force;
  int jobs;                 /* 0: the number of cores */
  int shard_index, shard_count;
} run_options;

/* "K/N" with 1 <= K <= N. */
static int parse_shard(const char *s, int *k, int *n)
{
  char *end;
  long a = strtol(s, &end, 10);
  if (end == s || *end != '/')
    return 0;
  const char *t = end + 1;
  long b = strtol(t, &end, 10);
  if (end == t || *end || b < 1 || b > 1000000 || a < 1 || a > b)
    return 0;
  *k = (int)a;
  *n = (int)b;
  return 1;
}

static int parse_jobs(const char *s, int *jobs)
{
  char *end;
  long v = strtol(s, &end, 10);
  if (end == s || *end || v < 0 || v > 256)
    return 0;
  *jobs = (int)v;
  return 1;
}

static const char run_usage[] =
  "usage: bristle run SCENE [-o DIR] [--force] [--quiet] [--log-json FILE|-] [--jobs N]\n"
  "                         [--shard K/N]\n";

static int parse_run_options(int argc, char **argv, run_options *o)
{
  *o = (run_options){ .out = "out", .shard_index = 1, .shard_count = 1 };
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "-o") == 0 && i + 1 < argc)
      o->out = argv[++i];
    else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0)
      o->quiet = 1;
    else if (strcmp(a, "--force") == 0 || strcmp(a, "-f") == 0)
      o->force = 1;
    else if (strcmp(a, "--log-json") == 0 && i + 1 < argc)
      o->log_path = argv[++i];
    else if ((strcmp(a, "--jobs") == 0 || strcmp(a, "-j") == 0) && i + 1 < argc) {
      if (!parse_jobs(argv[++i], &o->jobs)) {
        fprintf(stderr, "bristle run: --jobs '%s': expected a whole number 0..256 (0: one per "
                "core)\n", argv[i]);
        return EXIT_BADINPUT;
      }
    } else if (strcmp(a, "--shard") == 0 && i + 1 < argc) {
      if (!parse_shard(argv[++i], &o->shard_index, &o->shard_count)) {
        fprintf(stderr, "bristle run: --shard '%s': expected K/N with 1 <= K <= N (e.g. 2/8: "
                "the second of 8 parts)\n", argv[i]);
        return EXIT_BADINPUT;
      }
    } else if (!o->path && a[0] != '-')
      o->path = a;
    else {
      fprintf(stderr, "bristle run: unexpected argument '%s'\n%s", a, run_usage);
      return EXIT_BADINPUT;
    }
  }
  if (!o->path) {
    fputs(run_usage, stderr);
    return EXIT_BADINPUT;
  }
  if (!o->jobs)
    o->jobs = run_pool_default_jobs();
  return EXIT_OK;
}

/* The cases of this shard: i = K-1, K-1+N, ... (interleaved, so that a sweep's costly
 * corner is spread over the shards). Returns how many. */
static size_t shard_cases(case_result *cases, size_t total, int k, int n)
{
  size_t m = 0;
  for (size_t i = (size_t)(k - 1); i < total; i += (size_t)n)
    cases[m++].index = i;
  return m;
}

/* summary.json, then the [plot] figures. */
static void write_run_summary(run_ctx *ctx, const run_options *o, size_t nrun, int interrupted,
                              const bristle_case *first)
{
  char digest[32];
  cli_file_digest(o->path, digest, sizeof digest);
  summary_ctx sc = { o->path, digest, bristle_scene_title(ctx->scene), ctx->cases, nrun,
                     bristle_scene_case_count(ctx->scene), o->shard_index, o->shard_count,
                     interrupted, 0 };
  char file[4400], sfile[4400];
  snprintf(file, sizeof file, "%s/summary.json", ctx->work);
  snprintf(sfile, sizeof sfile, "%s/summary.json", ctx->shown);
  if (write_file(ctx->prog, NULL, file, sfile, summary_body, &sc) != EXIT_OK) {
    ctx->io_failed = 1;
    return;
  }
  if (sc.nonfinite) {
    run_error(ctx->prog, NULL, "internal error: a non-finite value reached summary.json");
    ctx->worst = ctx->worst ? ctx->worst : 1;
  }
  if (first->plot.enabled && !interrupted) {
    int rc = cli_write_plots("run", ctx->work, ctx->shown, &first->plot, o->quiet, log_error,
                             ctx->prog);
    if (rc == EXIT_BADINPUT)
      ctx->io_failed = 1;
    else if (rc != EXIT_OK && ctx->render_worst == EXIT_OK)
      ctx->render_worst = rc;
  }
}

/* Rename the run into place (or remove it after a failed write); the exit code. */
static int commit_run(run_ctx *ctx, io_outdir *od, int interrupted, int quiet)
{
  char msg[1200] = "";
  int worst = ctx->worst;
  if (ctx->io_failed) {
    io_outdir_abort(od);
    fprintf(stderr, "bristle run: nothing written (the temporary directory is removed; %s is "
            "as it was)\n", ctx->shown);
    return EXIT_BADINPUT;
  }
  if (io_outdir_commit(od, msg, sizeof msg) != 0) {
    run_error(ctx->prog, NULL, "%s", msg);
    return EXIT_BADINPUT;
  }
  if (!quiet)
    fprintf(stderr, "bristle run: wrote %s%s\n", ctx->shown, interrupted ? " (interrupted)" : "");
  if (ctx->render_worst != EXIT_OK && (worst == EXIT_OK || ctx->render_worst == EXIT_BADINPUT))
    worst = ctx->render_worst;
  return interrupted ? EXIT_INTERRUPTED : worst;
}

/* Checks before anything is solved: the build has what the scene asks for, the output
 * directory can be begun. EXIT_OK or the exit code (already reported). */
static int prepare_run(const run_options *o, const bristle_case *first, run_progress *prog,
                       io_outdir *od)
{
  char msg[1200] = "";
  if (run_frames_check(o->path, first) != EXIT_OK || cli_plots_check(o->path, first) != EXIT_OK) {
    run_progress_error(prog, NULL, "the scene asks for a part this build does not have");
    return EXIT_BADINPUT;
  }
  if (io_outdir_begin(od, o->out, o->force, msg, sizeof msg) != 0) {
    run_error(prog, NULL, "%s", msg);
    return EXIT_BADINPUT;
  }
  return EXIT_OK;
}

static void free_cases(case_result *cases, size_t n)
{
  for (size_t i = 0; cases && i < n; i++) {
    bristle_solver_free(cases[i].w);
    bristle_cycle_free(&cases[i].cyc);
    free(cases[i].slips);
  }
  free(cases);
}

int cmd_run(int argc, char **argv)
{
  run_options o;
  int code = parse_run_options(argc, argv, &o);
  if (code != EXIT_OK)
    return code;
  run_progress prog;
  int err = run_progress_init(&prog, o.quiet, o.log_path);
  if (err) {
    fprintf(stderr, "bristle run: cannot write the log %s: %s\n", o.log_path, strerror(err));
    return EXIT_BADINPUT;
  }
  int load_code;
  bristle_scene *scene = cli_load_scene_reporting(o.path, &load_code, log_error, &prog);
  size_t total = scene ? bristle_scene_case_count(scene) : 0;
  case_result *cases = scene ? calloc(total, sizeof *cases) : NULL;
  bristle_case first; /* [render] and [plot] are never swept: case 0 speaks for all */
  io_outdir od;
  if (!scene) {
    code = EXIT_BADINPUT;
  } else if (!cases) {
    run_error(&prog, NULL, "out of memory");
    code = 1;
  } else {
    bristle_scene_case(scene, 0, &first);
    code = prepare_run(&o, &first, &prog, &od);
  }
  if (code != EXIT_OK) {
    run_progress_run_end(&prog, code, 0, o.out, 0);
    run_progress_close(&prog);
    free(cases);
    bristle_scene_free(scene);
    return code;
  }
  size_t n = shard_cases(cases, total, o.shard_index, o.shard_count);
  run_ctx ctx = { o.path, scene, cases, o.quiet, &prog, od.tmp, od.target, o.jobs,
                  EXIT_OK, EXIT_OK, 0 };
  g_stop = 0;
  struct sigaction old_int, old_term;
  install_handlers(&old_int, &old_term);
  run_progress_run_start(&prog, o.path, ctx.shown, n);
  if (!o.quiet && !first.render.enabled)
    fprintf(stderr, "bristle run: frames: none (%s)\n",
            first.render.line ? "[render] enabled = false" : "the scene has no [render] section");
  if (!o.quiet && o.shard_count > 1)
    fprintf(stderr, "bristle run: shard %d/%d: %zu of the scene's %zu cases\n", o.shard_index,
            o.shard_count, n, total);
  run_pool pool = { n, o.jobs, solve_case, finish_case, &ctx, &g_stop };
  size_t nrun = run_pool_run(&pool);
  int interrupted = g_stop != 0;
  if (interrupted)
    fprintf(stderr, "bristle run: interrupted (%s): %zu of %zu cases run, the last ones stopped "
            "at an increment boundary; writing what was reached\n",
            g_stop == SIGTERM ? "SIGTERM" : "SIGINT", nrun, n);
  if (!ctx.io_failed)
    write_run_summary(&ctx, &o, nrun, interrupted, &first);
  int worst = commit_run(&ctx, &od, interrupted, o.quiet);
  run_progress_run_end(&prog, worst, interrupted, ctx.shown, nrun);
  run_progress_close(&prog);
  restore_handlers(&old_int, &old_term);
  free_cases(cases, total);
  bristle_scene_free(scene);
  return worst;
}
