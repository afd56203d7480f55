/*
 * read.c — bounded CSV and JSON readers (read.h). Every failure is a message naming
 * FILE:LINE, never a crash.
 */
#include "io/read.h"
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int io_err(size_t errlen, char *err, const char *fmt, ...)
{
  if (err && errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
  }
  return 1;
}

/* Read a whole regular file, at most IO_READ_MAX_FILE bytes, NUL-terminated. */
static char *slurp(const char *path, size_t *len, size_t errlen, char *err)
{
  struct stat st;
  if (stat(path, &st) != 0) {
    io_err(errlen, err, "%s: %s", path, strerror(errno));
    return NULL;
  }
  if (!S_ISREG(st.st_mode)) {
    io_err(errlen, err, "%s: not a regular file", path);
    return NULL;
  }
  if ((uintmax_t)st.st_size > IO_READ_MAX_FILE) {
    io_err(errlen, err, "%s: file too large (%jd bytes; at most %zu)", path, (intmax_t)st.st_size,
            IO_READ_MAX_FILE);
    return NULL;
  }
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    io_err(errlen, err, "%s: %s", path, strerror(errno));
    return NULL;
  }
  size_t cap = (size_t)st.st_size + 1;
  char *buf = malloc(cap);
  if (!buf) {
    fclose(fp);
    io_err(errlen, err, "%s: out of memory", path);
    return NULL;
  }
  size_t n = fread(buf, 1, cap - 1, fp);
  int bad = ferror(fp);
  fclose(fp);
  if (bad) {
    free(buf);
    io_err(errlen, err, "%s: read error", path);
    return NULL;
  }
  buf[n] = '\0';
  *len = n;
  return buf;
}

/* ---- CSV ------------------------------------------------------------------ */

void io_csv_free(io_csv *csv)
{
  if (!csv)
    return;
  free(csv->pool);
  free(csv->cell);
  free(csv->line);
  memset(csv, 0, sizeof *csv);
}

int io_csv_parse(const char *name, const char *text, size_t len, io_csv *csv, size_t errlen,
                   char *err)
{
  memset(csv, 0, sizeof *csv);
  snprintf(csv->name, sizeof csv->name, "%s", name ? name : "(csv)");
  if (!text || len == 0)
    return io_err(errlen, err, "%s:1: empty file (expected a header line)", csv->name);
  if (len > IO_READ_MAX_FILE)
    return io_err(errlen, err, "%s: too large", csv->name);
  /* upper bounds: rows <= newlines + 1, cells <= len + rows */
  size_t lines = 1;
  for (size_t i = 0; i < len; i++)
    if (text[i] == '\n')
      lines++;
  csv->pool = malloc(len + lines + 1);
  csv->line = malloc(lines * sizeof *csv->line);
  if (!csv->pool || !csv->line) {
    io_csv_free(csv);
    return io_err(errlen, err, "%s: out of memory", name);
  }
  size_t pool_n = 0, cells_cap = 0, ncells = 0, row = 0;
  size_t lineno = 0;
  size_t pos = 0;
  while (pos < len) {
    lineno++;
    size_t end = pos;
    while (end < len && text[end] != '\n')
      end++;
    size_t next = end < len ? end + 1 : end;
    size_t l = end - pos;
    if (l > 0 && text[pos + l - 1] == '\r')
      l--;
    if (end - pos > IO_CSV_MAX_LINE) {
      io_csv_free(csv);
      return io_err(errlen, err, "%s:%zu: line longer than %zu bytes", name, lineno,
                     IO_CSV_MAX_LINE);
    }
    if (l == 0) { /* blank lines are skipped */
      pos = next;
      continue;
    }
    if (memchr(text + pos, '\0', l)) {
      io_csv_free(csv);
      return io_err(errlen, err, "%s:%zu: NUL byte in a text file", name, lineno);
    }
    /* split on commas (the writer never quotes; a quote is an error) */
    if (memchr(text + pos, '"', l)) {
      io_csv_free(csv);
      return io_err(errlen, err, "%s:%zu: quoted fields are not supported", name, lineno);
    }
    size_t ncol = 1;
    for (size_t i = 0; i < l; i++)
      if (text[pos + i] == ',')
        ncol++;
    if (row == 0) {
      if (ncol > IO_CSV_MAX_COLS) {
        io_csv_free(csv);
        return io_err(errlen, err, "%s:%zu: %zu columns (at most %d)", name, lineno, ncol,
                       IO_CSV_MAX_COLS);
      }
      csv->ncols = ncol;
    } else if (ncol != csv->ncols) {
      size_t nc = csv->ncols;
      io_csv_free(csv);
      return io_err(errlen, err, "%s:%zu: %zu fields, the header has %zu (truncated or malformed row)",
                     name, lineno, ncol, nc);
    }
    if (ncells + ncol > cells_cap) {
      size_t cap = cells_cap ? cells_cap * 2 : 256;
      while (cap < ncells + ncol)
        cap *= 2;
      size_t *c = realloc(csv->cell, cap * sizeof *c);
      if (!c) {
        io_csv_free(csv);
        return io_err(errlen, err, "%s: out of memory", name);
      }
      csv->cell = c;
      cells_cap = cap;
    }
    size_t start = pos;
    for (size_t i = 0; i <= l; i++) {
      if (i == l || text[pos + i] == ',') {
        size_t a = start, b = pos + i;
        while (a < b && (text[a] == ' ' || text[a] == '\t'))
          a++;
        while (b > a && (text[b - 1] == ' ' || text[b - 1] == '\t'))
          b--;
        csv->cell[ncells++] = pool_n;
        memcpy(csv->pool + pool_n, text + a, b - a);
        pool_n += b - a;
        csv->pool[pool_n++] = '\0';
        start = pos + i + 1;
      }
    }
    csv->line[row++] = lineno;
    pos = next;
  }
  if (row == 0) {
    io_csv_free(csv);
    return io_err(errlen, err, "%s:1: empty file (expected a header line)", name);
  }
  csv->nrows = row - 1;
  return 0;
}

int io_csv_read(const char *path, io_csv *csv, size_t errlen, char *err)
{
  size_t len = 0;
  memset(csv, 0, sizeof *csv);
  char *text = slurp(path, &len, errlen, err);
  if (!text)
    return 1;
  int r = io_csv_parse(path, text, len, csv, errlen, err);
  free(text);
  return r;
}

int io_csv_col(const io_csv *csv, const char *name)
{
  for (size_t c = 0; c < csv->ncols; c++)
    if (strcmp(csv->pool + csv->cell[c], name) == 0)
      return (int)c;
  return -1;
}

const char *io_csv_cell(const io_csv *csv, size_t row, int col)
{
  if (row >= csv->nrows || col < 0 || (size_t)col >= csv->ncols)
    return "";
  return csv->pool + csv->cell[(row + 1) * csv->ncols + (size_t)col];
}

int io_csv_numbers(const io_csv *csv, const char *name, double *out, size_t errlen, char *err)
{
  int c = io_csv_col(csv, name);
  if (c < 0)
    return io_err(errlen, err, "%s:%zu: no column '%s' in the header", csv->name,
                   csv->line ? csv->line[0] : (size_t)1, name);
  for (size_t r = 0; r < csv->nrows; r++) {
    const char *s = io_csv_cell(csv, r, c);
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v)) {
      return io_err(errlen, err, "%s:%zu: column '%s': '%.40s' is not a finite number", csv->name,
                     csv->line[r + 1], name, s);
    }
    out[r] = v;
  }
  return 0;
}

/* ---- JSON ----------------------------------------------------------------- */

typedef struct {
  const char *name;
  const char *s, *end, *p;
  io_jdoc *js;
  size_t errlen;
  char *err;
  int failed;
} jparser;

static void jpos(const jparser *P, size_t *line, size_t *col)
{
  *line = 1;
  *col = 1;
  for (const char *q = P->s; q < P->p && q < P->end; q++) {
    if (*q == '\n') {
      (*line)++;
      *col = 1;
    } else {
      (*col)++;
    }
  }
}

static size_t jfail(jparser *P, const char *what)
{
  if (!P->failed) {
    size_t line, col;
    jpos(P, &line, &col);
    io_err(P->errlen, P->err, "%s:%zu:%zu: %s", P->name, line, col, what);
    P->failed = 1;
  }
  return IO_J_NONE;
}

static void jws(jparser *P)
{
  while (P->p < P->end && (*P->p == ' ' || *P->p == '\t' || *P->p == '\n' || *P->p == '\r'))
    P->p++;
}

static size_t jnode(jparser *P, io_jdoc_type t)
{
  io_jdoc *js = P->js;
  if (js->n == js->cap) {
    size_t cap = js->cap ? js->cap * 2 : 64;
    io_jdoc_node *nn = realloc(js->nodes, cap * sizeof *nn);
    if (!nn)
      return jfail(P, "out of memory");
    js->nodes = nn;
    js->cap = cap;
  }
  io_jdoc_node *nd = &js->nodes[js->n];
  memset(nd, 0, sizeof *nd);
  nd->type = t;
  nd->key = nd->first = nd->next = nd->str = IO_J_NONE;
  return js->n++;
}

static int pool_put(jparser *P, const char *s, size_t n)
{
  io_jdoc *js = P->js;
  if (js->pool_n + n + 1 > js->pool_cap) {
    size_t cap = js->pool_cap ? js->pool_cap * 2 : 1024;
    while (cap < js->pool_n + n + 1)
      cap *= 2;
    char *np = realloc(js->pool, cap);
    if (!np)
      return 0;
    js->pool = np;
    js->pool_cap = cap;
  }
  memcpy(js->pool + js->pool_n, s, n);
  js->pool_n += n;
  return 1;
}

static void utf8_put(char *o, size_t *n, unsigned cp)
{
  if (cp < 0x80) {
    o[(*n)++] = (char)cp;
  } else if (cp < 0x800) {
    o[(*n)++] = (char)(0xC0 | (cp >> 6));
    o[(*n)++] = (char)(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    o[(*n)++] = (char)(0xE0 | (cp >> 12));
    o[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
    o[(*n)++] = (char)(0x80 | (cp & 0x3F));
  } else {
    o[(*n)++] = (char)(0xF0 | (cp >> 18));
    o[(*n)++] = (char)(0x80 | ((cp >> 12) & 0x3F));
    o[(*n)++] = (char)(0x80 | ((cp >> 6) & 0x3F));
    o[(*n)++] = (char)(0x80 | (cp & 0x3F));
  }
}

static int hex4(const char *p, unsigned *v)
{
  *v = 0;
  for (int i = 0; i < 4; i++) {
    char c = p[i];
    unsigned d = (c >= '0' && c <= '9') ? (unsigned)(c - '0')
                 : (c >= 'a' && c <= 'f') ? (unsigned)(c - 'a' + 10)
                 : (c >= 'A' && c <= 'F') ? (unsigned)(c - 'A' + 10)
                                          : 16u;
    if (d > 15)
      return 0;
    *v = *v * 16 + d;
  }
  return 1;
}

/* a string at P->p (which is '"'); its pool offset, or IO_J_NONE */
static size_t jstring(jparser *P)
{
  P->p++;
  size_t off = P->js->pool_n;
  char tmp[8];
  while (1) {
    if (P->p >= P->end)
      return jfail(P, "unterminated string");
    unsigned char c = (unsigned char)*P->p;
    if (c == '"') {
      P->p++;
      break;
    }
    if (c < 0x20)
      return jfail(P, "control character in a string");
    if (c == '\\') {
      if (P->p + 1 >= P->end)
        return jfail(P, "unterminated string");
      char e = P->p[1];
      size_t n = 0;
      const char *map = "\"\\/bfnrt", *rep = "\"\\/\b\f\n\r\t";
      const char *m = strchr(map, e);
      if (e && m) {
        tmp[n++] = rep[m - map];
        P->p += 2;
      } else if (e == 'u') {
        unsigned cp;
        if (P->end - P->p < 6 || !hex4(P->p + 2, &cp))
          return jfail(P, "bad \\u escape");
        P->p += 6;
        if (cp >= 0xD800 && cp < 0xDC00) {
          unsigned lo;
          if (P->end - P->p >= 6 && P->p[0] == '\\' && P->p[1] == 'u' && hex4(P->p + 2, &lo) &&
              lo >= 0xDC00 && lo < 0xE000) {
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            P->p += 6;
          } else {
            cp = 0xFFFD;
          }
        } else if (cp >= 0xDC00 && cp < 0xE000) {
          cp = 0xFFFD;
        }
        if (cp == 0)
          cp = 0xFFFD; /* no NULs inside C strings */
        utf8_put(tmp, &n, cp);
      } else {
        return jfail(P, "bad escape in a string");
      }
      if (!pool_put(P, tmp, n))
        return jfail(P, "out of memory");
      continue;
    }
    if (!pool_put(P, P->p, 1))
      return jfail(P, "out of memory");
    P->p++;
  }
  if (!pool_put(P, "", 1))
    return jfail(P, "out of memory");
  return off;
}

static size_t jvalue(jparser *P, int depth);

static size_t jcontainer(jparser *P, int depth, int object)
{
  size_t me = jnode(P, object ? IO_J_OBJECT : IO_J_ARRAY);
  if (me == IO_J_NONE)
    return me;
  P->p++;
  jws(P);
  size_t last = IO_J_NONE;
  char close = object ? '}' : ']';
  if (P->p < P->end && *P->p == close) {
    P->p++;
    return me;
  }
  while (1) {
    size_t key = IO_J_NONE;
    jws(P);
    if (object) {
      if (P->p >= P->end || *P->p != '"')
        return jfail(P, "expected a string key");
      key = jstring(P);
      if (key == IO_J_NONE)
        return key;
      jws(P);
      if (P->p >= P->end || *P->p != ':')
        return jfail(P, "expected ':'");
      P->p++;
    }
    size_t v = jvalue(P, depth + 1);
    if (v == IO_J_NONE)
      return v;
    io_jdoc_node *nodes = P->js->nodes;
    nodes[v].key = key;
    if (last == IO_J_NONE)
      nodes[me].first = v;
    else
      nodes[last].next = v;
    nodes[me].count++;
    last = v;
    jws(P);
    if (P->p >= P->end)
      return jfail(P, object ? "unterminated object (truncated file?)" : "unterminated array (truncated file?)");
    if (*P->p == ',') {
      P->p++;
      continue;
    }
    if (*P->p == close) {
      P->p++;
      return me;
    }
    return jfail(P, object ? "expected ',' or '}'" : "expected ',' or ']'");
  }
}

static size_t jvalue(jparser *P, int depth)
{
  if (depth > IO_JDOC_MAX_DEPTH)
    return jfail(P, "nested too deeply");
  jws(P);
  if (P->p >= P->end)
    return jfail(P, "unexpected end of file (truncated?)");
  char c = *P->p;
  if (c == '{' || c == '[')
    return jcontainer(P, depth, c == '{');
  if (c == '"') {
    size_t s = jstring(P);
    if (s == IO_J_NONE)
      return s;
    size_t n = jnode(P, IO_J_STRING);
    if (n != IO_J_NONE)
      P->js->nodes[n].str = s;
    return n;
  }
  static const struct {
    const char *word;
    io_jdoc_type t;
    double v;
  } words[] = { { "true", IO_J_BOOL, 1 }, { "false", IO_J_BOOL, 0 }, { "null", IO_J_NULL, 0 } };
  for (int i = 0; i < 3; i++) {
    size_t l = strlen(words[i].word);
    if ((size_t)(P->end - P->p) >= l && strncmp(P->p, words[i].word, l) == 0) {
      P->p += l;
      size_t n = jnode(P, words[i].t);
      if (n != IO_J_NONE)
        P->js->nodes[n].num = words[i].v;
      return n;
    }
  }
  if (c == '-' || (c >= '0' && c <= '9')) {
    /* validate the JSON number grammar, then strtod a bounded copy */
    const char *q = P->p;
    if (q < P->end && *q == '-')
      q++;
    if (q >= P->end || !(*q >= '0' && *q <= '9'))
      return jfail(P, "bad number");
    if (*q == '0' && q + 1 < P->end && q[1] >= '0' && q[1] <= '9')
      return jfail(P, "bad number (leading zero)");
    while (q < P->end && *q >= '0' && *q <= '9')
      q++;
    if (q < P->end && *q == '.') {
      q++;
      if (q >= P->end || !(*q >= '0' && *q <= '9'))
        return jfail(P, "bad number");
      while (q < P->end && *q >= '0' && *q <= '9')
        q++;
    }
    if (q < P->end && (*q == 'e' || *q == 'E')) {
      q++;
      if (q < P->end && (*q == '+' || *q == '-'))
        q++;
      if (q >= P->end || !(*q >= '0' && *q <= '9'))
        return jfail(P, "bad number");
      while (q < P->end && *q >= '0' && *q <= '9')
        q++;
    }
    size_t l = (size_t)(q - P->p);
    if (l > 64)
      return jfail(P, "number too long");
    char buf[80];
    memcpy(buf, P->p, l);
    buf[l] = '\0';
    double v = strtod(buf, NULL);
    if (!isfinite(v))
      return jfail(P, "number out of range");
    P->p = q;
    size_t n = jnode(P, IO_J_NUMBER);
    if (n != IO_J_NONE)
      P->js->nodes[n].num = v;
    return n;
  }
  return jfail(P, "expected a value (NaN and Infinity are not JSON)");
}

void io_jdoc_free(io_jdoc *js)
{
  if (!js)
    return;
  free(js->nodes);
  free(js->pool);
  memset(js, 0, sizeof *js);
}

int io_jdoc_parse(const char *name, const char *text, size_t len, io_jdoc *js, size_t errlen,
                    char *err)
{
  memset(js, 0, sizeof *js);
  if (!text)
    return io_err(errlen, err, "%s:1:1: empty", name);
  jparser P = { name ? name : "(json)", text, text + len, text, js, errlen, err, 0 };
  size_t root = jvalue(&P, 0);
  if (root == IO_J_NONE) {
    io_jdoc_free(js);
    return 1;
  }
  jws(&P);
  if (P.p != P.end) {
    jfail(&P, "trailing characters after the JSON value");
    io_jdoc_free(js);
    return 1;
  }
  return 0;
}

int io_jdoc_read(const char *path, io_jdoc *js, size_t errlen, char *err)
{
  size_t len = 0;
  memset(js, 0, sizeof *js);
  char *text = slurp(path, &len, errlen, err);
  if (!text)
    return 1;
  int r = io_jdoc_parse(path, text, len, js, errlen, err);
  free(text);
  return r;
}

size_t io_jdoc_get(const io_jdoc *js, size_t obj, const char *key)
{
  if (obj == IO_J_NONE || obj >= js->n || js->nodes[obj].type != IO_J_OBJECT)
    return IO_J_NONE;
  for (size_t c = js->nodes[obj].first; c != IO_J_NONE; c = js->nodes[c].next)
    if (js->nodes[c].key != IO_J_NONE && strcmp(js->pool + js->nodes[c].key, key) == 0)
      return c;
  return IO_J_NONE;
}

size_t io_jdoc_at(const io_jdoc *js, size_t arr, size_t k)
{
  if (arr == IO_J_NONE || arr >= js->n ||
      (js->nodes[arr].type != IO_J_ARRAY && js->nodes[arr].type != IO_J_OBJECT))
    return IO_J_NONE;
  size_t c = js->nodes[arr].first;
  for (size_t i = 0; c != IO_J_NONE && i < k; i++)
    c = js->nodes[c].next;
  return c;
}

size_t io_jdoc_count(const io_jdoc *js, size_t node)
{
  if (node == IO_J_NONE || node >= js->n)
    return 0;
  return js->nodes[node].count;
}

double io_jdoc_number(const io_jdoc *js, size_t node, double dflt)
{
  if (node == IO_J_NONE || node >= js->n)
    return dflt;
  if (js->nodes[node].type == IO_J_NUMBER || js->nodes[node].type == IO_J_BOOL)
    return js->nodes[node].num;
  return dflt;
}

const char *io_jdoc_string(const io_jdoc *js, size_t node, const char *dflt)
{
  if (node == IO_J_NONE || node >= js->n || js->nodes[node].type != IO_J_STRING)
    return dflt;
  return js->pool + js->nodes[node].str;
}

void io_jdoc_write(const io_jdoc *js, size_t node, const char *key, io_json *j)
{
  const io_jdoc_node *nd = &js->nodes[node];
  switch (nd->type) {
  case IO_J_NULL: io_json_null(j, key); break;
  case IO_J_BOOL: io_json_bool(j, key, nd->num != 0); break;
  case IO_J_NUMBER: io_json_number(j, key, nd->num); break;
  case IO_J_STRING: io_json_string(j, key, js->pool + nd->str); break;
  case IO_J_ARRAY:
  case IO_J_OBJECT: {
    int obj = nd->type == IO_J_OBJECT;
    if (obj)
      io_json_begin_object(j, key);
    else
      io_json_begin_array(j, key);
    for (size_t c = nd->first; c != IO_J_NONE; c = js->nodes[c].next)
      io_jdoc_write(js, c, obj ? js->pool + js->nodes[c].key : NULL, j);
    if (obj)
      io_json_end_object(j);
    else
      io_json_end_array(j);
    break;
  }
  }
}
