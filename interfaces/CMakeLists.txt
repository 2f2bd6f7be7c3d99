add_library(onestack_interfaces SHARED src/topics.cpp)
add_library(onestack::interfaces ALIAS onestack_interfaces)
set_target_properties(onestack_interfaces PROPERTIES EXPORT_NAME interfaces
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(onestack_interfaces PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(onestack_interfaces PUBLIC onestack::runtime)

install(TARGETS onestack_interfaces EXPORT onestackTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/onestack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")

if(ONESTACK_BUILD_TESTS)
  add_subdirectory(test)
endif()
