# MSP_CORPUS_DIR: the optional shared mesh corpus (a folder with MANIFEST.md), read by the tests
# labelled `corpus` and by the benchmarks (docs/testing.md). Default: ../shared/data/meshes beside
# the source tree when it exists, otherwise empty. Empty: the corpus tests are not registered.
# Set but without MANIFEST.md: a configure error.
include_guard(GLOBAL)
set(_msp_corpus_default "")
if(EXISTS "${PROJECT_SOURCE_DIR}/../shared/data/meshes/MANIFEST.md")
  get_filename_component(_msp_corpus_default "${PROJECT_SOURCE_DIR}/../shared/data/meshes" ABSOLUTE)
endif()
set(MSP_CORPUS_DIR "${_msp_corpus_default}" CACHE PATH
    "The shared mesh corpus with MANIFEST.md; empty: the corpus tests are not registered")
if(MSP_CORPUS_DIR)
  if(NOT EXISTS "${MSP_CORPUS_DIR}/MANIFEST.md")
    message(FATAL_ERROR "MSP_CORPUS_DIR='${MSP_CORPUS_DIR}' holds no MANIFEST.md: point it at the shared "
                        "mesh corpus or set it empty (-DMSP_CORPUS_DIR=) to leave the corpus tests out")
  endif()
  message(STATUS "Mesh corpus: ${MSP_CORPUS_DIR}")
else()
  message(STATUS "MSP_CORPUS_DIR is empty: the corpus tests are not registered (docs/testing.md)")
endif()
