# msp::atlas_flat — The flat (affine) pipeline: deck transformations, flat atlas, fundamental polygon, circle domains, conformal signatures.
msp_add_layer(msp_atlas_flat FOLDER atlas/flat EXPORT_NAME atlas_flat COMPONENT atlas
  SOURCES circle_domain.cpp conformal_signature.cpp deck_transformations.cpp flat_atlas.cpp fundamental_polygon.cpp
  PUBLIC msp_atlas_charts msp_atlas_metric)
