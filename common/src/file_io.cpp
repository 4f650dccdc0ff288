// Checked file writes: every failed or short write is a WriteError naming the file and the OS error.
#include "herd/file_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

namespace herd {

namespace fs = std::filesystem;

namespace {
std::string os_error(int err) { return err ? std::strerror(err) : "short write"; }
}  // namespace

WriteError::WriteError(const std::string& path, const std::string& problem)
    : std::runtime_error(path + ": " + problem), path_(path) {}

void sync_directory(const std::string& dir) {
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw WriteError(dir, "cannot open the directory to flush it: " + os_error(errno));
  const bool synced = fsync(fd) == 0;
  const int err = errno;
  if (close(fd) != 0 && synced) throw WriteError(dir, "cannot close the directory: " + os_error(errno));
  if (!synced) throw WriteError(dir, "fsync of the directory failed: " + os_error(err));
}

// The bytes on the disk before the rename, and the rename on the disk before the caller goes on:
// after a crash of the machine the file is the old one or the new one, whole.
void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  CheckedFile out(tmp, "w");
  out.puts(text);
  out.sync();
  out.close();
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw WriteError(path, "cannot rename " + tmp + " to it: " + ec.message());
  const fs::path dir = fs::path(path).parent_path();
  sync_directory(dir.empty() ? "." : dir.string());
}

void copy_file_checked(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw WriteError(to, "cannot read " + from + " to copy it: " + os_error(errno));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw WriteError(to, "cannot read " + from + " to copy it: " + os_error(errno));
  write_file_atomic(to, text);
}

CheckedFile::CheckedFile(const std::string& path, const char* mode) : path_(path) {
  f_ = std::fopen(path.c_str(), mode);
  if (!f_) throw WriteError(path, std::string("cannot open for writing: ") + os_error(errno));
  if (mode[0] == 'a') std::fseek(f_, 0, SEEK_END);  // so that tell() counts from the file's start
}

CheckedFile::~CheckedFile() {
  if (f_) std::fclose(f_);
}

CheckedFile::CheckedFile(CheckedFile&& other) noexcept
    : f_(std::exchange(other.f_, nullptr)), path_(std::move(other.path_)) {}

CheckedFile& CheckedFile::operator=(CheckedFile&& other) noexcept {
  if (this != &other) {
    if (f_) std::fclose(f_);
    f_ = std::exchange(other.f_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

void CheckedFile::fail(const char* what) {
  const int err = errno;
  throw WriteError(path_, std::string(what) + ": " + os_error(err));
}

void CheckedFile::printf(const char* format, ...) {
  if (!f_) throw WriteError(path_, "write after close");
  va_list args;
  va_start(args, format);
  errno = 0;
  const int n = std::vfprintf(f_, format, args);
  va_end(args);
  if (n < 0 || std::ferror(f_)) fail("write failed");
}

void CheckedFile::puts(const std::string& text) {
  if (!f_) throw WriteError(path_, "write after close");
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) fail("write failed");
}

void CheckedFile::flush() {
  if (!f_) throw WriteError(path_, "write after close");
  errno = 0;
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail("write failed");
}

void CheckedFile::sync() {
  flush();
  errno = 0;
  if (fsync(fileno(f_)) != 0) fail("fsync failed");
}

void CheckedFile::close() {
  if (!f_) return;
  errno = 0;
  const bool failed = std::fflush(f_) != 0 || std::ferror(f_);
  const int err = errno;
  const bool close_failed = std::fclose(f_) != 0;
  f_ = nullptr;
  if (failed || close_failed) throw WriteError(path_, "write failed: " + os_error(failed ? err : errno));
}

long CheckedFile::tell() {
  flush();
  return std::ftell(f_);
}

}  // namespace herd
