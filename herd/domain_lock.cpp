// One DDS domain per run on a machine: a lock file per domain, held (flock) for the run's life,
// so that runs started at the same time take different domains.
#include "domain_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <utility>

namespace herd::cli {

namespace fs = std::filesystem;

namespace {

std::string lock_file(int domain) { return lock_dir() + "/domain-" + std::to_string(domain) + ".lock"; }

/// The pid written in a held lock file, for the message.
std::string holder(const std::string& file) {
  std::ifstream in(file);
  std::string pid;
  std::getline(in, pid);
  return pid.empty() ? "another run" : "the herd run with pid " + pid;
}

/// The lock file, opened without following a symbolic link and without blocking on a FIFO, and
/// only when it is a regular file of its own (no second hard link elsewhere): whatever is planted
/// where it goes is refused, never opened, truncated or written through. An existing file is opened
/// without O_CREAT, so that a file of another user in a shared sticky directory opens too
/// (fs.protected_regular); read-only when it is not writable (flock needs no more).
int open_lock_file(const std::string& file) {
  constexpr int kFlags = O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC;
  int fd = open(file.c_str(), O_RDWR | kFlags);
  if (fd < 0 && errno == ENOENT) fd = open(file.c_str(), O_RDWR | O_CREAT | O_EXCL | kFlags, 0644);
  if (fd < 0 && errno == EEXIST) fd = open(file.c_str(), O_RDWR | kFlags);  // another run made it first
  if (fd < 0 && errno == EACCES) fd = open(file.c_str(), O_RDONLY | kFlags);
  if (fd < 0) {
    const int err = errno;
    throw LockDirUnsafe(file + ": cannot open" +
                        (err == ELOOP ? " (a symbolic link where the lock file goes: refused, not followed)" : "") +
                        ": " + std::strerror(err));
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink != 1) {
    close(fd);
    throw LockDirUnsafe(file + ": not a regular file of its own (a FIFO, a device or a second hard link): refused");
  }
  return fd;
}

/// The lock of `domain`, or -1 when another process holds it.
int try_lock(int domain) {
  const std::string file = lock_file(domain);
  const int fd = open_lock_file(file);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return -1;
  }
  // Who holds it, for the message of a run that asks for the same domain.
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid (a file opened read-only): only the message would be poorer.
  }
  return fd;
}

std::pair<int, int> domain_range() {
  const char* env = std::getenv("HERD_DOMAIN_RANGE");
  if (!env || !*env) return {0, kMaxDomain};
  std::smatch m;
  const std::string text = env;
  if (!std::regex_match(text, m, std::regex(R"((\d{1,3})-(\d{1,3}))")))
    throw std::invalid_argument("HERD_DOMAIN_RANGE: '" + text + "' is not LO-HI (e.g. 130-145)");
  const int lo = std::stoi(m[1]), hi = std::stoi(m[2]);
  if (lo > hi || hi > kMaxDomain)
    throw std::invalid_argument("HERD_DOMAIN_RANGE: '" + text + "' is not a range within 0-" + std::to_string(kMaxDomain));
  return {lo, hi};
}
}  // namespace

namespace {

std::string default_lock_dir() {
  const char* runtime = std::getenv("XDG_RUNTIME_DIR");
  if (runtime && *runtime && fs::is_directory(runtime)) return std::string(runtime) + "/herd";
  return "/tmp/herd-domains-" + std::to_string(geteuid());
}

/// Refuses a lock directory another user could plant files in: a symbolic link, not a directory,
/// owned by someone else (but root), or writable by others without the sticky bit.
void check_lock_dir(const std::string& dir) {
  struct stat st {};
  if (lstat(dir.c_str(), &st) != 0)
    throw LockDirUnsafe("lock directory " + dir + ": " + std::strerror(errno));
  if (S_ISLNK(st.st_mode)) throw LockDirUnsafe("lock directory " + dir + " is a symbolic link: refused");
  if (!S_ISDIR(st.st_mode)) throw LockDirUnsafe("lock directory " + dir + " is not a directory");
  if (st.st_uid != geteuid() && st.st_uid != 0)
    throw LockDirUnsafe("lock directory " + dir + " belongs to uid " + std::to_string(st.st_uid) +
                        ", not to this user (uid " + std::to_string(geteuid()) + "): refused");
  if ((st.st_mode & (S_IWGRP | S_IWOTH)) && !(st.st_mode & S_ISVTX))
    throw LockDirUnsafe("lock directory " + dir + " is writable by others and not sticky: refused");
}

}  // namespace

std::string lock_dir() {
  const char* env = std::getenv("HERD_LOCK_DIR");
  const std::string dir = env && *env ? env : default_lock_dir();
  if (mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    std::error_code ec;  // $HERD_LOCK_DIR may name a directory whose parents do not exist yet
    fs::create_directories(fs::path(dir).parent_path(), ec);
    if (mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
      throw LockDirUnsafe("lock directory " + dir + ": cannot create: " + std::strerror(errno));
  }
  check_lock_dir(dir);
  return dir;
}

DomainLease::DomainLease(DomainLease&& o) noexcept { *this = std::move(o); }

DomainLease& DomainLease::operator=(DomainLease&& o) noexcept {
  std::swap(fd_, o.fd_);
  std::swap(domain_, o.domain_);
  std::swap(chosen_, o.chosen_);
  std::swap(file_, o.file_);
  return *this;
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) close(fd_);  // also releases the flock; the file stays for the next run
}

DomainLease lease_domain(std::optional<int> requested) {
  DomainLease lease;
  if (requested) {
    lease.fd_ = try_lock(*requested);
    if (lease.fd_ < 0)
      throw DomainBusy("DDS domain " + std::to_string(*requested) + " is in use by " + holder(lock_file(*requested)) +
                       " (" + lock_file(*requested) + "); leave out --domain to get a free one");
    lease.domain_ = *requested;
  } else {
    const auto [lo, hi] = domain_range();
    for (int d = lo; d <= hi && lease.fd_ < 0; ++d)
      if ((lease.fd_ = try_lock(d)) >= 0) lease.domain_ = d;
    if (lease.fd_ < 0)
      throw DomainBusy("every DDS domain in " + std::to_string(lo) + "-" + std::to_string(hi) +
                       " is in use by another herd run (locks in " + lock_dir() + ")");
    lease.chosen_ = true;
  }
  lease.file_ = lock_file(lease.domain_);
  return lease;
}

}  // namespace herd::cli
