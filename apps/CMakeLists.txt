# The one CLI binary: one file per subcommand; parsing, calling the library, reporting.
add_executable(msp main.cpp flow_command.cpp flow_options.cpp atlas_command.cpp atlas_export.cpp inspect_command.cpp inspect_report.cpp signature_command.cpp load_mesh.cpp repair_options.cpp
  hyperbolic_command.cpp hyperbolic_export.cpp hyperbolic_report.cpp teichmuller_command.cpp atlas_report.cpp
  fit_command.cpp)
target_compile_definitions(msp PRIVATE MSP_VERSION="${PROJECT_VERSION}")
target_include_directories(msp PRIVATE ${PROJECT_SOURCE_DIR})  # "apps/..."
target_link_libraries(msp PRIVATE msp_io msp_atlas msp_spline CLI11::CLI11 nlohmann_json::nlohmann_json msp_options)
install(TARGETS msp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
