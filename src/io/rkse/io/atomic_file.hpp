// The project's one atomic output file: it appears under its name only when complete. Written to
// "<path>.partial"
// and renamed on commit(); removed if destroyed without commit() (error paths, exceptions).
// "-" means standard output (written directly).
#pragma once
#include <fstream>
#include <ostream>
#include <string>

namespace rkse::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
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
  bool to_stdout_ = false, committed_ = false;
};

}  // namespace rkse::io
