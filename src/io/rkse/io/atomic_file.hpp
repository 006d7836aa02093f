// The project's one atomic output file: it appears under its name only when complete. Written to
// "<path>.partial" and renamed on commit(); removed if destroyed without commit() (error paths,
// exceptions). "-" means standard output (written directly).
#pragma once
#include <fstream>
#include <ostream>
#include <string>

namespace rkse::io {

class AtomicFile {
 public:
  /// external_writer: the temporary is written by someone else (another process, by
  /// temp_path()); this object only renames it into place on commit() or removes it.
  explicit AtomicFile(std::string path, bool external_writer = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream();
  void write(const std::string& text) { stream() << text; }
  /// Flush, check for write errors, rename into place. Throws InputError on failure.
  void commit();
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return tmp_; }

 private:
  std::string path_, tmp_;
  std::ofstream file_;
  bool to_stdout_ = false, external_ = false, committed_ = false;
};

/// Refuses an output path (InputError "FLAG: ...", one line) that is a directory or whose folder
/// does not exist, before any work is done. "-" (standard output) passes.
void require_output_path(const std::string& flag, const std::string& path);

/// True when both name the same file: the same device and inode (so also through a symbolic or
/// hard link), or the same canonical path (also for files not written yet). "-" is standard input.
bool same_file(const std::string& a, const std::string& b);

/// Refuses (InputError, one line) an output that would overwrite `input`: the same file, or the
/// output's temporary "<output>.partial" being the input. Never destroy user data.
void require_not_input(const std::string& out_flag, const std::string& output, const std::string& in_flag,
                       const std::string& input);

}  // namespace rkse::io
