// LD_PRELOAD shim for fsync_test.sh: logs every fsync, fdatasync and rename of a process (and of
// the children that inherit LD_PRELOAD) to $HERD_FSYNC_LOG, one line each, "PID fsync PATH" or
// "PID rename FROM TO", then does the real call. The log is opened O_APPEND per line, so that the
// lines of many processes never mix.
#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

void note(const char* line) {
  const char* log = getenv("HERD_FSYNC_LOG");
  if (!log) return;
  const int fd = open(log, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return;
  ssize_t ignored = write(fd, line, strlen(line));
  (void)ignored;
  close(fd);
}

void note_fd(const char* what, int fd) {
  char link[64], path[4096], line[4200];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  path[n > 0 ? n : 0] = '\0';
  snprintf(line, sizeof line, "%d %s %s\n", static_cast<int>(getpid()), what, path);
  note(line);
}

}  // namespace

extern "C" int fsync(int fd) {
  static auto real = reinterpret_cast<int (*)(int)>(dlsym(RTLD_NEXT, "fsync"));
  note_fd("fsync", fd);
  return real(fd);
}

extern "C" int fdatasync(int fd) {
  static auto real = reinterpret_cast<int (*)(int)>(dlsym(RTLD_NEXT, "fdatasync"));
  note_fd("fsync", fd);
  return real(fd);
}

extern "C" int rename(const char* from, const char* to) noexcept {
  static auto real = reinterpret_cast<int (*)(const char*, const char*)>(dlsym(RTLD_NEXT, "rename"));
  const int r = real(from, to);
  if (r == 0) {
    char line[8300];
    snprintf(line, sizeof line, "%d rename %s %s\n", static_cast<int>(getpid()), from, to);
    note(line);
  }
  return r;
}
