// msp_bench_read: the time of msp::read_mesh per format on a generated torus of about 100k
// faces (an n × m grid of a torus of revolution, R = 3, r = 1, offset by 4e6 in x like a
// georeferenced scan), written here with 17 significant digits (binary PLY in double, binary
// STL in float32, which is all that format holds). Each row: the medians over --repeat reads of
// read_mesh's CPU time (user + system of this process: the number to compare on a shared
// machine) and wall time, the wall time of reading the file's bytes alone (the floor any parser
// pays), and the largest coordinate error of what was read. Not a test: run it by hand.
//
//   msp_bench_read [--n N] [--m M] [--repeat N] [--format SUBSTRING]
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "bench_support.h"
#include "msp/io/read_mesh.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

//! CPU seconds of this process (user + system): on a loaded machine the wall clock also counts
//! the time other processes held the cores.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Grid {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::int32_t, 3>> faces;
};

Grid make_torus(int n, int m) {
  Grid g;
  const double R = 3, r = 1, pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      g.points.push_back(
          {4e6 + (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      g.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return g;
}

void put(std::string& s, double x) {
  char buf[32];
  s.append(buf, static_cast<std::size_t>(std::snprintf(buf, sizeof buf, "%.17g", x)));
}
template <class T>
void put_bytes(std::string& s, T x) {
  s.append(reinterpret_cast<const char*>(&x), sizeof x);
}

std::string encode(const Grid& g, const std::string& format) {
  std::string s;
  const auto nv = std::to_string(g.points.size()), nf = std::to_string(g.faces.size());
  if (format == "obj") {
    for (const auto& p : g.points) s += "v ", put(s, p[0]), s += ' ', put(s, p[1]), s += ' ', put(s, p[2]), s += '\n';
    for (const auto& f : g.faces)
      s += "f " + std::to_string(f[0] + 1) + ' ' + std::to_string(f[1] + 1) + ' ' + std::to_string(f[2] + 1) + '\n';
  } else if (format == "off") {
    s = "OFF\n" + nv + ' ' + nf + " 0\n";
    for (const auto& p : g.points) put(s, p[0]), s += ' ', put(s, p[1]), s += ' ', put(s, p[2]), s += '\n';
    for (const auto& f : g.faces)
      s += "3 " + std::to_string(f[0]) + ' ' + std::to_string(f[1]) + ' ' + std::to_string(f[2]) + '\n';
  } else if (format == "ply ascii" || format == "ply binary") {
    const bool binary = format == "ply binary";
    s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") + " 1.0\nelement vertex " + nv +
        "\nproperty double x\nproperty double y\nproperty double z\nelement face " + nf +
        "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& p : g.points) {
      if (binary) {
        for (double x : p) put_bytes(s, x);
      } else {
        put(s, p[0]), s += ' ', put(s, p[1]), s += ' ', put(s, p[2]), s += '\n';
      }
    }
    for (const auto& f : g.faces) {
      if (binary) {
        put_bytes(s, std::uint8_t{3});
        for (auto v : f) put_bytes(s, v);
      } else {
        s += "3 " + std::to_string(f[0]) + ' ' + std::to_string(f[1]) + ' ' + std::to_string(f[2]) + '\n';
      }
    }
  } else {  // binary STL: float32 by format
    s.assign(80, ' ');
    put_bytes(s, static_cast<std::uint32_t>(g.faces.size()));
    for (const auto& f : g.faces) {
      for (int k = 0; k < 3; ++k) put_bytes(s, 0.0f);
      for (auto v : f)
        for (double x : g.points[static_cast<std::size_t>(v)]) put_bytes(s, static_cast<float>(x));
      put_bytes(s, std::uint16_t{0});
    }
  }
  return s;
}

std::string error_text(double e) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", e);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"msp_bench_read: read_mesh per format on a generated ~100k-face torus"};
  int n = 250, m = 200, repeat = 7;
  std::string filter;
  app.add_option("--n", n, "grid samples around the axis")->capture_default_str();
  app.add_option("--m", m, "grid samples around the tube")->capture_default_str();
  app.add_option("--repeat", repeat, "reads per format (median reported)")->capture_default_str();
  app.add_option("--format", filter, "only formats containing this (obj, off, ply ascii, ply binary, stl binary)");
  CLI11_PARSE(app, argc, argv);

  const Grid g = make_torus(n, m);
  const fs::path dir = fs::temp_directory_path() / ("msp_bench_read_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::printf("torus %d x %d: %zu vertices, %zu faces; median of %d reads\n\n", n, m, g.points.size(), g.faces.size(),
              repeat);
  std::printf(
      "| format | file MiB | read_mesh CPU s | read_mesh wall s | bytes only wall s | max abs error |\n"
      "|---|---|---|---|---|---|\n");
  int rc = 0;
  for (const std::string format : {"obj", "off", "ply ascii", "ply binary", "stl binary"}) {
    if (!filter.empty() && format.find(filter) == std::string::npos) continue;
    const std::string ext = format.substr(0, 3);
    const fs::path path = dir / ("torus_" + std::string(format == "ply binary" ? "b" : "a") + "." + ext);
    const std::string bytes = encode(g, format);
    std::ofstream(path, std::ios::binary) << bytes;
    std::vector<double> t_read, t_bytes, cpu_read;
    double max_err = 0;
    try {
      for (int k = 0; k < repeat; ++k) {
        auto t0 = Clock::now();
        {
          std::ifstream in(path, std::ios::binary);
          std::string all((std::istreambuf_iterator<char>(in)), {});
          if (all.size() != bytes.size()) rc = 1;
        }
        t_bytes.push_back(seconds_since(t0));
        t0 = Clock::now();
        const double c0 = cpu_seconds();
        const msp::MeshFile f = msp::read_mesh(path.string());
        cpu_read.push_back(cpu_seconds() - c0);
        t_read.push_back(seconds_since(t0));
        if (f.mesh.n_faces() != g.faces.size()) rc = 1;
        if (k == 0 && format != "stl binary")  // STL's vertices are welded, in another order
          for (std::size_t v = 0; v < g.points.size(); ++v)
            for (int c = 0; c < 3; ++c)
              max_err = std::max(max_err, std::abs(f.mesh.points[v][c] - g.points[v][static_cast<std::size_t>(c)]));
      }
    } catch (const std::exception& e) {
      std::printf("| %s | failed: %s |\n", format.c_str(), e.what());
      rc = 1;
      continue;
    }
    std::printf("| %s | %.1f | %.4f | %.4f | %.4f | %s |\n", format.c_str(),
                static_cast<double>(bytes.size()) / (1 << 20), msp::bench::median(cpu_read), msp::bench::median(t_read),
                msp::bench::median(t_bytes), format == "stl binary" ? "float32" : error_text(max_err).c_str());
  }
  fs::remove_all(dir);
  return rc;
}
