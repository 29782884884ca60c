# msp_add_layer(<target> FOLDER <dir> EXPORT_NAME <name> COMPONENT <component>
#               SOURCES <cpp...> [PUBLIC <dep...>] [PRIVATE <dep...>] [INTERNAL_HEADERS <h...>])
#
# One layer of msp: a library built from the .cpp files of one folder. Its headers are reached as
# "msp/<dir>/<file>.h" through an include root that holds that folder alone
# (<build>/include/<target>/msp/<dir> → the source folder), so a file sees exactly the layers its
# target links: an #include of a layer it may not use fails to compile (docs/design.md, "Layers").
# The headers not named INTERNAL_HEADERS are installed under <prefix>/include/msp/<dir>, the
# library into the export set msp-<component>-targets.
function(msp_add_layer target)
  cmake_parse_arguments(L "" "FOLDER;EXPORT_NAME;COMPONENT" "SOURCES;PUBLIC;PRIVATE;INTERNAL_HEADERS" ${ARGN})
  add_library(${target} ${L_SOURCES})
  add_library(msp::${L_EXPORT_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${L_EXPORT_NAME})

  set(root "${PROJECT_BINARY_DIR}/include/${target}")
  set(link "${root}/msp/${L_FOLDER}")
  get_filename_component(parent "${link}" DIRECTORY)
  file(MAKE_DIRECTORY "${parent}")
  if(NOT IS_SYMLINK "${link}")
    file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${L_FOLDER}" "${link}" SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} $<BUILD_INTERFACE:msp_options>)

  file(GLOB headers RELATIVE "${PROJECT_SOURCE_DIR}/${L_FOLDER}" "${PROJECT_SOURCE_DIR}/${L_FOLDER}/*.h")
  foreach(h IN LISTS L_INTERNAL_HEADERS)
    if(NOT h IN_LIST headers)
      message(FATAL_ERROR "msp_add_layer(${target}): internal header ${h} is not in ${L_FOLDER}")
    endif()
    list(REMOVE_ITEM headers ${h})
  endforeach()
  list(TRANSFORM headers PREPEND "${PROJECT_SOURCE_DIR}/${L_FOLDER}/")
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/msp/${L_FOLDER} COMPONENT ${L_COMPONENT})
  install(TARGETS ${target} EXPORT msp-${L_COMPONENT}-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_property(GLOBAL APPEND PROPERTY MSP_COMPONENTS ${L_COMPONENT})
endfunction()
