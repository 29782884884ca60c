# Debian's Ceres 2.1 config names ATLAS's libf77blas.so and libatlas.so in Ceres::ceres's link
# interface. They then precede libblas.so.3 in every binary's DT_NEEDED list, and the dynamic
# loader binds CHOLMOD's dgemm_/dsyrk_/dtrsm_ to ATLAS whatever update-alternatives selects
# (`LD_BIND_NOW=1 LD_DEBUG=bindings msp --help` shows it). Without them the same symbols come from
# libblas.so.3 — OpenBLAS where scripts/install-deps.sh installed it — and CHOLMOD's supernodal
# factorisations run on it (bench/fit_bench.cpp, bench/flow_bench.cpp). Ceres's own BLAS and
# LAPACK calls are satisfied by the libblas.so and liblapack.so that stay in the list.
# CMake's FindBLAS (run by Ceres's FindSuiteSparse) picks ATLAS the same way for BLAS::BLAS.
foreach(_msp_target Ceres::ceres BLAS::BLAS)
  if(TARGET ${_msp_target})
    get_target_property(_msp_links ${_msp_target} INTERFACE_LINK_LIBRARIES)
    if(_msp_links)
      list(FILTER _msp_links EXCLUDE REGEX "lib(f77blas|atlas)\\.so")
      set_target_properties(${_msp_target} PROPERTIES INTERFACE_LINK_LIBRARIES "${_msp_links}")
    endif()
  endif()
endforeach()
unset(_msp_links)
unset(_msp_target)
