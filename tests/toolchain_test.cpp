// The design card's libraries are wired into the build and work as msp will use them: each
// check computes something with a known answer.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <ceres/ceres.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <tiny_gltf.h>

#include <gtest/gtest.h>

namespace {

TEST(Toolchain, CholmodSolvesLikeEigen) {
  // 1D Laplacian plus identity: SPD, tridiagonal.
  const int n = 200;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 3.0);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -1.0);
      t.emplace_back(i + 1, i, -1.0);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1, 1);
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> cholmod;
  cholmod.compute(A);
  ASSERT_EQ(cholmod.info(), Eigen::Success);
  const Eigen::VectorXd x = cholmod.solve(b);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  EXPECT_LT((x - ldlt.solve(b)).norm(), 1e-12);
  EXPECT_LT((A * x - b).norm(), 1e-12);
}

struct LineResidual {
  double x, y;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = a[0] * x + b[0] - y;
    return true;
  }
};

TEST(Toolchain, CeresFitsALineExactly) {
  double a = 0, b = 0;
  ceres::Problem problem;
  for (int i = 0; i < 10; ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 1, 1>(new LineResidual{double(i), 2.0 * i + 1}),
                             nullptr, &a, &b);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  EXPECT_NEAR(a, 2.0, 1e-10);
  EXPECT_NEAR(b, 1.0, 1e-10);
}

TEST(Toolchain, OpenSubdivRefinesATetrahedronWithLoop) {
  using namespace OpenSubdiv;
  const int verts_per_face[4] = {3, 3, 3, 3};
  const int indices[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  Far::TopologyDescriptor desc;
  desc.numVertices = 4;
  desc.numFaces = 4;
  desc.numVertsPerFace = verts_per_face;
  desc.vertIndicesPerFace = indices;
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  Sdc::Options sdc;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, sdc)));
  ASSERT_TRUE(refiner);
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(2));
  // Each Loop step: V' = V + E, F' = 4F, E' = 2E + 3F.
  EXPECT_EQ(refiner->GetLevel(1).GetNumVertices(), 4 + 6);
  EXPECT_EQ(refiner->GetLevel(2).GetNumFaces(), 64);
  EXPECT_EQ(refiner->GetLevel(2).GetNumVertices(), 10 + 24);
}

TEST(Toolchain, TinyGltfWritesAndReadsAModel) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "msp toolchain test";
  tinygltf::Buffer buffer;
  buffer.data = {1, 2, 3, 4};
  model.buffers.push_back(buffer);
  tinygltf::TinyGLTF gltf;
  std::ostringstream out;
  ASSERT_TRUE(gltf.WriteGltfSceneToStream(&model, out, false, true));
  tinygltf::Model back;
  std::string err, warn;
  const std::string text = out.str();
  ASSERT_TRUE(gltf.LoadBinaryFromMemory(&back, &err, &warn, reinterpret_cast<const unsigned char*>(text.data()),
                                        static_cast<unsigned>(text.size())))
      << err;
  ASSERT_EQ(back.buffers.size(), 1u);
  EXPECT_EQ(back.buffers[0].data, buffer.data);
  EXPECT_EQ(back.asset.generator, "msp toolchain test");
}

}  // namespace
