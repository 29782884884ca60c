#include "msp/io/step_writer.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "msp/io/atomic_file.h"
#include "msp/core/errors.h"
#include "msp/core/stopwatch.h"

#ifdef MSP_HAVE_OCCT
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <XSControl_WorkSession.hxx>
#endif

namespace msp {

namespace {
void check_patches(const std::filesystem::path& path, const std::vector<StepPatch>& patches) {
  if (patches.empty()) throw InvalidInput(path.string() + ": write_step: no patch to write");
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const StepPatch& s = patches[p];
    const std::string name = path.string() + ": write_step: patch " + std::to_string(p);
    if (s.degree_u < 1 || s.degree_v < 1 || s.degree_u > 25 || s.degree_v > 25)
      throw InvalidInput(name + ": degree (" + std::to_string(s.degree_u) + ", " + std::to_string(s.degree_v) +
                         ") outside 1..25");
    const std::size_t n = static_cast<std::size_t>((s.degree_u + 1) * (s.degree_v + 1));
    if (s.points.size() != n)
      throw InvalidInput(name + ": " + std::to_string(s.points.size()) + " control points, expected " +
                         std::to_string(n));
    for (const Vec3& x : s.points)
      if (!x.allFinite()) throw InvalidInput(name + ": a control point is not finite");
  }
}
}  // namespace

bool StepWriteOptions::is_valid(std::string* why) const {
  if (!(relative_sewing_tolerance > 0) || !(relative_sewing_tolerance < 1)) {
    if (why) *why = "relative_sewing_tolerance must lie in (0, 1), got " + format_g(relative_sewing_tolerance);
    return false;
  }
  return true;
}

#ifdef MSP_HAVE_OCCT

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void silence_occt() { Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream)); }

Handle(Geom_BSplineSurface) bezier_surface(const StepPatch& s) {
  TColgp_Array2OfPnt poles(1, s.degree_u + 1, 1, s.degree_v + 1);
  for (int i = 0; i <= s.degree_u; ++i)
    for (int j = 0; j <= s.degree_v; ++j) {
      const Vec3& x = s.points[static_cast<std::size_t>(i * (s.degree_v + 1) + j)];
      poles.SetValue(i + 1, j + 1, gp_Pnt(x.x(), x.y(), x.z()));
    }
  TColStd_Array1OfReal knots(1, 2);
  knots.SetValue(1, 0.0);
  knots.SetValue(2, 1.0);
  TColStd_Array1OfInteger mu(1, 2), mv(1, 2);
  mu.SetValue(1, s.degree_u + 1);
  mu.SetValue(2, s.degree_u + 1);
  mv.SetValue(1, s.degree_v + 1);
  mv.SetValue(2, s.degree_v + 1);
  return new Geom_BSplineSurface(poles, knots, knots, mu, mv, s.degree_u, s.degree_v);
}
}  // namespace

bool step_support_available() { return true; }

StepWriteReport write_step(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(path.string() + ": write_step: " + why);
  check_patches(path, patches);
  silence_occt();
  StepWriteReport rep;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const StepPatch& s : patches)
    for (const Vec3& x : s.points) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  rep.diagonal = (hi - lo).norm();
  rep.sewing_tolerance = options.relative_sewing_tolerance * std::max(rep.diagonal, 1e-300);
  AtomicFile file(path);
  try {
    auto t = Clock::now();
    std::vector<TopoDS_Face> faces;
    faces.reserve(patches.size());
    for (std::size_t p = 0; p < patches.size(); ++p) {
      BRepBuilderAPI_MakeFace mf(bezier_surface(patches[p]), 0.0, 1.0, 0.0, 1.0, 1e-3 * rep.sewing_tolerance);
      if (!mf.IsDone())
        throw IOError(path.string() + ": write_step: OpenCASCADE cannot make a face of patch " + std::to_string(p));
      faces.push_back(mf.Face());
    }
    rep.faces = static_cast<int>(faces.size());
    rep.build_seconds = since(t);

    t = Clock::now();
    TopoDS_Shape shape;
    if (options.sew) {
      BRepBuilderAPI_Sewing sewing(rep.sewing_tolerance);
      for (const TopoDS_Face& f : faces) sewing.Add(f);
      sewing.Perform();
      shape = sewing.SewedShape();
      rep.free_edges = sewing.NbFreeEdges();
      rep.multiple_edges = sewing.NbMultipleEdges();
      rep.degenerated_shapes = sewing.NbDegeneratedShapes();
    } else {
      TopoDS_Compound c;
      BRep_Builder b;
      b.MakeCompound(c);
      for (const TopoDS_Face& f : faces) b.Add(c, f);
      shape = c;
      rep.free_edges = -1;
    }
    for (TopExp_Explorer e(shape, TopAbs_SHELL); e.More(); e.Next()) ++rep.shells;
    rep.sew_seconds = since(t);

    t = Clock::now();
    STEPControl_Writer writer;
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    Interface_Static::SetCVal("write.step.product.name", "msp spline surface");
    if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone)
      throw IOError(path.string() + ": write_step: the STEP translator refused the shape");
    if (writer.Write(file.temp_path().c_str()) != IFSelect_RetDone)
      throw IOError(path.string() + ": write_step: cannot write (disk full or permissions?)");
    rep.write_seconds = since(t);
  } catch (const Standard_Failure& e) {
    throw IOError(path.string() + ": write_step: OpenCASCADE failed: " + std::string(e.GetMessageString()));
  }
  std::error_code ec;
  rep.bytes = std::filesystem::file_size(file.temp_path(), ec);
  file.commit();
  return rep;
}

struct StepModel::Impl {
  std::vector<Handle(Geom_Surface)> surfaces;
};

StepModel::StepModel() : impl_(std::make_unique<Impl>()) {}
StepModel::~StepModel() = default;
StepModel::StepModel(StepModel&&) noexcept = default;
StepModel& StepModel::operator=(StepModel&&) noexcept = default;

int StepModel::n_faces() const { return static_cast<int>(impl_->surfaces.size()); }

Vec3 StepModel::evaluate(int face, double u, double v) const {
  const gp_Pnt p = impl_->surfaces.at(static_cast<std::size_t>(face))->Value(u, v);
  return {p.X(), p.Y(), p.Z()};
}

std::array<double, 4> StepModel::bounds(int face) const {
  std::array<double, 4> b{};
  impl_->surfaces.at(static_cast<std::size_t>(face))->Bounds(b[0], b[1], b[2], b[3]);
  return b;
}

std::vector<Vec3> StepModel::poles(int face, int* degree_u, int* degree_v) const {
  const Handle(Geom_BSplineSurface) s =
      Handle(Geom_BSplineSurface)::DownCast(impl_->surfaces.at(static_cast<std::size_t>(face)));
  std::vector<Vec3> out;
  if (s.IsNull()) return out;
  if (degree_u) *degree_u = s->UDegree();
  if (degree_v) *degree_v = s->VDegree();
  for (int i = 1; i <= s->NbUPoles(); ++i)
    for (int j = 1; j <= s->NbVPoles(); ++j) {
      const gp_Pnt p = s->Pole(i, j);
      out.emplace_back(p.X(), p.Y(), p.Z());
    }
  return out;
}

StepModel read_step_surfaces(const std::filesystem::path& path) {
  silence_occt();
  StepModel m;
  try {
    STEPControl_Reader reader;
    if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
      throw IOError(path.string() + ": read_step_surfaces: not a readable STEP file");
    Interface_CheckIterator checks = reader.WS()->ModelCheckList();
    for (checks.Start(); checks.More(); checks.Next()) {
      m.fails += checks.Value()->NbFails();
      m.warnings += checks.Value()->NbWarnings();
    }
    m.roots = reader.TransferRoots();
    const TopoDS_Shape shape = reader.OneShape();
    for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next())
      m.impl_->surfaces.push_back(BRep_Tool::Surface(TopoDS::Face(e.Current())));
  } catch (const Standard_Failure& e) {
    throw IOError(path.string() + ": read_step_surfaces: OpenCASCADE failed: " + std::string(e.GetMessageString()));
  }
  if (m.impl_->surfaces.empty()) throw IOError(path.string() + ": read_step_surfaces: no face in the file");
  return m;
}

#else  // without OpenCASCADE

namespace {
constexpr const char* kNotBuilt =
    "STEP support was not built: msp was configured without OpenCASCADE (MSP_WITH_OCCT=OFF or the libocct-*-dev "
    "packages missing; see scripts/install-deps.sh)";
}  // namespace

bool step_support_available() { return false; }

StepWriteReport write_step(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(path.string() + ": write_step: " + why);
  check_patches(path, patches);
  throw IOError(path.string() + ": " + kNotBuilt);
}

struct StepModel::Impl {};
StepModel::StepModel() : impl_(std::make_unique<Impl>()) {}
StepModel::~StepModel() = default;
StepModel::StepModel(StepModel&&) noexcept = default;
StepModel& StepModel::operator=(StepModel&&) noexcept = default;
int StepModel::n_faces() const { return 0; }
Vec3 StepModel::evaluate(int, double, double) const { throw IOError(kNotBuilt); }
std::array<double, 4> StepModel::bounds(int) const { throw IOError(kNotBuilt); }
std::vector<Vec3> StepModel::poles(int, int*, int*) const { throw IOError(kNotBuilt); }
StepModel read_step_surfaces(const std::filesystem::path& path) { throw IOError(path.string() + ": " + kNotBuilt); }

#endif

}  // namespace msp
