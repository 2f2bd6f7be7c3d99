# DDS types and conversions (libonestack_dds): C++ for every IDL in idl/, generated at
# build time by Debian's fastddsgen, plus the onestack <-> DDS conversions, the type
# registry the tools use, and the host-local participant factory.
find_package(fastrtps REQUIRED)
find_package(fastcdr REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(idl_root ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(GLOB idl_all CONFIGURE_DEPENDS ${idl_root}/*/msg/*.idl)
set(generated_sources)
set(packages builtin_interfaces std_msgs geometry_msgs nav_msgs sensor_msgs diagnostic_msgs tf2_msgs onestack_msgs)
foreach(pkg IN LISTS packages)
  file(GLOB pkg_idl CONFIGURE_DEPENDS ${idl_root}/${pkg}/msg/*.idl)
  set(outputs)
  set(copies)
  foreach(idl IN LISTS pkg_idl)
    get_filename_component(type ${idl} NAME_WE)
    foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
      list(APPEND outputs ${gen_root}/${pkg}/msg/${type}${suffix})
      list(APPEND copies COMMAND ${CMAKE_COMMAND} -E copy_if_different
        ${gen_root}/_work/${pkg}/${type}${suffix} ${gen_root}/${pkg}/msg/${type}${suffix})
    endforeach()
    list(APPEND generated_sources ${gen_root}/${pkg}/msg/${type}.cxx ${gen_root}/${pkg}/msg/${type}PubSubTypes.cxx)
  endforeach()
  # One fastddsgen run per package (it is a JVM start); it also emits the IDLs a package
  # includes, so it writes into a scratch folder and only the package's own files are kept.
  add_custom_command(OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_root}/_work/${pkg} ${gen_root}/${pkg}/msg
    COMMAND ${FASTDDSGEN} -replace -I ${idl_root} -d ${gen_root}/_work/${pkg} ${pkg_idl}
    ${copies}
    DEPENDS ${idl_all}
    COMMENT "fastddsgen: ${pkg}"
    VERBATIM)
endforeach()
set_source_files_properties(${generated_sources} PROPERTIES COMPILE_OPTIONS "-w")

onestack_add_library(dds
  SOURCES ${generated_sources} src/participant.cpp src/convert.cpp src/json.cpp src/types.cpp src/validate.cpp
  PUBLIC onestack::interfaces onestack::map fastrtps fastcdr nlohmann_json::nlohmann_json)
target_include_directories(onestack_dds PUBLIC $<BUILD_INTERFACE:${gen_root}>)

if(ONESTACK_BUILD_TESTS)
  add_subdirectory(test)
endif()

# Partner SDK: the conversion headers and the generated type headers.
install(DIRECTORY include/onestack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${gen_root}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h"
  PATTERN "_work" EXCLUDE)
install(DIRECTORY idl msg DESTINATION ${CMAKE_INSTALL_DATADIR}/onestack/dds)
