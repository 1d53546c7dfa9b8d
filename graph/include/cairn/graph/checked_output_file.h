#pragma once
// A text or binary output file whose every failure is an InputError naming the file: opening
// (missing folder, no permission) and, at Close, any write that failed on the way (disk full).
#include <fstream>
#include <string>
#include <utility>

#include "cairn/graph/error.h"

namespace cairn {

class CheckedOutputFile {
 public:
  explicit CheckedOutputFile(std::string path)
      : path_(std::move(path)), out_(path_, std::ios::binary) {
    if (!out_) throw InputError(path_ + ": cannot write");
  }
  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  /// Flushes and closes; throws InputError when any write to the file failed.
  void Close() {
    out_.close();
    if (!out_) throw InputError(path_ + ": error while writing");
  }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace cairn
