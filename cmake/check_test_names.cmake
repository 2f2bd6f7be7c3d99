# Fails when a Catch2 TEST_CASE name holds a ';': CMake splits it into two arguments, and
# catch_discover_tests' test then runs no test at all and passes.
file(GLOB_RECURSE sources ${SOURCE_DIR}/runtime/*.cpp ${SOURCE_DIR}/interfaces/*.cpp ${SOURCE_DIR}/plugins/*.cpp
     ${SOURCE_DIR}/vehicles/*.cpp ${SOURCE_DIR}/tools/*.cpp ${SOURCE_DIR}/tests/*.cpp)
set(bad "")
foreach(f IN LISTS sources)
  file(STRINGS ${f} lines REGEX "TEST_CASE\\(\"[^\"]*\\;")
  foreach(l IN LISTS lines)
    string(APPEND bad "\n  ${f}: ${l}")
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "test names with ';' never run under ctest (rename them):${bad}")
endif()
