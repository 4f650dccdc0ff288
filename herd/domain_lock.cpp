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

/// The lock of `domain`, or -1 when another process holds it.
int try_lock(int domain) {
  const std::string file = lock_file(domain);
  const int fd = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) throw DomainBusy(file + ": cannot open: " + std::strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return -1;
  }
  // Who holds it, for the message of a run that asks for the same domain.
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid; only the message would be poorer.
  }
  fchmod(fd, 0666);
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

std::string lock_dir() {
  const char* env = std::getenv("HERD_LOCK_DIR");
  const std::string dir = env && *env ? env : "/tmp/herd-domains";
  std::error_code ec;
  if (fs::create_directories(dir, ec)) chmod(dir.c_str(), 01777);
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
