#include "apps/load_mesh.h"

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "apps/cli_common.h"
#include "msp/core/errors.h"
#include "msp/core/repair.h"
#include "msp/core/progress.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "msp/io/read_mesh.h"

namespace msp::cli {

namespace {

//! Standard input copied to a private (mode 0600) temporary file `msp-stdin-XXXXXX.<ext>`,
//! removed at destruction.
class StdinCopy {
 public:
  explicit StdinCopy(const std::string& extension) {
    std::string name = (std::filesystem::temp_directory_path() / ("msp-stdin-XXXXXX." + extension)).string();
    const int fd = ::mkstemps(name.data(), static_cast<int>(extension.size() + 1));
    if (fd < 0) throw IOError("-: cannot create a temporary file for standard input");
    path_ = name;
    char buffer[1 << 16];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, stdin)) > 0) {
      for (std::size_t done = 0; done < n;) {
        const ssize_t w = ::write(fd, buffer + done, n - done);
        if (w <= 0) {
          ::close(fd);
          throw IOError("-: cannot copy standard input to " + path_);
        }
        done += static_cast<std::size_t>(w);
      }
    }
    const bool failed = std::ferror(stdin) != 0;
    ::close(fd);
    if (failed) throw IOError("-: cannot read standard input");
  }
  ~StdinCopy() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  StdinCopy(const StdinCopy&) = delete;
  StdinCopy& operator=(const StdinCopy&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

MeshFile read_input_mesh(const std::string& path, const std::string& format, Progress* progress, RunContext* ctx) {
  MeshFile file;
  if (path == "-") {
    if (format.empty()) throw UsageError("-: reading a mesh from standard input needs --format obj|off|ply|stl");
    std::string ext = format;
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const StdinCopy copy(ext);
    try {
      file = read_mesh(copy.path(), {progress});
    } catch (const IOError& e) {
      throw IOError(replace_all(e.what(), copy.path(), "-"));
    } catch (const InvalidInput& e) {
      throw InvalidInput(replace_all(e.what(), copy.path(), "-"));
    }
    file.path = "-";
  } else {
    if (ctx && !format.empty())
      ctx->warn("--format is ignored: " + path + " is a file, read by its extension (--format is for '-')");
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw IOError(path + ": is a directory, not a mesh file");
    file = read_mesh(path, {progress});
  }
  if (ctx && file.polygons_triangulated > 0)
    ctx->warn(path + ": " + std::to_string(file.polygons_triangulated) + " of " + std::to_string(file.file_faces) +
              " faces had more than 3 vertices and were fan-triangulated");
  return file;
}

LoadedSurface check_surface(TriangleMesh mesh, const std::string& name, const RepairChoice& repair,
                            const std::vector<int>& source_face, Progress* progress, const std::string& command) {
  LoadedSurface out;
  if (repair.repair) {
    if (progress) progress->start("repair");
    out.repair = repair_mesh(mesh, to_repair_options(repair));
    if (progress) progress->finish();
    out.mesh = out.repair->mesh;
  } else {
    out.mesh = std::move(mesh);
  }
  const Topology topology = compute_topology(out.mesh);
  ValidationReport v = validate_mesh(out.mesh, topology);
  if (repair.repair) accept_repair_copies(v);
  if (v.has_errors() || v.has_repairable()) {
    std::string why;
    for (const std::string& m : v.messages(name, repair.repair ? std::vector<int>{} : source_face)) why += "\n  " + m;
    if (!v.has_errors()) why += "\n  (run with --repair to fix these)";
    else if (!repair.repair) why += "\n  (--repair may fix these: docs/method/input.md)";
    throw InvalidInput(name + ": the mesh is not a clean surface:" + why);
  }
  if (topology.components.size() > 1)
    throw InvalidInput(name + ": " + std::to_string(topology.components.size()) + " connected components, and msp " +
                       command + " needs one surface" +
                       (repair.repair ? std::string(" (--components all keeps them all; --components largest keeps the largest by area)")
                                      : std::string(" (--repair keeps the largest by area)")));
  return out;
}

LoadedSurface load_surface(const std::string& path, const std::string& format, const RepairChoice& repair,
                           RunContext& ctx, const std::string& command) {
  MeshFile file = read_input_mesh(path, format, &ctx.progress(), &ctx);
  return check_surface(std::move(file.mesh), path, repair, file.source_face, &ctx.progress(), command);
}

LoadedSurface load_surface(const std::string& path, const RepairChoice& repair, Progress* progress,
                           const std::string& command) {
  MeshFile file = read_input_mesh(path, "", progress, nullptr);
  return check_surface(std::move(file.mesh), path, repair, file.source_face, progress, command);
}

}  // namespace msp::cli
