/*
 * fuzz_csv.c — libFuzzer harness for the CSV reader `bristle plot` and `bristle merge` use
 * (src/io/read.h: io_csv_parse and its accessors).
 *
 * Any input must give either a table or a message naming the file: never a crash, a
 * leak, undefined behaviour or a hang. For a table that parses, every column is looked
 * up by its header name and converted to numbers, and every cell is read, as the plot
 * kinds do with steps.csv / path.csv.
 *
 *   CC=clang cmake -S . -B build-fuzz -DBRISTLE_FUZZ=ON -DBRISTLE_WITH_RENDER=OFF
 *   cmake --build build-fuzz --target fuzz_csv
 *   ./build-fuzz/fuzz_csv -max_total_time=60 CORPUS_DIR tests/fuzz/seeds/csv
 *
 * A crash it finds goes into tests/fuzz/regressions/csv/; ctest replays them all
 * (test_fuzz_regressions).
 */
#include "io/read.h"
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > (size_t)1 << 20)
    return 0;
  /* not NUL-terminated on purpose: the reader is given a length */
  char *text = malloc(size ? size : 1);
  if (!text)
    return 0;
  memcpy(text, data, size);
  io_csv csv;
  char err[512];
  if (io_csv_parse("fuzz.csv", text, size, &csv, sizeof err, err) == 0) {
    double *col = malloc((csv.nrows ? csv.nrows : 1) * sizeof *col);
    for (size_t c = 0; c < csv.ncols && col; c++) {
      const char *name = csv.pool + csv.cell[c];
      int k = io_csv_col(&csv, name);
      if (k < 0 || (size_t)k > c)
        abort(); /* a header name must be found, at its first occurrence */
      (void)io_csv_numbers(&csv, name, col, sizeof err, err);
      for (size_t r = 0; r < csv.nrows; r++)
        (void)strlen(io_csv_cell(&csv, r, (int)c));
    }
    (void)io_csv_col(&csv, "no such column");
    (void)io_csv_numbers(&csv, "no such column", col, sizeof err, err);
    free(col);
    io_csv_free(&csv);
  } else if (strncmp(err, "fuzz.csv", 8) != 0) {
    abort(); /* every refusal names the file */
  }
  free(text);
  return 0;
}
