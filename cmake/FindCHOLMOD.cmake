# Find SuiteSparse's CHOLMOD (Debian ships no CMake config for SuiteSparse 5.x).
# Defines CHOLMOD::CHOLMOD. The include directory is .../suitesparse because Eigen's
# CholmodSupport includes <cholmod.h>. Ceres defines SuiteSparse::CHOLMOD itself, so the
# target here has a different name.
find_path(CHOLMOD_INCLUDE_DIR NAMES cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
find_library(CHOLMOD_SUITESPARSECONFIG_LIBRARY NAMES suitesparseconfig)
find_library(CHOLMOD_AMD_LIBRARY NAMES amd)
find_library(CHOLMOD_COLAMD_LIBRARY NAMES colamd)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR
                                  CHOLMOD_SUITESPARSECONFIG_LIBRARY CHOLMOD_AMD_LIBRARY CHOLMOD_COLAMD_LIBRARY)
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
                        INTERFACE_LINK_LIBRARIES "${CHOLMOD_AMD_LIBRARY};${CHOLMOD_COLAMD_LIBRARY};${CHOLMOD_SUITESPARSECONFIG_LIBRARY}")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY CHOLMOD_SUITESPARSECONFIG_LIBRARY CHOLMOD_AMD_LIBRARY
                 CHOLMOD_COLAMD_LIBRARY)
