/*
 * run_frames.h — private to `bristle run`: the frames of a case's cycle ([render]).
 *
 * cmd_run.c calls run_frames_check() once before solving anything (a scene that asks
 * for frames in a build that cannot draw them is bad input, exit 2, FILE:LINE), and
 * run_frames() per case after bristle_cycle_run, while the case's solver workspace is
 * still alive (the shapes are sampled from it). Nothing here runs, and no GL context
 * is created, for a scene without an enabled [render] section.
 */
#ifndef BRISTLE_RUN_FRAMES_H
#define BRISTLE_RUN_FRAMES_H

#include "bristle/bristle.h"

typedef struct {
  const char *scene_path;     /* for messages */
  const bristle_case *c;      /* c->render: the settings */
  size_t ncases;              /* > 1: the case name goes into the text panel */
  bristle_solver *w;          /* the case's workspace (the edge of the cycle) */
  const bristle_edge *edge;
  const bristle_scales *sc;
  const bristle_cycle *cyc;   /* the traced cycle (what converged, also after a failure) */
  const char *case_dir;       /* OUT/<case>: frames go to OUT/<case>/frames/ */
  const char *shown_dir;      /* the case directory messages name (NULL: case_dir); bristle
                                 run writes into a temporary renamed to OUT at the end */
  void (*on_frame)(size_t done, size_t total, void *ctx); /* after each frame (may be NULL) */
  void *on_frame_ctx;
  int encoders;               /* PNG encoder threads (clamped to 1 .. BRISTLE_RENDER_MAX_ENCODERS);
                                 composite frames have one writer */
} run_frames_job;

/* EXIT_OK, or EXIT_BADINPUT after printing "SCENE:LINE: ..." (no renderer in this
 * build, or the scene's backend is not compiled in). */
int run_frames_check(const char *scene_path, const bristle_case *c);

/* Render the frames of one case (and the video); prints one line per case unless
 * quiet. EXIT_OK (also when ffmpeg is missing: one line, frames kept), EXIT_RENDER
 * (a GL, PNG or ffmpeg failure: the message names it; frames written stay valid), or
 * EXIT_BADINPUT (bad renderer options, e.g. BRISTLE_GL_BACKEND). */
int run_frames(const run_frames_job *job, int quiet);

/* Width of the loop panel beside a frame of this height ([render] panel = loop):
 * round(1.25 height), even. */
int run_frames_panel_width(int height);

#endif
