#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace msp::test {

namespace {
constexpr double pi = 3.14159265358979323846;
void add_quad(TriangleMesh& m, int a, int b, int c, int d) {  // a b c d counter-clockwise
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}
}  // namespace

TriangleMesh make_torus(int n, int m, double R, double r) {
  TriangleMesh mesh;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      mesh.points.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i + n) % n) * m + (j + m) % m; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) add_quad(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return mesh;
}

TriangleMesh make_sphere(int n_lon, int n_lat, double radius) {
  TriangleMesh mesh;
  mesh.points.emplace_back(0, 0, -radius);  // south pole
  for (int k = 1; k < n_lat; ++k)
    for (int i = 0; i < n_lon; ++i) {
      const double th = pi * k / n_lat - pi / 2, ph = 2 * pi * i / n_lon;
      mesh.points.emplace_back(radius * std::cos(th) * std::cos(ph), radius * std::cos(th) * std::sin(ph),
                               radius * std::sin(th));
    }
  mesh.points.emplace_back(0, 0, radius);  // north pole
  const int north = static_cast<int>(mesh.points.size()) - 1;
  auto id = [&](int k, int i) { return 1 + (k - 1) * n_lon + (i + n_lon) % n_lon; };
  for (int i = 0; i < n_lon; ++i) mesh.triangles.push_back({0, id(1, i + 1), id(1, i)});
  for (int k = 1; k + 1 < n_lat; ++k)
    for (int i = 0; i < n_lon; ++i) add_quad(mesh, id(k, i), id(k, i + 1), id(k + 1, i + 1), id(k + 1, i));
  for (int i = 0; i < n_lon; ++i) mesh.triangles.push_back({north, id(n_lat - 1, i), id(n_lat - 1, i + 1)});
  return mesh;
}

TriangleMesh make_disk(int rings, int segments, double radius) {
  TriangleMesh mesh;
  mesh.points.emplace_back(0, 0, 0);
  for (int k = 1; k <= rings; ++k)
    for (int i = 0; i < segments; ++i) {
      const double rr = radius * k / rings, ph = 2 * pi * i / segments;
      mesh.points.emplace_back(rr * std::cos(ph), rr * std::sin(ph), 0);
    }
  auto id = [&](int k, int i) { return 1 + (k - 1) * segments + (i + segments) % segments; };
  for (int i = 0; i < segments; ++i) mesh.triangles.push_back({0, id(1, i), id(1, i + 1)});
  for (int k = 1; k < rings; ++k)
    for (int i = 0; i < segments; ++i) add_quad(mesh, id(k, i), id(k + 1, i), id(k + 1, i + 1), id(k, i + 1));
  return mesh;
}

TriangleMesh make_cylinder(int n, int m, double radius, double height) {
  TriangleMesh mesh;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double ph = 2 * pi * i / n;
      mesh.points.emplace_back(radius * std::cos(ph), radius * std::sin(ph), height * j / m);
    }
  auto id = [&](int i, int j) { return j * n + (i + n) % n; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) add_quad(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return mesh;
}

TriangleMesh make_genus_surface(int genus) {
  // Voxels (x, y, 0) of a (2g+1) x 3 plate, minus the holes (2k+1, 1).
  const int nx = 2 * genus + 1, ny = 3;
  std::set<std::array<int, 3>> voxels;
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      if (!(y == 1 && x % 2 == 1)) voxels.insert({x, y, 0});
  TriangleMesh mesh;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](int x, int y, int z) {
    auto [it, inserted] = index.try_emplace({x, y, z}, static_cast<int>(mesh.points.size()));
    if (inserted) mesh.points.emplace_back(x, y, z);
    return it->second;
  };
  for (const auto& v : voxels)
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        std::array<int, 3> nb = v;
        nb[axis] += side ? 1 : -1;
        if (voxels.count(nb)) continue;
        // Face of the unit cube at v on this side, corners counter-clockwise seen from outside.
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        std::array<std::array<int, 3>, 4> c;
        for (int k = 0; k < 4; ++k) {
          c[k] = v;
          c[k][axis] += side;
        }
        c[1][a1] += 1;
        c[2][a1] += 1;
        c[2][a2] += 1;
        c[3][a2] += 1;
        int q[4];
        for (int k = 0; k < 4; ++k) q[k] = vertex(c[k][0], c[k][1], c[k][2]);
        if (side) add_quad(mesh, q[0], q[1], q[2], q[3]);
        else add_quad(mesh, q[0], q[3], q[2], q[1]);
      }
  return mesh;
}

namespace {
//! Splits quad a b c d (counter-clockwise) along a random diagonal.
void add_random_quad(TriangleMesh& m, int a, int b, int c, int d, std::mt19937& rng) {
  if (std::bernoulli_distribution(0.5)(rng)) {
    add_quad(m, a, b, c, d);
  } else {
    m.triangles.push_back({a, b, d});
    m.triangles.push_back({b, c, d});
  }
}
double signed_area_xy(const TriangleMesh& m, const Triangle& t) {
  const Vec3 a = m.points[t[1]] - m.points[t[0]], b = m.points[t[2]] - m.points[t[0]];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}
}  // namespace

TriangleMesh make_irregular_torus(double R, double r, int n, int m, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  TriangleMesh mesh;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double du = offset(rng), dv = offset(rng);
      const double u = 2 * pi * (i + du) / n, v = 2 * pi * (j + dv) / m;
      const double rho = R + r * std::cos(v);
      mesh.points.emplace_back(rho * std::cos(u), rho * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i + n) % n) * m + (j + m) % m; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) add_random_quad(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), rng);
  return mesh;
}

TriangleMesh make_planar_annulus(double inner, double outer, int n, int m, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  const double growth = std::log(outer / inner) / m;  // ln of the ratio of consecutive ring radii
  TriangleMesh mesh;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double da = offset(rng), dr = (j == 0 || j == m) ? 0.0 : offset(rng);
      const double radius = j == m ? outer : inner * std::exp(growth * (j + dr)), angle = 2 * pi * (i + da) / n;
      mesh.points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0.0);
    }
  auto id = [&](int i, int j) { return j * n + (i + n) % n; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) add_random_quad(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), rng);
  for (Triangle& t : mesh.triangles)
    if (signed_area_xy(mesh, t) < 0) std::swap(t[1], t[2]);
  return mesh;
}

TriangleMesh make_circle_domain(const std::vector<Disk2>& holes, double spacing, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Disk2> circles{{0, 0, 1}};
  circles.insert(circles.end(), holes.begin(), holes.end());
  TriangleMesh mesh;
  for (const Disk2& c : circles) {
    const int k = static_cast<int>(std::ceil(2 * pi * c.radius / spacing));
    for (int i = 0; i < k; ++i) {
      const double a = 2 * pi * i / k, rad = c.radius + 1e-7 * spacing * unit(rng);
      mesh.points.emplace_back(c.x + rad * std::cos(a), c.y + rad * std::sin(a), 0.0);
    }
  }
  auto clearance = [&](double x, double y) {  // distance to the nearest circle, negative outside
    double d = 1 - std::hypot(x, y);
    for (const Disk2& h : holes) d = std::min(d, std::hypot(x - h.x, y - h.y) - h.radius);
    return d;
  };
  const double row = spacing * std::sqrt(3.0) / 2;
  for (int r = -static_cast<int>(1 / row) - 1; r * row <= 1; ++r)
    for (int q = -static_cast<int>(1 / spacing) - 2; q * spacing <= 1 + spacing; ++q) {
      const double x = (q + 0.5 * (r & 1) + 0.25 * unit(rng)) * spacing, y = (r + 0.25 * unit(rng)) * row;
      if (clearance(x, y) > 0.6 * spacing) mesh.points.emplace_back(x, y, 0.0);
    }

  // Bowyer–Watson: insert points one by one into a super-triangle; the triangles whose
  // circumcircle contains the new point form a star-shaped cavity, re-triangulated from it.
  const int n = static_cast<int>(mesh.points.size());
  std::vector<Vec3> p = mesh.points;
  p.emplace_back(-50, -50, 0);
  p.emplace_back(50, -50, 0);
  p.emplace_back(0, 50, 0);
  std::vector<Triangle> tris{{n, n + 1, n + 2}};
  auto in_circumcircle = [&](const Triangle& t, const Vec3& x) {  // t counter-clockwise
    const Vec3 a = p[t[0]] - x, b = p[t[1]] - x, c = p[t[2]] - x;
    const double det = (a.x() * a.x() + a.y() * a.y()) * (b.x() * c.y() - c.x() * b.y()) -
                       (b.x() * b.x() + b.y() * b.y()) * (a.x() * c.y() - c.x() * a.y()) +
                       (c.x() * c.x() + c.y() * c.y()) * (a.x() * b.y() - b.x() * a.y());
    return det > 0;
  };
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (int v : order) {
    std::vector<Triangle> kept;
    std::set<std::pair<int, int>> cavity_edges;
    for (const Triangle& t : tris) {
      if (!in_circumcircle(t, p[v])) {
        kept.push_back(t);
        continue;
      }
      for (int k = 0; k < 3; ++k) cavity_edges.insert({t[k], t[(k + 1) % 3]});
    }
    for (const auto& [a, b] : cavity_edges)
      if (!cavity_edges.count({b, a})) kept.push_back({a, b, v});
    tris = std::move(kept);
  }
  for (const Triangle& t : tris) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) continue;
    const Vec3 centroid = (p[t[0]] + p[t[1]] + p[t[2]]) / 3;
    if (clearance(centroid.x(), centroid.y()) > 0) mesh.triangles.push_back(t);
  }
  for (const Triangle& t : mesh.triangles)
    if (!(signed_area_xy(mesh, t) > 0)) throw std::runtime_error("make_circle_domain: a triangle is not positive");
  return mesh;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_obj(const TriangleMesh& mesh, const std::filesystem::path& path) {
  std::ostringstream s;
  s.precision(17);
  for (const Vec3& p : mesh.points) s << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Triangle& t : mesh.triangles) s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  write_text(path, s.str());
}

void write_off(const TriangleMesh& mesh, const std::filesystem::path& path) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << mesh.n_vertices() << ' ' << mesh.n_faces() << " 0\n";
  for (const Vec3& p : mesh.points) s << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const Triangle& t : mesh.triangles) s << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  write_text(path, s.str());
}

void write_ply(const TriangleMesh& mesh, const std::filesystem::path& path, bool binary) {
  std::ostringstream s;
  s << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\nelement vertex " << mesh.n_vertices()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << mesh.n_faces()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  s.precision(17);
  for (const Vec3& p : mesh.points) {
    if (binary) {
      const float xyz[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
      s.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    } else {
      s << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
  }
  for (const Triangle& t : mesh.triangles) {
    if (binary) {
      const unsigned char n = 3;
      s.write(reinterpret_cast<const char*>(&n), 1);
      s.write(reinterpret_cast<const char*>(t.data()), 3 * sizeof(int));
    } else {
      s << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    }
  }
  write_text(path, s.str());
}

void write_stl(const TriangleMesh& mesh, const std::filesystem::path& path, bool binary) {
  std::ostringstream s;
  s.precision(17);
  if (binary) {
    char header[80] = {};
    std::memcpy(header, "msp test binary stl", 19);
    s.write(header, 80);
    const auto n = static_cast<std::uint32_t>(mesh.n_faces());
    s.write(reinterpret_cast<const char*>(&n), 4);
  } else {
    s << "solid msp\n";
  }
  for (const Triangle& t : mesh.triangles) {
    const Vec3 nrm = (mesh.points[t[1]] - mesh.points[t[0]]).cross(mesh.points[t[2]] - mesh.points[t[0]]).normalized();
    if (binary) {
      float v[12] = {static_cast<float>(nrm.x()), static_cast<float>(nrm.y()), static_cast<float>(nrm.z())};
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) v[3 + 3 * k + c] = static_cast<float>(mesh.points[t[k]][c]);
      s.write(reinterpret_cast<const char*>(v), sizeof v);
      const std::uint16_t attr = 0;
      s.write(reinterpret_cast<const char*>(&attr), 2);
    } else {
      s << "facet normal " << nrm.x() << ' ' << nrm.y() << ' ' << nrm.z() << "\n outer loop\n";
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = mesh.points[t[k]];
        s << "  vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
      s << " endloop\nendfacet\n";
    }
  }
  if (!binary) s << "endsolid msp\n";
  write_text(path, s.str());
}

ScratchDir::ScratchDir() {
  static std::mt19937_64 rng(std::random_device{}());
  path_ = std::filesystem::temp_directory_path() / ("msp-test-" + std::to_string(getpid()) + "-" + std::to_string(rng()));
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

CommandResult run_msp(const std::string& args) {
  const std::string cmd = std::string("'") + MSP_BINARY + "' " + args + " 2>&1";
  CommandResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return r;
}

nlohmann::json load_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string data_path(const std::string& name) { return std::string(MSP_DATA_DIR) + "/" + name; }
std::filesystem::path corpus_dir() {
  const std::filesystem::path dir = MSP_CORPUS_DIR;
  if (dir.empty()) throw std::runtime_error("this build has no mesh corpus: configure with -DMSP_CORPUS_DIR=<dir>");
  if (!std::filesystem::exists(dir / "MANIFEST.md"))
    throw std::runtime_error("the mesh corpus MSP_CORPUS_DIR='" + dir.string() + "' holds no MANIFEST.md");
  return dir;
}

std::filesystem::path corpus_mesh(const std::string& name) {
  const std::filesystem::path file = corpus_dir() / name;
  if (!std::filesystem::exists(file)) throw std::runtime_error("corpus mesh not found: " + file.string());
  return file;
}

void expect_valid_gltf(const std::vector<std::filesystem::path>& files) {
  const std::filesystem::path node = MSP_NODE_EXECUTABLE, validator = MSP_GLTF_VALIDATOR_DIR;
  ASSERT_TRUE(std::filesystem::exists(node))
      << "node was not found at configure time (MSP_NODE_EXECUTABLE='" << node.string()
      << "'): install Node.js and re-run cmake";
  ASSERT_TRUE(std::filesystem::exists(validator / "node_modules" / "gltf-validator" / "package.json"))
      << "the glTF-Validator is not installed in MSP_GLTF_VALIDATOR_DIR='" << validator.string()
      << "': run scripts/install-gltf-validator.sh and pass the directory it prints to cmake";
  std::string command = "'" + node.string() + "' '" + MSP_VALIDATE_GLTF_SCRIPT + "' --strict --validator-dir '" +
                        validator.string() + "'";
  for (const auto& f : files) command += " '" + f.string() + "'";
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "validate-gltf.js failed:\n" << output;
  for (const auto& f : files)
    EXPECT_NE(output.find(f.string() + ": numErrors 0, numWarnings 0,"), std::string::npos) << f;
}


}  // namespace msp::test
