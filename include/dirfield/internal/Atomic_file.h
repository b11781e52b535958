// Internal: an output file that appears whole or not at all. Data goes to a temporary file beside the
// target, which `commit()` renames over it; if the writer fails (or throws) first, the temporary file is
// removed and no partial output is left behind.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_ATOMIC_FILE_H
#define DIRFIELD_INTERNAL_ATOMIC_FILE_H

#include <dirfield/errors.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace dirfield {
namespace internal {

class Atomic_file {
 public:
  explicit Atomic_file(const std::string& target, std::ios::openmode mode = std::ios::out | std::ios::binary)
      : target_(target), temporary_(temporary_name(target)) {
    const std::filesystem::path parent = std::filesystem::path(target).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw IO_error(target + ": cannot write: folder " + parent.string() + " does not exist");
    stream_.open(temporary_, mode | std::ios::trunc);
    if (!stream_) throw IO_error(target + ": cannot write: " + std::strerror(errno));
  }
  Atomic_file(const Atomic_file&) = delete;
  Atomic_file& operator=(const Atomic_file&) = delete;
  ~Atomic_file() {
    if (!committed_) {
      stream_.close();
      std::remove(temporary_.c_str());
    }
  }

  std::ofstream& stream() { return stream_; }

  /// Flushes, closes and moves the file into place; throws `IO_error` if any write failed.
  void commit() {
    stream_.close();
    if (stream_.fail()) throw IO_error(target_ + ": write failed (disk full?)");
    std::error_code error;
    std::filesystem::rename(temporary_, target_, error);
    if (error) throw IO_error(target_ + ": cannot write: " + error.message());
    committed_ = true;
  }

 private:
  static std::string temporary_name(const std::string& target) {
    static std::atomic<unsigned> counter{0};
    return target + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  }
  std::string target_, temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_ATOMIC_FILE_H
