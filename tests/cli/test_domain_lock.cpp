// The domain locks' directory and files: nothing planted there is followed, truncated or written.
#include "domain_lock.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace herd::cli {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("herd_lock_tests-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_all);
  return dir;
}

std::string text_of(const fs::path& p) {
  std::stringstream text;
  text << std::ifstream(p).rdbuf();
  return text.str();
}

// A symbolic link planted where a domain's lock file goes: to a file of the user's, and to a
// name that does not exist yet. Neither is followed: the file keeps its bytes, the name stays free.
TEST(DomainLock, ASymbolicLinkWhereTheLockFileGoesIsRefusedNotFollowed) {
  const fs::path dir = scratch("planted");
  const fs::path precious = dir.parent_path() / "planted-precious.txt";
  const fs::path elsewhere = dir.parent_path() / "planted-created.txt";
  std::ofstream(precious) << "keep me\n";
  fs::remove(elsewhere);
  fs::create_symlink(precious, dir / "domain-7.lock");
  fs::create_symlink(elsewhere, dir / "domain-8.lock");
  setenv("HERD_LOCK_DIR", dir.c_str(), 1);
  try {
    lease_domain(7);
    ADD_FAILURE() << "a lock file that is a symbolic link was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find((dir / "domain-7.lock").string()), std::string::npos) << e.what();
  }
  EXPECT_ANY_THROW(lease_domain(8));
  EXPECT_EQ(text_of(precious), "keep me\n");
  EXPECT_FALSE(fs::exists(elsewhere));
  unsetenv("HERD_LOCK_DIR");
}

TEST(DomainLock, ALockDirectoryOthersCouldPlantFilesInIsRefused) {
  const fs::path base = scratch("dirs");
  const fs::path real = base / "real";
  fs::create_directory(real);
  fs::permissions(real, fs::perms::owner_all);
  fs::create_directory_symlink(real, base / "link");
  setenv("HERD_LOCK_DIR", (base / "link").c_str(), 1);
  EXPECT_ANY_THROW(lease_domain(3)) << "a lock directory that is a symbolic link";
  EXPECT_FALSE(fs::exists(real / "domain-3.lock"));
  const fs::path open = base / "open";
  fs::create_directory(open);
  fs::permissions(open, fs::perms::all);  // 0777, not sticky
  setenv("HERD_LOCK_DIR", open.c_str(), 1);
  EXPECT_ANY_THROW(lease_domain(3)) << "a lock directory anyone may write in, without the sticky bit";
  EXPECT_FALSE(fs::exists(open / "domain-3.lock"));
  fs::permissions(open, fs::perms::all | fs::perms::sticky_bit);  // like /tmp: each keeps their own files
  EXPECT_EQ(lease_domain(3).domain(), 3);
  unsetenv("HERD_LOCK_DIR");
}

// Without $HERD_LOCK_DIR the locks live in a directory of the user's alone, made 0700.
TEST(DomainLock, TheDefaultDirectoryIsTheUsersAloneAndTwoLeasesTakeTwoDomains) {
  const fs::path runtime = scratch("runtime");
  unsetenv("HERD_LOCK_DIR");
  setenv("XDG_RUNTIME_DIR", runtime.c_str(), 1);
  setenv("HERD_DOMAIN_RANGE", "5-9", 1);
  const DomainLease a = lease_domain(std::nullopt);
  const DomainLease b = lease_domain(std::nullopt);
  EXPECT_EQ(a.domain(), 5);
  EXPECT_EQ(b.domain(), 6);
  EXPECT_EQ(fs::path(a.file()).parent_path(), runtime / "herd");
  struct stat st {};
  ASSERT_EQ(stat((runtime / "herd").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  EXPECT_EQ(text_of(a.file()), std::to_string(getpid()) + "\n");
  EXPECT_THROW(lease_domain(5), DomainBusy);
  unsetenv("HERD_DOMAIN_RANGE");
  unsetenv("XDG_RUNTIME_DIR");
}

}  // namespace
}  // namespace herd::cli
