/*
 * backend_osmesa.c — OSMesa GL 3.3 core context on a 1x1 dummy colour buffer.
 * All drawing goes to the renderer's FBOs; the dummy buffer only satisfies
 * OSMesaMakeCurrent. Compiled only with BRISTLE_RENDER_OSMESA.
 *
 * libOSMesa is loaded with dlopen when the first context is made, not linked: it
 * brings LLVM, whose loading costs ~0.1 s at every process start, and most runs
 * (no [render], plot, merge, check, solve) never draw. RTLD_NODELETE keeps it loaded
 * once loaded, so the cases of a sweep do not load it again.
 */
#include "render/render_backend.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

#ifdef BRISTLE_RENDER_OSMESA
#include <GL/osmesa.h>

/* the entry points, typed from the header */
typedef struct {
  __typeof__(&OSMesaCreateContextAttribs) create;
  __typeof__(&OSMesaMakeCurrent) make_current;
  __typeof__(&OSMesaDestroyContext) destroy;
} osmesa_api;

typedef struct {
  render_backend base;   /* first: the interface */
  osmesa_api api;
  OSMesaContext ctx;
  unsigned char dummy[4 * 4];
} osmesa_backend;

/* get_proc has no backend argument: it resolves through the loaded library itself */
static gl_proc osmesa_get_proc(const char *name)
{
  void *lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_NOLOAD);
  if (!lib)
    lib = dlopen("libOSMesa.so", RTLD_NOW | RTLD_NOLOAD);
  if (!lib)
    return NULL;
  __typeof__(&OSMesaGetProcAddress) get = (__typeof__(get))dlsym(lib, "OSMesaGetProcAddress");
  gl_proc p = get ? (gl_proc)get(name) : NULL;
  dlclose(lib); /* only the NOLOAD reference: the library stays (RTLD_NODELETE) */
  return p;
}

static int load_osmesa(osmesa_api *api, char *msg, size_t msg_len)
{
  void *lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!lib)
    lib = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (!lib) {
    snprintf(msg, msg_len, "cannot load libOSMesa.so.8 (apt-get install libosmesa6): %s",
             dlerror());
    return BRISTLE_ERENDER;
  }
  api->create = (__typeof__(api->create))dlsym(lib, "OSMesaCreateContextAttribs");
  api->make_current = (__typeof__(api->make_current))dlsym(lib, "OSMesaMakeCurrent");
  api->destroy = (__typeof__(api->destroy))dlsym(lib, "OSMesaDestroyContext");
  /* OSMesaGetProcAddress is looked up by osmesa_get_proc, which has no backend to keep it */
  if (!api->create || !api->make_current || !api->destroy ||
      !dlsym(lib, "OSMesaGetProcAddress")) {
    snprintf(msg, msg_len, "libOSMesa lacks OSMesaCreateContextAttribs (Mesa >= 11.2 needed)");
    return BRISTLE_ERENDER;
  }
  return BRISTLE_OK;
}

static int osmesa_make_current(render_backend *b)
{
  osmesa_backend *o = (osmesa_backend *)b;
  return o->api.make_current(o->ctx, o->dummy, GL_UNSIGNED_BYTE, 1, 1) ? 0 : -1;
}

static void osmesa_destroy(render_backend *b)
{
  osmesa_backend *o = (osmesa_backend *)b;
  if (!o)
    return;
  if (o->ctx)
    o->api.destroy(o->ctx);
  free(o);
}

int render_backend_osmesa_create(render_backend **out, char *msg, size_t msg_len)
{
  *out = NULL;
  osmesa_backend *o = calloc(1, sizeof *o);
  if (!o)
    return BRISTLE_ENOMEM;
  int st = load_osmesa(&o->api, msg, msg_len);
  if (st != BRISTLE_OK) {
    free(o);
    return st;
  }
  const int attribs[] = {
    OSMESA_FORMAT, OSMESA_RGBA,
    OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
    OSMESA_PROFILE, OSMESA_CORE_PROFILE,
    OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3,
    0
  };
  o->ctx = o->api.create(attribs, NULL);
  if (!o->ctx) {
    snprintf(msg, msg_len, "OSMesaCreateContextAttribs: no OpenGL 3.3 core context "
             "(is libosmesa6 from Mesa installed?)");
    free(o);
    return BRISTLE_ERENDER;
  }
  o->base.name = "osmesa";
  o->base.make_current = osmesa_make_current;
  o->base.destroy = osmesa_destroy;
  o->base.get_proc = osmesa_get_proc;
  if (osmesa_make_current(&o->base) != 0) {
    snprintf(msg, msg_len, "OSMesaMakeCurrent failed");
    osmesa_destroy(&o->base);
    return BRISTLE_ERENDER;
  }
  *out = &o->base;
  return BRISTLE_OK;
}

#else

int render_backend_osmesa_create(render_backend **out, char *msg, size_t msg_len)
{
  *out = NULL;
  snprintf(msg, msg_len, "this build has no OSMesa backend");
  return BRISTLE_EINVAL;
}

#endif
