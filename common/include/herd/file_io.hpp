// Checked file writes: every failed or short write is a WriteError naming the file and the OS error.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace herd {

/// A write that did not reach the disk whole (full disk, no permission, I/O error). what() is
/// "FILE: OS ERROR", the one message a process prints before it exits 3.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& path, const std::string& problem);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Writes `text` to `path` through `path.tmp` and a rename, so that a reader never sees half a
/// file, and flushes both to the disk (fsync of the file before the rename, of its directory
/// after), so that after a crash of the machine it is the old file or the new one. Throws
/// WriteError, also when an fsync fails.
void write_file_atomic(const std::string& path, const std::string& text);

/// fsync of a directory: the names created, renamed or removed in it are on the disk. Throws
/// WriteError.
void sync_directory(const std::string& dir);

/// Copies `from` to `to`, overwriting. Throws WriteError (also when `from` cannot be read).
void copy_file_checked(const std::string& from, const std::string& to);

/// A file open for writing whose every write is checked: the first failure throws WriteError.
/// Buffered like stdio; flush() pushes the buffer to the kernel and checks that too.
class CheckedFile {
 public:
  CheckedFile() = default;
  /// mode "w" (truncate) or "a" (append). Throws WriteError when the file cannot be opened.
  CheckedFile(const std::string& path, const char* mode);
  ~CheckedFile();  // closes without throwing; call close() to learn of a failure
  CheckedFile(CheckedFile&& other) noexcept;
  CheckedFile& operator=(CheckedFile&& other) noexcept;
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  /// printf-style; throws WriteError on a failed write.
  void printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void puts(const std::string& text);
  void flush();
  /// flush(), then fsync: what was written is on the disk. Throws WriteError.
  void sync();
  /// Flushes and closes; throws WriteError when either fails.
  void close();
  /// Bytes from the start of the file to the end of what was written (flushes first).
  long tell();
  bool is_open() const { return f_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* what);
  std::FILE* f_ = nullptr;
  std::string path_;
};

}  // namespace herd
