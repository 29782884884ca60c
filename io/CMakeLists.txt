# msp::io — the only place that knows OpenMesh, tinygltf, OpenCASCADE and JSON: readers,
# validation and repair, topology, writers, reports, progress, atomic file writes.
add_library(msp_io
  atomic_file.cpp
  cone_file.cpp
  cut_file.cpp
  edge_table.cpp
  file_precheck.cpp
  gltf_writer.cpp
  inspect_report.cpp
  metric_file.cpp
  progress.cpp
  read_mesh.cpp
  repair.cpp
  step_writer.cpp
  svg_picture.cpp
  topology.cpp
  triangle_mesh.cpp
  validate.cpp
  write_mesh.cpp)
add_library(msp::io ALIAS msp_io)
set_target_properties(msp_io PROPERTIES EXPORT_NAME io)
target_include_directories(msp_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/msp>)
target_link_libraries(msp_io
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE OpenMeshCore TinyGLTF::TinyGLTF Stb::Stb $<BUILD_INTERFACE:msp_options>)
if(MSP_WITH_OCCT)
  # OCCT's targets carry no include directories; SYSTEM keeps its headers out of -Werror.
  target_compile_definitions(msp_io PRIVATE MSP_HAVE_OCCT)
  target_include_directories(msp_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(msp_io PRIVATE TKSTEP TKSTEPAttr TKSTEPBase TKSTEP209 TKXSBase TKShHealing TKTopAlgo TKGeomAlgo
                                       TKBRep TKGeomBase TKG3d TKG2d TKMath TKernel)
endif()
