# msp::atlas_charts — Charts over a layout: planar layout, the chart atlas with its transition maps, motion fits (rigid, homography), verification.
msp_add_layer(msp_atlas_charts FOLDER atlas/charts EXPORT_NAME atlas_charts COMPONENT atlas
  SOURCES atlas_verification.cpp chart_atlas.cpp homography_fit.cpp planar_layout.cpp rigid_motion.cpp uv_atlas_check.cpp
  PUBLIC msp_atlas_topology
  PRIVATE CHOLMOD::CHOLMOD QD::QD MPFR::MPFR)
