/* json.c — the streaming JSON writer of io.h. */
#include "io/io.h"
#include <math.h>

static void indent(io_json *j)
{
  if (!j->pretty)
    return;
  fputc('\n', j->fp);
  for (int i = 0; i < j->depth; i++)
    fputs("  ", j->fp);
}

static void write_escaped(FILE *fp, const char *s)
{
  fputc('"', fp);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\')
      fprintf(fp, "\\%c", *p);
    else if (*p == '\n')
      fputs("\\n", fp);
    else if (*p == '\t')
      fputs("\\t", fp);
    else if (*p < 0x20)
      fprintf(fp, "\\u%04x", *p);
    else
      fputc(*p, fp);
  }
  fputc('"', fp);
}

/* Separator, indentation and key before a value. */
static void lead(io_json *j, const char *key)
{
  if (j->depth > 0) {
    if (!j->first[j->depth])
      fputc(',', j->fp);
    j->first[j->depth] = 0;
    indent(j);
  }
  if (key) {
    write_escaped(j->fp, key);
    fputs(j->pretty ? ": " : ":", j->fp);
  }
}

void io_json_init(io_json *j, FILE *fp, int pretty)
{
  *j = (io_json){ .fp = fp, .pretty = pretty };
}

static void open_container(io_json *j, const char *key, char c)
{
  lead(j, key);
  fputc(c, j->fp);
  if (j->depth < 31)
    j->depth++;
  j->first[j->depth] = 1;
}

static void close_container(io_json *j, char c)
{
  int empty = j->first[j->depth];
  if (j->depth > 0)
    j->depth--;
  if (!empty)
    indent(j);
  fputc(c, j->fp);
}

void io_json_begin_object(io_json *j, const char *key) { open_container(j, key, '{'); }
void io_json_end_object(io_json *j) { close_container(j, '}'); }
void io_json_begin_array(io_json *j, const char *key) { open_container(j, key, '['); }
void io_json_end_array(io_json *j) { close_container(j, ']'); }

void io_json_number(io_json *j, const char *key, double v)
{
  lead(j, key);
  if (!isfinite(v)) {
    j->nonfinite = 1;
    fputs("null", j->fp);
    return;
  }
  fprintf(j->fp, "%.17g", v);
}

void io_json_fixed(io_json *j, const char *key, double v, int decimals)
{
  lead(j, key);
  if (!isfinite(v)) {
    j->nonfinite = 1;
    fputs("null", j->fp);
    return;
  }
  fprintf(j->fp, "%.*f", decimals, v);
}

void io_json_int(io_json *j, const char *key, long v)
{
  lead(j, key);
  fprintf(j->fp, "%ld", v);
}

void io_json_bool(io_json *j, const char *key, int v)
{
  lead(j, key);
  fputs(v ? "true" : "false", j->fp);
}

void io_json_string(io_json *j, const char *key, const char *s)
{
  lead(j, key);
  write_escaped(j->fp, s ? s : "");
}

void io_json_null(io_json *j, const char *key)
{
  lead(j, key);
  fputs("null", j->fp);
}

void io_json_finish(io_json *j) { fputc('\n', j->fp); }
