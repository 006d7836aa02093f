#include "rkse/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <system_error>

#include "rkse/io/errors.hpp"

namespace rkse::io {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(std::string path, bool external_writer) : path_(std::move(path)), external_(external_writer) {
  if (path_ == "-" && !external_) {
    to_stdout_ = true;
    return;
  }
  tmp_ = path_ + ".partial";
  if (external_) {
    std::remove(tmp_.c_str());  // a stale temporary must not pass for the writer's output
    return;
  }
  file_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!file_) throw InputError(path_ + ": cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (!to_stdout_ && !committed_) {
    if (file_.is_open()) file_.close();
    std::remove(tmp_.c_str());
  }
}

std::ostream& AtomicFile::stream() { return to_stdout_ ? std::cout : static_cast<std::ostream&>(file_); }

void AtomicFile::commit() {
  if (to_stdout_) {
    std::cout.flush();
    if (!std::cout) throw InputError("<stdout>: write failed");
    committed_ = true;
    return;
  }
  if (external_) {
    std::error_code ec;
    if (!fs::is_regular_file(tmp_, ec)) throw InputError(path_ + ": " + tmp_ + " was not written");
  } else {
    file_.flush();
    const bool ok = static_cast<bool>(file_);
    file_.close();
    if (!ok || file_.fail()) throw InputError(path_ + ": write failed");  // the destructor removes the temporary
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw InputError(path_ + ": cannot rename " + tmp_ + " into place");
  committed_ = true;
}

void require_output_path(const std::string& flag, const std::string& path) {
  if (path == "-") return;
  if (path.empty()) throw InputError(flag + ": empty file name");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(flag + ": '" + path + "' is a folder; give a file name");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(flag + ": '" + path + "': the folder '" + parent.string() + "' does not exist");
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  const int ra = a == "-" ? fstat(STDIN_FILENO, &sa) : stat(a.c_str(), &sa);
  const int rb = b == "-" ? fstat(STDIN_FILENO, &sb) : stat(b.c_str(), &sb);
  if (ra == 0 && rb == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino) return true;
  if (a == "-" || b == "-") return false;
  // Not (yet) existing files, e.g. two outputs: the same path once canonical.
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  return !ea && !eb && ca == cb;
}

void require_not_input(const std::string& out_flag, const std::string& output, const std::string& in_flag,
                       const std::string& input) {
  if (output == "-") return;
  const std::string in_name = input == "-" ? "standard input" : "'" + input + "'";
  if (same_file(output, input))
    throw InputError(out_flag + ": '" + output + "' is the same file as " + in_flag + " " + in_name +
                     "; refusing to overwrite it");
  if (same_file(output + ".partial", input))
    throw InputError(out_flag + ": its temporary '" + output + ".partial' is " + in_flag + " " + in_name +
                     "; refusing to overwrite it");
}

}  // namespace rkse::io
