#pragma once
//! Outputs are written to a temporary file in the target's directory and renamed into place,
//! so a failure (or a crash) never leaves a half-written file under the requested name.
#include <filesystem>
#include <string>

namespace msp {

class AtomicFile {
 public:
  //! \param target final path; the temporary keeps its extension (writers pick formats by it).
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  //!< removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  //! Rename the temporary over the target. \throw IOError on failure.
  void commit();

 private:
  std::filesystem::path target_, temp_;
  bool committed_ = false;
};

//! Write `contents` to `path` atomically. \throw IOError naming the file.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace msp
