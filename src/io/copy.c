/*
 * copy.c — cp -r of a run's case directory (io.h: io_copy_tree), for `bristle merge`.
 *
 * Files are hard-linked where possible: a merge of many shards then costs no disk and
 * no time, and is safe because nothing bristle writes is ever modified in place (files
 * are replaced by rename). Across file systems, or where links are not allowed, the
 * bytes are copied.
 */
#include "io/io.h"
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int fail(int err, const char *what, const char *path, char *msg, size_t msglen)
{
  snprintf(msg, msglen, "cannot %s %s: %s", what, path, strerror(err));
  return err;
}

static int copy_bytes(const char *src, const char *dst, mode_t mode, char *msg, size_t msglen)
{
  int in = open(src, O_RDONLY | O_CLOEXEC);
  if (in < 0)
    return fail(errno, "read", src, msg, msglen);
  int out = open(dst, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode & 0777);
  if (out < 0) {
    int err = errno;
    close(in);
    return fail(err, "create", dst, msg, msglen);
  }
  char buf[1 << 16];
  ssize_t got;
  int err = 0;
  while ((got = read(in, buf, sizeof buf)) > 0 && !err) {
    for (ssize_t off = 0; off < got;) {
      ssize_t put = write(out, buf + off, (size_t)(got - off));
      if (put < 0) {
        if (errno == EINTR)
          continue;
        err = fail(errno, "write", dst, msg, msglen);
        break;
      }
      off += put;
    }
  }
  if (got < 0 && !err)
    err = fail(errno, "read", src, msg, msglen);
  close(in);
  if (close(out) != 0 && !err)
    err = fail(errno, "write", dst, msg, msglen);
  return err;
}

static int copy_file(const char *src, const char *dst, mode_t mode, char *msg, size_t msglen)
{
  if (link(src, dst) == 0)
    return 0;
  if (errno == EEXIST)
    return fail(errno, "create", dst, msg, msglen);
  return copy_bytes(src, dst, mode, msg, msglen);
}

static int copy_at(const char *src, const char *dst, int depth, char *msg, size_t msglen)
{
  struct stat st;
  if (lstat(src, &st) != 0)
    return fail(errno, "read", src, msg, msglen);
  if (S_ISLNK(st.st_mode))
    return fail(ELOOP, "copy the symbolic link", src, msg, msglen);
  if (S_ISREG(st.st_mode))
    return copy_file(src, dst, st.st_mode, msg, msglen);
  if (!S_ISDIR(st.st_mode))
    return fail(EINVAL, "copy the special file", src, msg, msglen);
  if (depth > 64)
    return fail(ELOOP, "copy (too deep)", src, msg, msglen);
  if (mkdir(dst, 0777) != 0)
    return fail(errno, "create", dst, msg, msglen);
  DIR *d = opendir(src);
  if (!d)
    return fail(errno, "read", src, msg, msglen);
  int err = 0;
  struct dirent *e;
  while (!err && (e = readdir(d)) != NULL) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
      continue;
    char s[4096], t[4096];
    if ((size_t)snprintf(s, sizeof s, "%s/%s", src, e->d_name) >= sizeof s ||
        (size_t)snprintf(t, sizeof t, "%s/%s", dst, e->d_name) >= sizeof t)
      err = fail(ENAMETOOLONG, "copy", src, msg, msglen);
    else
      err = copy_at(s, t, depth + 1, msg, msglen);
  }
  closedir(d);
  return err;
}

int io_copy_tree(const char *src, const char *dst, char *msg, size_t msglen)
{
  return copy_at(src, dst, 0, msg, msglen);
}
