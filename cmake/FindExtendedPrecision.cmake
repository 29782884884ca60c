# Find the extended-precision arithmetic behind msp/core/precision.h: Bailey's QD (libqd-dev,
# double-double) and GNU MPFR (libmpfr-dev, with GMP). Debian ships no CMake config for either.
# Defines QD::QD and MPFR::MPFR.
find_path(QD_INCLUDE_DIR NAMES qd/dd_real.h)
find_library(QD_LIBRARY NAMES qd)
find_path(MPFR_INCLUDE_DIR NAMES mpfr.h)
find_library(MPFR_LIBRARY NAMES mpfr)
find_library(GMP_LIBRARY NAMES gmp)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(ExtendedPrecision REQUIRED_VARS QD_LIBRARY QD_INCLUDE_DIR MPFR_LIBRARY
                                  MPFR_INCLUDE_DIR GMP_LIBRARY)
if(ExtendedPrecision_FOUND AND NOT TARGET QD::QD)
  add_library(QD::QD UNKNOWN IMPORTED)
  set_target_properties(QD::QD PROPERTIES IMPORTED_LOCATION "${QD_LIBRARY}" INTERFACE_INCLUDE_DIRECTORIES "${QD_INCLUDE_DIR}")
endif()
if(ExtendedPrecision_FOUND AND NOT TARGET MPFR::MPFR)
  add_library(MPFR::MPFR UNKNOWN IMPORTED)
  set_target_properties(MPFR::MPFR PROPERTIES IMPORTED_LOCATION "${MPFR_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${MPFR_INCLUDE_DIR}" INTERFACE_LINK_LIBRARIES "${GMP_LIBRARY}")
endif()
mark_as_advanced(QD_INCLUDE_DIR QD_LIBRARY MPFR_INCLUDE_DIR MPFR_LIBRARY GMP_LIBRARY)
