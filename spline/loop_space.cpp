#include "msp/spline/loop_space.h"

#include "msp/core/errors.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

// OpenSubdiv's headers are not warning-clean under msp's strict flags.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#pragma GCC diagnostic pop

namespace msp {

using namespace OpenSubdiv;

namespace {

// The most points a patch can have: 12 for a Loop box-spline patch, 18 for a Gregory triangle
// (OpenSubdiv far/patchDescriptor.h); 20 leaves room for the 16/20 of quad types that Loop
// never produces.
constexpr int kMaxPatchPoints = 20;

// A primvar for Far::PrimvarRefiner (the Clear/AddWithWeight interface it requires).
struct Point3 {
  Vec3 p = Vec3::Zero();
  void Clear(void* = nullptr) { p.setZero(); }
  void AddWithWeight(const Point3& src, double w) { p += w * src.p; }
};

// One patch expanded into base control vertices: patch point i = Σ_j M(i, j) · c_{support[j]}.
// M is stored column-major (column j contiguous over the patch points).
struct PatchExpansion {
  std::vector<int> support;
  std::vector<double> matrix;
  int n_points = 0;
};

Sdc::Options sdc_options() {
  Sdc::Options o;
  // Boundary edges sharp, corners smooth (see the header); no face-varying data is used.
  o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  return o;
}

std::unique_ptr<Far::TopologyRefiner> make_refiner(const TriangleMesh& mesh) {
  const int nf = static_cast<int>(mesh.n_faces());
  std::vector<int> sizes(static_cast<std::size_t>(nf), 3), indices;
  indices.reserve(3 * static_cast<std::size_t>(nf));
  for (const Triangle& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(mesh.n_vertices());
  desc.numFaces = nf;
  desc.numVertsPerFace = sizes.data();
  desc.vertIndicesPerFace = indices.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  Factory::Options options(Sdc::SCHEME_LOOP, sdc_options());
  options.validateFullTopology = true;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, options));
  if (!refiner) throw InvalidInput("Loop space: OpenSubdiv refused the domain mesh's topology");
  return refiner;
}

}  // namespace

bool LoopOptions::is_valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (isolation_level < 1 || isolation_level > 10)
    return fail("isolation_level " + std::to_string(isolation_level) + " is outside 1..10 (OpenSubdiv's range)");
  if (fairing_subdivisions < 1 || fairing_subdivisions > 64)
    return fail("fairing_subdivisions " + std::to_string(fairing_subdivisions) + " is outside 1..64");
  return true;
}

struct LoopSpace::Impl {
  LoopOptions options;
  IntrinsicTriangulation triangulation;
  int n_vertices = 0;
  std::vector<std::array<Eigen::Vector2d, 3>> corners;  // uv_corners per face
  std::vector<Eigen::Matrix2d> grad_map;                // K = J^{-T}: ∇_uv = K ∇_st
  std::unique_ptr<Far::TopologyRefiner> refiner;        // adaptively refined
  std::unique_ptr<Far::TopologyRefiner> base_refiner;   // unrefined, for limit_points
  std::unique_ptr<Far::PatchTable> patch_table;
  std::unique_ptr<Far::PatchMap> patch_map;
  std::vector<PatchExpansion> patches;  // by absolute patch index

  explicit Impl(const TriangleMesh& domain, const LoopOptions& o)
      : options(o), triangulation(IntrinsicTriangulation::from_mesh(domain)) {}

  // Evaluates the basis at (face, β); fills row, and uu/uv/vv when given (uv_corners frame).
  void evaluate(int face, const Eigen::Vector3d& bary, BasisRow& row, std::vector<double>* uu,
                std::vector<double>* uv, std::vector<double>* vv) const;
  // The construction's steps: face frames, refinement and patch table (returns the stencils of
  // the refined and local points), every patch expanded into base control vertices.
  void build_face_frames(const TriangleMesh& domain);
  std::unique_ptr<const Far::StencilTableReal<double>> build_patch_table(const TriangleMesh& domain);
  void expand_patches(const Far::StencilTableReal<double>* combined);
};

void LoopSpace::Impl::build_face_frames(const TriangleMesh& domain) {
  const IntrinsicTriangulation& T = triangulation;
  const int nf = T.n_faces();
  // Face frames. from_mesh numbers faces and corners as the mesh does: face_halfedges(f)[c]
  // starts at triangles[f][c] (checked here, since the ptex parameters rely on it).
  corners.resize(static_cast<std::size_t>(nf));
  grad_map.resize(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const auto h = T.face_halfedges(f);
    for (int c = 0; c < 3; ++c) {
      if (T.tail(h[static_cast<std::size_t>(c)]) != domain.triangles[static_cast<std::size_t>(f)][static_cast<std::size_t>(c)])
        throw InvalidInput("Loop space: face " + std::to_string(f) + " of the triangulation does not match the mesh's corner order");
    }
    const double a = T.length(T.edge(h[0]));  // corner 0 → 1
    const double b = T.length(T.edge(h[2]));  // corner 2 → 0
    const double c = T.length(T.edge(h[1]));  // corner 1 → 2
    const double x = (a * a + b * b - c * c) / (2 * a);
    const double y2 = b * b - x * x;
    if (!(y2 > 0)) throw InvalidInput("Loop space: face " + std::to_string(f) + " is degenerate (zero area)");
    const double y = std::sqrt(y2);
    corners[static_cast<std::size_t>(f)] = {Eigen::Vector2d(0, 0), Eigen::Vector2d(a, 0), Eigen::Vector2d(x, y)};
    // (u, v) = J (s, t) with J = [q1 − q0, q2 − q0] = [[a, x], [0, y]]; ∇_uv = J^{-T} ∇_st.
    Eigen::Matrix2d K;
    K << 1 / a, 0, -x / (a * y), 1 / y;
    grad_map[static_cast<std::size_t>(f)] = K;
  }
}

std::unique_ptr<const Far::StencilTableReal<double>> LoopSpace::Impl::build_patch_table(const TriangleMesh& domain) {
  // Refinement and patches (OpenSubdiv far_tutorial_5/6: adaptive refinement with options
  // matching the patch table's, stencils for all refined levels, local end-cap points appended).
  base_refiner = make_refiner(domain);
  refiner = make_refiner(domain);
  Far::PatchTableFactory::Options patch_options(static_cast<unsigned>(options.isolation_level));
  patch_options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  patch_options.SetPatchPrecision<double>();
  patch_options.generateLegacySharpCornerPatches = false;  // smooth corners as Sdc defines them
  patch_options.generateVaryingTables = false;
  refiner->RefineAdaptive(patch_options.GetRefineAdaptiveOptions());
  patch_table.reset(Far::PatchTableFactory::Create(*refiner, patch_options));
  if (!patch_table) throw InvalidInput("Loop space: OpenSubdiv built no patch table for the domain mesh");
  patch_map = std::make_unique<Far::PatchMap>(*patch_table);

  Far::StencilTableFactoryReal<double>::Options stencil_options;
  stencil_options.generateOffsets = true;
  stencil_options.generateIntermediateLevels = true;
  stencil_options.factorizeIntermediateLevels = true;
  std::unique_ptr<const Far::StencilTableReal<double>> stencils(
      Far::StencilTableFactoryReal<double>::Create(*refiner, stencil_options));
  // Double precision: the local points only through their stencil table (toolchain.md: the
  // double ComputeLocalPointValues path returns garbage).
  const Far::StencilTableReal<double>* local = patch_table->GetLocalPointStencilTable<double>();
  std::unique_ptr<const Far::StencilTableReal<double>> combined;
  if (local && local->GetNumStencils() > 0) {
    if (stencils && stencils->GetNumStencils() > 0) {
      combined.reset(Far::StencilTableFactoryReal<double>::AppendLocalPointStencilTable(*refiner, stencils.get(), local, true));
    } else {
      combined.reset(new Far::StencilTableReal<double>(*local));  // no refined levels: local points are on the base
    }
  } else {
    combined = std::move(stencils);
  }
  return combined;
}

void LoopSpace::Impl::expand_patches(const Far::StencilTableReal<double>* combined) {
  const int n_base = refiner->GetLevel(0).GetNumVertices();
  const int n_stencils = combined ? combined->GetNumStencils() : 0;

  // Expand every patch into base control vertices once.
  patches.resize(static_cast<std::size_t>(patch_table->GetNumPatchesTotal()));
  int absolute = 0;
  std::vector<int> slot(static_cast<std::size_t>(n_vertices), -1);
  for (int a = 0; a < patch_table->GetNumPatchArrays(); ++a) {
    for (int p = 0; p < patch_table->GetNumPatches(a); ++p, ++absolute) {
      const Far::ConstIndexArray cvs = patch_table->GetPatchVertices(a, p);
      PatchExpansion& e = patches[static_cast<std::size_t>(absolute)];
      e.n_points = cvs.size();
      if (e.n_points > kMaxPatchPoints) throw InvalidInput("Loop space: a patch with " + std::to_string(e.n_points) + " points");
      std::vector<std::tuple<int, int, double>> triples;  // (patch point, base vertex, weight)
      for (int i = 0; i < cvs.size(); ++i) {
        const int idx = cvs[i];
        if (idx < n_base) {
          triples.emplace_back(i, idx, 1.0);
        } else {
          const int s = idx - n_base;
          if (s >= n_stencils) throw InvalidInput("Loop space: patch point " + std::to_string(idx) + " has no stencil");
          const auto st = combined->GetStencil(s);
          const int* src = st.GetVertexIndices();
          const double* w = st.GetWeights();
          for (int k = 0; k < st.GetSize(); ++k) triples.emplace_back(i, src[k], w[k]);
        }
      }
      for (const auto& triple : triples) {
        const int v = std::get<1>(triple);
        if (slot[static_cast<std::size_t>(v)] < 0) {
          slot[static_cast<std::size_t>(v)] = static_cast<int>(e.support.size());
          e.support.push_back(v);
        }
      }
      e.matrix.assign(e.support.size() * static_cast<std::size_t>(e.n_points), 0.0);
      for (const auto& [i, v, w] : triples)
        e.matrix[static_cast<std::size_t>(slot[static_cast<std::size_t>(v)] * e.n_points + i)] += w;
      for (int v : e.support) slot[static_cast<std::size_t>(v)] = -1;
    }
  }
}

LoopSpace::LoopSpace(const TriangleMesh& domain, const LoopOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("Loop space options: " + why);
  // from_mesh validates the mesh (repeated vertices, non-manifold edges and vertices,
  // orientation, unreferenced vertices, zero-length edges), naming the element.
  impl_ = std::make_unique<Impl>(domain, options);
  Impl& m = *impl_;
  m.n_vertices = static_cast<int>(domain.n_vertices());
  m.build_face_frames(domain);
  const std::unique_ptr<const Far::StencilTableReal<double>> combined = m.build_patch_table(domain);
  m.expand_patches(combined.get());
}

LoopSpace::~LoopSpace() = default;
LoopSpace::LoopSpace(LoopSpace&&) noexcept = default;
LoopSpace& LoopSpace::operator=(LoopSpace&&) noexcept = default;

const IntrinsicTriangulation& LoopSpace::triangulation() const { return impl_->triangulation; }
int LoopSpace::n_control_points() const { return impl_->n_vertices; }
int LoopSpace::n_patches() const { return static_cast<int>(impl_->patches.size()); }
const LoopOptions& LoopSpace::options() const { return impl_->options; }

std::array<Eigen::Vector2d, 3> LoopSpace::uv_corners(int face) const {
  return impl_->corners.at(static_cast<std::size_t>(face));
}

void LoopSpace::Impl::evaluate(int face, const Eigen::Vector3d& bary, BasisRow& row, std::vector<double>* uu,
                               std::vector<double>* uv, std::vector<double>* vv) const {
  row.clear();
  if (face < 0 || face >= triangulation.n_faces())
    throw InvalidInput("Loop space: face " + std::to_string(face) + " does not exist");
  // Ptex coordinates of Loop triangle f: corner 0 = (0,0), corner 1 = (1,0), corner 2 = (0,1).
  const double sum = bary.sum();
  double s = std::clamp(bary[1] / sum, 0.0, 1.0), t = std::clamp(bary[2] / sum, 0.0, 1.0);
  if (s + t > 1) {
    const double excess = s + t;
    s /= excess;
    t /= excess;
  }
  const Far::PatchTable::PatchHandle* handle = patch_map->FindPatch(face, s, t);
  if (!handle) {
    std::ostringstream msg;
    msg << "Loop space: no patch at face " << face << ", barycentric (" << bary.transpose() << ")";
    throw InvalidInput(msg.str());
  }
  const bool second = uu != nullptr;
  double w[kMaxPatchPoints], ws[kMaxPatchPoints], wt[kMaxPatchPoints];
  double wss[kMaxPatchPoints], wst[kMaxPatchPoints], wtt[kMaxPatchPoints];
  if (second)
    patch_table->EvaluateBasis(*handle, s, t, w, ws, wt, wss, wst, wtt);
  else
    patch_table->EvaluateBasis(*handle, s, t, w, ws, wt);
  // OpenSubdiv 3.5 pitfall: on a "rotated" sub-triangle of an adaptive Loop patch (the middle
  // one of a 4-split, parametrically reversed) EvaluateBasis scales the second-derivative
  // weights by the same −2^depth factor as the first derivatives instead of its square, so they
  // come back negated (found against finite differences, tests/loop_space_test.cpp).
  if (second && patch_table->GetPatchParam(*handle).IsTriangleRotated()) {
    for (int i = 0; i < patches[static_cast<std::size_t>(handle->patchIndex)].n_points; ++i) {
      wss[i] = -wss[i];
      wst[i] = -wst[i];
      wtt[i] = -wtt[i];
    }
  }
  const PatchExpansion& e = patches[static_cast<std::size_t>(handle->patchIndex)];
  const Eigen::Matrix2d& K = grad_map[static_cast<std::size_t>(face)];
  const std::size_t n = e.support.size();
  row.control = e.support;
  row.value.resize(n);
  row.du.resize(n);
  row.dv.resize(n);
  if (second) {
    uu->resize(n);
    uv->resize(n);
    vv->resize(n);
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double* col = &e.matrix[j * static_cast<std::size_t>(e.n_points)];
    double n0 = 0, n_s = 0, n_t = 0, n_ss = 0, n_st = 0, n_tt = 0;
    for (int i = 0; i < e.n_points; ++i) {
      n0 += w[i] * col[i];
      n_s += ws[i] * col[i];
      n_t += wt[i] * col[i];
      if (second) {
        n_ss += wss[i] * col[i];
        n_st += wst[i] * col[i];
        n_tt += wtt[i] * col[i];
      }
    }
    row.value[j] = n0;
    // Chain rule: ∇_uv = K ∇_st, H_uv = K H_st Kᵀ (K = J^{-T}, J constant on the face).
    row.du[j] = K(0, 0) * n_s + K(0, 1) * n_t;
    row.dv[j] = K(1, 0) * n_s + K(1, 1) * n_t;
    if (second) {
      Eigen::Matrix2d H;
      H << n_ss, n_st, n_st, n_tt;
      const Eigen::Matrix2d Huv = K * H * K.transpose();
      (*uu)[j] = Huv(0, 0);
      (*uv)[j] = Huv(0, 1);
      (*vv)[j] = Huv(1, 1);
    }
  }
}

void LoopSpace::basis(int face, const Eigen::Vector3d& barycentric, BasisRow& row) const {
  impl_->evaluate(face, barycentric, row, nullptr, nullptr, nullptr);
}

void LoopSpace::basis_second(int face, const Eigen::Vector3d& barycentric, BasisRow& row, std::vector<double>& uu,
                             std::vector<double>& uv, std::vector<double>& vv) const {
  impl_->evaluate(face, barycentric, row, &uu, &uv, &vv);
}

SplinePoint LoopSpace::evaluate(const std::vector<Vec3>& control, int face, const Eigen::Vector3d& barycentric) const {
  thread_local BasisRow row;
  basis(face, barycentric, row);
  return combine(row, control);
}

std::vector<FairingNode> LoopSpace::fairing_nodes(int face) const {
  const int n = impl_->options.fairing_subdivisions;
  const auto q = uv_corners(face);
  const double area = 0.5 * std::abs((q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x());
  const double w = area / (n * n);
  std::vector<FairingNode> nodes;
  nodes.reserve(static_cast<std::size_t>(n * n));
  BasisRow row;
  auto add = [&](double i, double j) {  // centroid at lattice coordinates (i, j) / n
    FairingNode node;
    const Eigen::Vector3d bary(1 - (i + j) / n, i / n, j / n);
    impl_->evaluate(face, bary, row, &node.uu, &node.uv, &node.vv);
    node.control = row.control;
    node.weight = w;
    nodes.push_back(std::move(node));
  };
  // The n² subtriangles of the n-split: upright (i, j), (i+1, j), (i, j+1) and inverted
  // (i+1, j), (i+1, j+1), (i, j+1); centroid = mean of the corners.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; i + j < n; ++j) {
      add(i + 1.0 / 3, j + 1.0 / 3);
      if (i + j + 1 < n) add(i + 2.0 / 3, j + 2.0 / 3);
    }
  }
  return nodes;
}

std::vector<Vec3> LoopSpace::initial_controls(const std::vector<Vec3>& points) const {
  if (points.size() != static_cast<std::size_t>(impl_->n_vertices))
    throw InvalidInput("Loop space: initial_controls got " + std::to_string(points.size()) + " points for " +
                       std::to_string(impl_->n_vertices) + " vertices");
  return points;
}

std::vector<Vec3> LoopSpace::limit_points(const std::vector<Vec3>& control) const {
  if (control.size() != static_cast<std::size_t>(impl_->n_vertices))
    throw InvalidInput("Loop space: limit_points got " + std::to_string(control.size()) + " control points for " +
                       std::to_string(impl_->n_vertices) + " vertices");
  std::vector<Point3> src(control.size()), dst(control.size());
  for (std::size_t v = 0; v < control.size(); ++v) src[v].p = control[v];
  Far::PrimvarRefinerReal<double> primvar(*impl_->base_refiner);
  primvar.Limit(src, dst);
  std::vector<Vec3> out(control.size());
  for (std::size_t v = 0; v < control.size(); ++v) out[v] = dst[v].p;
  return out;
}

}  // namespace msp
