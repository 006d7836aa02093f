#include "rkse/io/atomic_file.hpp"

#include <cstdio>
#include <iostream>

#include "rkse/io/errors.hpp"

namespace rkse::io {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    to_stdout_ = true;
    return;
  }
  tmp_ = path_ + ".partial";
  file_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!file_) throw InputError(path_ + ": cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (!to_stdout_ && !committed_) {
    file_.close();
    std::remove(tmp_.c_str());
  }
}

std::ostream& AtomicFile::stream() { return to_stdout_ ? std::cout : static_cast<std::ostream&>(file_); }

void AtomicFile::commit() {
  if (to_stdout_) {
    std::cout.flush();
    committed_ = true;
    return;
  }
  file_.flush();
  const bool ok = static_cast<bool>(file_);
  file_.close();
  if (!ok || file_.fail()) throw InputError(path_ + ": write failed");  // the destructor removes the temporary
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw InputError(path_ + ": cannot rename " + tmp_ + " into place");
  committed_ = true;
}

}  // namespace rkse::io
