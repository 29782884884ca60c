#pragma once
//! Internal to msp::io (OpenCASCADE types): the shell of write_step / write_iges built from the
//! patches' own topology (io/step_writer.h describes the construction).
#ifdef MSP_HAVE_OCCT
#include <TopoDS_Shape.hxx>

#include <filesystem>
#include <vector>

#include "msp/io/step_writer.h"

namespace msp {

//! Fills rep's topology counts, tolerances and build_seconds. The patches are checked already.
//! \throw IOError naming the file if OpenCASCADE fails.
TopoDS_Shape build_cad_shell(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                             const StepWriteOptions& options, StepWriteReport& rep);

}  // namespace msp
#endif
