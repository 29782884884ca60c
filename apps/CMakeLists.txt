# What the CLI and the Python module (python/) share: loading a surface, the option mappings and
# the JSON report builders (nlohmann::json stays out of the library's public headers). Static and
# never installed; position-independent (CMAKE_POSITION_INDEPENDENT_CODE) so the module links it.
add_library(msp_cli_support STATIC flow_options.cpp flow_report.cpp atlas_report.cpp atlas_export.cpp inspect_report.cpp
  load_mesh.cpp repair_options.cpp cli_common.cpp hyperbolic_export.cpp hyperbolic_report.cpp teichmuller_report.cpp fit_options.cpp)
target_include_directories(msp_cli_support PUBLIC ${PROJECT_SOURCE_DIR})  # "apps/..."
target_link_libraries(msp_cli_support PUBLIC msp_io msp_atlas msp_spline CLI11::CLI11 nlohmann_json::nlohmann_json
                      TBB::tbb PRIVATE msp_options)

# The one CLI binary: one file per subcommand; parsing, calling the library, reporting.
add_executable(msp main.cpp flow_command.cpp atlas_command.cpp inspect_command.cpp signature_command.cpp
  hyperbolic_command.cpp teichmuller_command.cpp fit_command.cpp check_atlas_command.cpp)
target_compile_definitions(msp PRIVATE MSP_VERSION="${PROJECT_VERSION}")
target_link_libraries(msp PRIVATE msp_cli_support msp_options)
install(TARGETS msp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
