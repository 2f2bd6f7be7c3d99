# onestack_add_library(<name> SOURCES <src>... [PUBLIC <lib>...] [PRIVATE <lib>...])
# A shared library of the project: target onestack_<name>, alias onestack::<name>, headers
# from ./include (installed), exported in the partner SDK.
function(onestack_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(onestack_${name} SHARED ${ARG_SOURCES})
  add_library(onestack::${name} ALIAS onestack_${name})
  set_target_properties(onestack_${name} PROPERTIES EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(onestack_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(onestack_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  install(TARGETS onestack_${name} EXPORT onestackTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
