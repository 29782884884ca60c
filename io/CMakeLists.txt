# msp::io — files: mesh readers and writers (msp's own, exact in double), glTF (tinygltf, stb), STEP (OpenCASCADE,
# optional), SVG pictures, cone/cut/metric files, atomic writes. The only layer that knows those
# libraries; none of their types is in a header.
msp_add_layer(msp_io FOLDER io EXPORT_NAME io COMPONENT io
  SOURCES atomic_file.cpp cone_file.cpp cut_file.cpp gltf_writer.cpp mesh_text_parsing.cpp metric_file.cpp uv_mesh_file.cpp
          read_mesh.cpp read_obj_off.cpp read_ply_stl.cpp cad_shell.cpp step_writer.cpp svg_picture.cpp write_mesh.cpp
  PUBLIC msp_core
  PRIVATE OpenMeshCore $<BUILD_INTERFACE:TinyGLTF::TinyGLTF> $<BUILD_INTERFACE:Stb::Stb>
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
  INTERNAL_HEADERS mesh_parsers.h cad_shell.h)
if(MSP_WITH_OCCT)
  # OCCT's targets carry no include directories; SYSTEM keeps its headers out of -Werror.
  target_compile_definitions(msp_io PRIVATE MSP_HAVE_OCCT)
  target_include_directories(msp_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(msp_io PRIVATE TKSTEP TKSTEPAttr TKSTEPBase TKSTEP209 TKIGES TKXSBase TKShHealing TKTopAlgo
                                       TKGeomAlgo TKBRep TKGeomBase TKG3d TKG2d TKMath TKernel)
endif()
