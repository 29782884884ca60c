# Find OpenSubdiv's CPU library. Debian's OpenSubdivConfig.cmake refers to libosdCPU.a,
# which the package does not ship, so this module finds the header and shared library itself.
# Defines OpenSubdiv::osdCPU and OpenSubdiv_VERSION.
find_path(OpenSubdiv_INCLUDE_DIR NAMES opensubdiv/version.h)
find_library(OpenSubdiv_LIBRARY NAMES osdCPU)
if(OpenSubdiv_INCLUDE_DIR AND EXISTS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h")
  file(STRINGS "${OpenSubdiv_INCLUDE_DIR}/opensubdiv/version.h" _osd_version_line
       REGEX "#define OPENSUBDIV_VERSION_NUMBER [0-9]+")
  string(REGEX REPLACE ".*OPENSUBDIV_VERSION_NUMBER ([0-9]+).*" "\\1" _osd_number "${_osd_version_line}")
  if(_osd_number)
    math(EXPR _major "${_osd_number} / 10000")
    math(EXPR _minor "(${_osd_number} / 100) % 100")
    math(EXPR _patch "${_osd_number} % 100")
    set(OpenSubdiv_VERSION "${_major}.${_minor}.${_patch}")
  endif()
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenSubdiv REQUIRED_VARS OpenSubdiv_LIBRARY OpenSubdiv_INCLUDE_DIR
                                  VERSION_VAR OpenSubdiv_VERSION)
if(OpenSubdiv_FOUND AND NOT TARGET OpenSubdiv::osdCPU)
  add_library(OpenSubdiv::osdCPU UNKNOWN IMPORTED)
  set_target_properties(OpenSubdiv::osdCPU PROPERTIES IMPORTED_LOCATION "${OpenSubdiv_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${OpenSubdiv_INCLUDE_DIR}")
endif()
mark_as_advanced(OpenSubdiv_INCLUDE_DIR OpenSubdiv_LIBRARY)
