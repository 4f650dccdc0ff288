// One DDS domain per run on a machine: a lock file per domain, held (flock) for the run's life,
// so that runs started at the same time take different domains.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace herd::cli {

/// No domain could be had (all taken, or the one asked for is another run's). Exit status 3.
class DomainBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The lock directory or a lock file in it is one another user could have planted (a symbolic
/// link, another user's directory...): refused, never followed. Exit status 3.
class LockDirUnsafe : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A domain this process holds until it ends (or the lease is destroyed). The lock dies with the
/// process, so a killed run leaves nothing stale behind.
class DomainLease {
 public:
  DomainLease() = default;
  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  ~DomainLease();

  int domain() const { return domain_; }
  const std::string& file() const { return file_; }
  bool chosen() const { return chosen_; }  ///< true: picked automatically, not asked for

 private:
  friend DomainLease lease_domain(std::optional<int> requested);
  int fd_ = -1;
  int domain_ = -1;
  bool chosen_ = false;
  std::string file_;
};

/// The largest DDS domain id of the project's runs (ids 0..kMaxDomain): 200 runs side by side,
/// well within the ports DDS's port mapping leaves for a domain.
constexpr int kMaxDomain = 199;

/// The lock directory: $HERD_LOCK_DIR, else $XDG_RUNTIME_DIR/herd, else /tmp/herd-domains-UID,
/// created 0700. Throws LockDirUnsafe when it is a symbolic link, not a directory, owned by
/// another user (root's is accepted) or writable by others without the sticky bit.
std::string lock_dir();

/// `requested` (--domain, or $HERD_DOMAIN): that domain, refused with DomainBusy when another
/// run holds it. Otherwise the lowest free domain of $HERD_DOMAIN_RANGE ("LO-HI", default
/// 0-199). Throws std::invalid_argument for a bad $HERD_DOMAIN_RANGE, DomainBusy when none is free,
/// LockDirUnsafe for a lock directory or lock file that is refused.
DomainLease lease_domain(std::optional<int> requested);

}  // namespace herd::cli
