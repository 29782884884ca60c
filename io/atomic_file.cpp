#include "msp/io/atomic_file.h"

#include "msp/core/errors.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>

namespace msp {

namespace {
std::atomic<unsigned> counter{0};
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const auto dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw IOError(target_.string() + ": cannot write: directory '" + dir.string() + "' does not exist");
  temp_ = dir / ("." + target_.stem().string() + ".msp-tmp-" + std::to_string(getpid()) + "-" +
                 std::to_string(counter++) + target_.extension().string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) throw IOError(target_.string() + ": cannot move the finished output into place: " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary);
    if (!out) throw IOError(path.string() + ": cannot open for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) throw IOError(path.string() + ": write failed (disk full?)");
  }
  file.commit();
}

}  // namespace msp
