/*
 * fuzz_json.c — libFuzzer harness for the JSON reader `bristle plot` and `bristle merge` use
 * (src/io/read.h: io_jdoc_parse and its accessors).
 *
 * Any input must give either a document or a message naming the file: never a crash, a
 * leak, undefined behaviour, unbounded recursion or a hang. For a document that parses,
 * every node is visited through the accessors (count, at, get by each member's own key,
 * number, string), and the members plot_run_load reads from summary.json are looked up.
 *
 *   CC=clang cmake -S . -B build-fuzz -DBRISTLE_FUZZ=ON -DBRISTLE_WITH_RENDER=OFF
 *   cmake --build build-fuzz --target fuzz_json
 *   ./build-fuzz/fuzz_json -max_total_time=60 CORPUS_DIR tests/fuzz/seeds/json
 *
 * A crash it finds goes into tests/fuzz/regressions/json/; ctest replays them all
 * (test_fuzz_regressions).
 */
#include "io/read.h"
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static size_t visited;

static void visit(const io_jdoc *js, size_t node, int depth)
{
  if (node == IO_J_NONE)
    return;
  if (node >= js->n || depth > IO_JDOC_MAX_DEPTH + 1)
    abort(); /* a node index out of range, or nesting past the limit */
  visited++;
  const io_jdoc_node *nd = &js->nodes[node];
  (void)io_jdoc_number(js, node, 0);
  (void)strlen(io_jdoc_string(js, node, ""));
  if (nd->type != IO_J_ARRAY && nd->type != IO_J_OBJECT)
    return;
  size_t n = io_jdoc_count(js, node), k = 0;
  for (size_t c = nd->first; c != IO_J_NONE; c = js->nodes[c].next, k++) {
    if (k >= n || (k < 256 && io_jdoc_at(js, node, k) != c))
      abort(); /* count and at() agree with the sibling chain (at() is O(k): the first 256) */
    if (nd->type == IO_J_OBJECT && k < 256) {
      const char *key = js->pool + js->nodes[c].key;
      if (io_jdoc_get(js, node, key) == IO_J_NONE)
        abort(); /* a member is found by its own key */
    }
    visit(js, c, depth + 1);
  }
  if (k != n || io_jdoc_at(js, node, n) != IO_J_NONE)
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > (size_t)1 << 20)
    return 0;
  char *text = malloc(size ? size : 1);
  if (!text)
    return 0;
  memcpy(text, data, size);
  io_jdoc js;
  char err[512];
  if (io_jdoc_parse("fuzz.json", text, size, &js, sizeof err, err) == 0) {
    visited = 0;
    visit(&js, 0, 0);
    /* what plot_run_load asks of summary.json */
    size_t cases = io_jdoc_get(&js, 0, "cases");
    (void)io_jdoc_string(&js, io_jdoc_get(&js, io_jdoc_get(&js, 0, "units"), "length"), "");
    for (size_t k = 0; k < io_jdoc_count(&js, cases) && k < 64; k++) {
      size_t c = io_jdoc_at(&js, cases, k);
      (void)io_jdoc_string(&js, io_jdoc_get(&js, c, "name"), NULL);
      (void)io_jdoc_number(&js, io_jdoc_get(&js, io_jdoc_get(&js, c, "scales"), "force"), 0);
    }
    (void)io_jdoc_get(&js, IO_J_NONE, "x");
    (void)io_jdoc_at(&js, IO_J_NONE, 0);
    (void)io_jdoc_count(&js, IO_J_NONE);
    io_jdoc_free(&js);
  } else if (strncmp(err, "fuzz.json", 9) != 0) {
    abort();
  }
  free(text);
  return 0;
}
