/* common.c — helpers shared by the subcommands (cli.h). */
#include "cli/cli.h"
#include <stdio.h>

bristle_scene *cli_load_scene(const char *path, int *exit_code)
{
  return cli_load_scene_reporting(path, exit_code, NULL, NULL);
}

bristle_scene *cli_load_scene_reporting(const char *path, int *exit_code,
                                        void (*on_error)(void *ctx, const char *message),
                                        void *ctx)
{
  bristle_diag diag = { 0 };
  bristle_scene *scene = NULL;
  int status = bristle_scene_load(path, &scene, &diag);
  for (size_t i = 0; i < diag.count; i++) {
    if (status != BRISTLE_OK && on_error)
      on_error(ctx, diag.messages[i]);
    fprintf(stderr, "%s\n", diag.messages[i]);
  }
  bristle_diag_clear(&diag);
  if (status != BRISTLE_OK) {
    bristle_scene_free(scene);
    *exit_code = EXIT_BADINPUT;
    return NULL;
  }
  *exit_code = EXIT_OK;
  return scene;
}

int cli_exit_code(int status)
{
  switch (status) {
  case BRISTLE_OK: return EXIT_OK;
  case BRISTLE_EINVAL: return EXIT_BADINPUT;
  case BRISTLE_ERENDER: return EXIT_RENDER;
  case BRISTLE_ENOCONV:
  case BRISTLE_ELIFTOFF: return EXIT_NOCONV;
  case BRISTLE_EIO: return EXIT_BADINPUT;
  case BRISTLE_EINTERRUPTED: return EXIT_INTERRUPTED;
  default: return 1;
  }
}

void cli_dimensionalise(const bristle_equilibrium *eq, const bristle_edge *edge,
                        const bristle_scales *sc, cli_dimensional *d)
{
  d->P = eq->load * sc->force;
  d->F_N = eq->F_N * sc->force;
  d->f = eq->f * sc->force;
  d->dxi = eq->xi * sc->length;
  d->xi = (edge->xi0 + eq->xi) * sc->length;
  d->s1 = eq->s1 * sc->length;
  for (int i = 0; i < 3; i++)
    d->tip[i] = eq->tip[i] * sc->length;
}

void cli_file_digest(const char *path, char *out, size_t outlen)
{
  FILE *fp = fopen(path, "rb");
  if (outlen)
    out[0] = '\0';
  if (!fp)
    return;
  unsigned long long h = 1469598103934665603ULL; /* FNV-1a, 64 bits */
  unsigned char buf[8192];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, fp)) > 0)
    for (size_t i = 0; i < got; i++)
      h = (h ^ buf[i]) * 1099511628211ULL;
  int bad = ferror(fp);
  fclose(fp);
  if (!bad)
    snprintf(out, outlen, "fnv1a64:%016llx", h);
}
