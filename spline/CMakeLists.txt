# msp::spline — spline domain, Powell-Sabin and triangular B-splines, fitting with Ceres,
# the OpenSubdiv baseline (issues 6-7). Interface-only until those land: the target wires
# Ceres, OpenSubdiv and tinygltf once.
add_library(msp_spline INTERFACE)
add_library(msp::spline ALIAS msp_spline)
set_target_properties(msp_spline PROPERTIES EXPORT_NAME spline)
target_link_libraries(msp_spline INTERFACE msp_atlas Ceres::ceres OpenSubdiv::osdCPU TinyGLTF::TinyGLTF)
