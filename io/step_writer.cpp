#include "msp/io/step_writer.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "msp/core/errors.h"
#include "msp/io/atomic_file.h"
#include "msp/io/cad_shell.h"
#include "msp/core/stopwatch.h"

#ifdef MSP_HAVE_OCCT
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Geom_BSplineSurface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <UnitsMethods.hxx>
#include <STEPControl_Writer.hxx>
#include <ShapeAnalysis_FreeBounds.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <XSControl_WorkSession.hxx>
#endif

namespace msp {

int StepPatch::poles_u() const {
  if (knots_u.empty()) return degree_u + 1;
  int s = 0;
  for (int m : mults_u) s += m;
  return s - degree_u - 1;
}
int StepPatch::poles_v() const {
  if (knots_v.empty()) return degree_v + 1;
  int s = 0;
  for (int m : mults_v) s += m;
  return s - degree_v - 1;
}

namespace {
//! "" if the knots are as StepPatch requires, else why not.
std::string knot_problem(const std::vector<double>& k, const std::vector<int>& m, int degree) {
  if (k.empty() && m.empty()) return "";
  if (k.size() < 2 || k.size() != m.size()) return "needs at least 2 knots and one multiplicity per knot";
  if (k.front() != 0.0 || k.back() != 1.0) return "knots must run from 0 to 1";
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (i > 0 && !(k[i] > k[i - 1])) return "knots must increase";
    const int lo = i == 0 || i + 1 == k.size() ? degree + 1 : 1;
    if (m[i] < lo || m[i] > degree + 1 || (i > 0 && i + 1 < k.size() && m[i] > degree))
      return "multiplicity " + std::to_string(m[i]) + " of knot " + std::to_string(i) + " is not allowed";
  }
  return "";
}

void check_patches(const std::filesystem::path& path, const std::vector<StepPatch>& patches) {
  if (patches.empty()) throw InvalidInput(path.string() + ": write_step: no patch to write");
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const StepPatch& s = patches[p];
    const std::string name = path.string() + ": write_step: patch " + std::to_string(p);
    if (s.degree_u < 1 || s.degree_v < 1 || s.degree_u > 25 || s.degree_v > 25)
      throw InvalidInput(name + ": degree (" + std::to_string(s.degree_u) + ", " + std::to_string(s.degree_v) +
                         ") outside 1..25");
    for (const std::string& why : {knot_problem(s.knots_u, s.mults_u, s.degree_u), knot_problem(s.knots_v, s.mults_v, s.degree_v)})
      if (!why.empty()) throw InvalidInput(name + ": " + why);
    const std::size_t n = static_cast<std::size_t>(s.poles_u()) * static_cast<std::size_t>(s.poles_v());
    if (s.points.size() != n)
      throw InvalidInput(name + ": " + std::to_string(s.points.size()) + " control points, expected " +
                         std::to_string(n));
    for (const Vec3& x : s.points)
      if (!x.allFinite()) throw InvalidInput(name + ": a control point is not finite");
  }
}
}  // namespace

bool StepWriteOptions::is_valid(std::string* why) const {
  if (!(relative_tolerance > 0) || !(relative_tolerance < 1)) {
    if (why) *why = "relative_tolerance must lie in (0, 1), got " + format_g(relative_tolerance);
    return false;
  }
  return true;
}

#ifdef MSP_HAVE_OCCT

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void silence_occt() { Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream)); }

const char* occt_unit(LengthUnit u) {
  switch (u) {
    case LengthUnit::mm: return "MM";
    case LengthUnit::cm: return "CM";
    case LengthUnit::m: return "M";
    case LengthUnit::inch: return "INCH";
  }
  return "MM";
}

//! OpenCASCADE's session unit, always its default, the millimetre: the writers convert from it to
//! the file's unit and the readers into it. (Other session units are read once per session by
//! OCCT 7.6's translators and gave coordinates scaled by stale factors.) msp scales instead:
//! the shape is built in mm (coordinates × mm_per_unit), written in the model's unit, so the
//! file holds the model's numbers; read back, coordinates are divided by the unit's size in mm.
void set_session_mm() {
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  UnitsMethods::SetCasCadeLengthUnit(1.0, UnitsMethods_LengthUnit_Millimeter);
}
double mm_per_unit(LengthUnit u) { return metres_per_unit(u) * 1000; }

}  // namespace

bool step_support_available() { return true; }

namespace {
enum class CadFormat { step, iges };

StepWriteReport write_cad(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                          const StepWriteOptions& options, CadFormat format) {
  const std::string fn = format == CadFormat::step ? "write_step" : "write_iges";
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(path.string() + ": " + fn + ": " + why);
  check_patches(path, patches);
  silence_occt();
  StepWriteReport rep;
  const double mm = mm_per_unit(options.unit);
  std::vector<StepPatch> in_mm = patches;
  for (StepPatch& p : in_mm)
    for (Vec3& x : p.points) x *= mm;
  const TopoDS_Shape shape = build_cad_shell(path, in_mm, options, rep);
  in_mm = {};
  rep.diagonal /= mm;
  rep.tolerance /= mm;
  rep.max_edge_gap /= mm;
  AtomicFile file(path);
  const auto t = Clock::now();
  try {
    if (format == CadFormat::step) {
      // Set before the writer exists: its model takes the unit (and converts to it) on creation;
      // after the controller's first Init, which defines the statics with their defaults.
      STEPControl_Controller::Init();
      set_session_mm();
      Interface_Static::SetCVal("write.step.unit", occt_unit(options.unit));
      Interface_Static::SetCVal("write.step.schema", "AP214IS");
      Interface_Static::SetCVal("write.step.product.name", "msp spline surface");
      STEPControl_Writer writer;
      if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone)
        throw IOError(path.string() + ": write_step: the STEP translator refused the shape");
      rep.transfer_seconds = since(t);
      if (writer.Write(file.temp_path().c_str()) != IFSelect_RetDone)
        throw IOError(path.string() + ": write_step: cannot write (disk full or permissions?)");
    } else {
      IGESControl_Controller::Init();
      set_session_mm();
      Interface_Static::SetIVal("write.iges.brep.mode", 1);
      IGESControl_Writer writer(options.unit == LengthUnit::inch ? "IN" : occt_unit(options.unit), 1);
      if (!writer.AddShape(shape)) throw IOError(path.string() + ": write_iges: the IGES translator refused the shape");
      writer.ComputeModel();
      rep.transfer_seconds = since(t);
      if (!writer.Write(file.temp_path().c_str()))
        throw IOError(path.string() + ": write_iges: cannot write (disk full or permissions?)");
    }
  } catch (const Standard_Failure& e) {
    throw IOError(path.string() + ": " + fn + ": OpenCASCADE failed: " + std::string(e.GetMessageString()));
  }
  rep.write_seconds = since(t);
  std::error_code ec;
  rep.bytes = std::filesystem::file_size(file.temp_path(), ec);
  file.commit();
  return rep;
}
}  // namespace

StepWriteReport write_step(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options) {
  return write_cad(path, patches, options, CadFormat::step);
}

StepWriteReport write_iges(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options) {
  return write_cad(path, patches, options, CadFormat::iges);
}

struct StepModel::Impl {
  double scale = 1;  //!< model units per mm (OCCT's reader gives mm)
  TopoDS_Shape shape;
  std::vector<Handle(Geom_Surface)> surfaces;
};

StepModel::StepModel() : impl_(std::make_unique<Impl>()) {}
StepModel::~StepModel() = default;
StepModel::StepModel(StepModel&&) noexcept = default;
StepModel& StepModel::operator=(StepModel&&) noexcept = default;

int StepModel::n_faces() const { return static_cast<int>(impl_->surfaces.size()); }

Vec3 StepModel::evaluate(int face, double u, double v) const {
  const gp_Pnt p = impl_->surfaces.at(static_cast<std::size_t>(face))->Value(u, v);
  return impl_->scale * Vec3(p.X(), p.Y(), p.Z());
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
      out.push_back(impl_->scale * Vec3(p.X(), p.Y(), p.Z()));
    }
  return out;
}

CadShapeAnalysis StepModel::analyse() const {
  const auto t = Clock::now();
  CadShapeAnalysis a;
  const TopoDS_Shape& shape = impl_->shape;
  try {
    a.valid = BRepCheck_Analyzer(shape).IsValid();
    for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) ++a.solids;
    for (TopExp_Explorer e(shape, TopAbs_SHELL); e.More(); e.Next()) {
      ++a.shells;
      if (BRep_Tool::IsClosed(e.Current())) ++a.closed_shells;
    }
    for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) ++a.faces;
    ShapeAnalysis_FreeBounds free(shape);
    for (const TopoDS_Compound& c : {free.GetClosedWires(), free.GetOpenWires()})
      for (TopExp_Explorer e(c, TopAbs_EDGE); e.More(); e.Next()) ++a.free_edges;
    GProp_GProps area;
    BRepGProp::SurfaceProperties(shape, area, 1e-8);  // adaptive, to a relative 1e-8 per face
    a.area = area.Mass() * impl_->scale * impl_->scale;
    if (a.solids > 0) {
      GProp_GProps volume;
      BRepGProp::VolumeProperties(shape, volume, 1e-8);
      a.volume = volume.Mass() * impl_->scale * impl_->scale * impl_->scale;
    }
  } catch (const Standard_Failure& e) {
    throw IOError(std::string("StepModel::analyse: OpenCASCADE failed: ") + e.GetMessageString());
  }
  a.seconds = since(t);
  return a;
}

struct StepModelAccess {
  static StepModel::Impl& impl(StepModel& m) { return *m.impl_; }
};

namespace {
template <class Reader>
StepModel read_cad(const std::filesystem::path& path, LengthUnit unit, const char* fn) {
  silence_occt();
  StepModel m;
  const auto t = Clock::now();
  try {
    Reader reader;
    set_session_mm();
    StepModelAccess::impl(m).scale = 1 / mm_per_unit(unit);
    if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
      throw IOError(path.string() + ": " + fn + ": not a readable file");
    Interface_CheckIterator checks = reader.WS()->ModelCheckList();
    for (checks.Start(); checks.More(); checks.Next()) {
      m.fails += checks.Value()->NbFails();
      m.warnings += checks.Value()->NbWarnings();
    }
    m.roots = reader.TransferRoots();
    StepModelAccess::impl(m).shape = reader.OneShape();
    for (TopExp_Explorer e(StepModelAccess::impl(m).shape, TopAbs_FACE); e.More(); e.Next())
      StepModelAccess::impl(m).surfaces.push_back(BRep_Tool::Surface(TopoDS::Face(e.Current())));
  } catch (const Standard_Failure& e) {
    throw IOError(path.string() + ": " + fn + ": OpenCASCADE failed: " + std::string(e.GetMessageString()));
  }
  m.read_seconds = since(t);
  if (StepModelAccess::impl(m).surfaces.empty()) throw IOError(path.string() + ": " + fn + ": no face in the file");
  return m;
}
}  // namespace

StepModel read_step_surfaces(const std::filesystem::path& path, LengthUnit unit) {
  return read_cad<STEPControl_Reader>(path, unit, "read_step_surfaces");
}
StepModel read_iges_surfaces(const std::filesystem::path& path, LengthUnit unit) {
  IGESControl_Controller::Init();
  return read_cad<IGESControl_Reader>(path, unit, "read_iges_surfaces");
}

#else  // without OpenCASCADE

namespace {
constexpr const char* kNotBuilt =
    "STEP and IGES support was not built: msp was configured without OpenCASCADE (MSP_WITH_OCCT=OFF or the "
    "libocct-*-dev packages missing; see scripts/install-deps.sh)";
}  // namespace

bool step_support_available() { return false; }

StepWriteReport write_step(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput(path.string() + ": write_step: " + why);
  check_patches(path, patches);
  throw IOError(path.string() + ": " + kNotBuilt);
}
StepWriteReport write_iges(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options) {
  return write_step(path, patches, options);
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
CadShapeAnalysis StepModel::analyse() const { throw IOError(kNotBuilt); }
StepModel read_step_surfaces(const std::filesystem::path& path, LengthUnit) { throw IOError(path.string() + ": " + kNotBuilt); }
StepModel read_iges_surfaces(const std::filesystem::path& path, LengthUnit) { throw IOError(path.string() + ": " + kNotBuilt); }

#endif

}  // namespace msp
