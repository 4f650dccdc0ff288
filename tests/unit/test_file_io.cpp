// Checked atomic writes reach the disk: a failed fsync of the file or of its directory is a
// WriteError, never a silent success. fsync is interposed here (this executable's definition wins
// over libc's for herd_core, a static library) to fail on demand; it passes through otherwise.
#include "herd/file_io.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace {
std::atomic<bool> g_fail_fsync{false};
std::atomic<bool> g_record{false};
std::set<std::pair<dev_t, ino_t>> g_synced;  // what was flushed while g_record, by inode
}  // namespace

extern "C" int fsync(int fd) {
  struct stat st {};
  if (g_record && ::fstat(fd, &st) == 0) g_synced.insert({st.st_dev, st.st_ino});
  if (g_fail_fsync) {
    errno = EIO;
    return -1;
  }
  return static_cast<int>(::syscall(SYS_fsync, fd));
}

namespace herd {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("herd_file_io-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string text_of(const fs::path& p) {
  std::stringstream text;
  text << std::ifstream(p).rdbuf();
  return text.str();
}

std::pair<dev_t, ino_t> inode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(stat(p.c_str(), &st), 0) << p;
  return {st.st_dev, st.st_ino};
}

TEST(WriteFileAtomic, FlushesTheFileAndItsDirectory) {
  const fs::path dir = scratch("synced");
  g_synced.clear();
  g_record = true;
  write_file_atomic((dir / "summary.json").string(), "{}\n");
  g_record = false;
  EXPECT_EQ(text_of(dir / "summary.json"), "{}\n");
  EXPECT_TRUE(g_synced.count(inode(dir / "summary.json"))) << "the file was not flushed";
  EXPECT_TRUE(g_synced.count(inode(dir))) << "its directory was not flushed";
}

TEST(WriteFileAtomic, AFailedFsyncIsAWriteErrorAndTheOldFileStays) {
  const fs::path dir = scratch("fsync_fails");
  const fs::path file = dir / "checkpoint.json";
  write_file_atomic(file.string(), "old\n");
  g_fail_fsync = true;
  try {
    write_file_atomic(file.string(), "new\n");
    ADD_FAILURE() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("fsync"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(EIO)), std::string::npos) << e.what();
  }
  g_fail_fsync = false;
  EXPECT_EQ(text_of(file), "old\n");  // the unflushed bytes never replaced it
}

}  // namespace
}  // namespace herd
