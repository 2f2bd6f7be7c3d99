# A check by an independent reader from npm (tests/dds/wire/package.json, installed by
# tools/install-deps): SAMPLES writes its files into a scratch folder, `node SCRIPT folder
# ARGS...` reads them back. Without Node.js or the npm packages the test fails and says what
# to run (a check that silently skips checks nothing).
set(ONESTACK_NODE_CHECK_RUNNER ${CMAKE_CURRENT_LIST_DIR}/run_node_check.cmake)
function(onestack_add_node_check name)
  cmake_parse_arguments(A "" "SAMPLES;SCRIPT" "ARGS" ${ARGN})
  find_program(NODE_EXECUTABLE NAMES node nodejs)
  set(node "${NODE_EXECUTABLE}")
  if(NOT NODE_EXECUTABLE)
    set(node "")
  endif()
  string(REPLACE ";" "|" args "${A_ARGS}")
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSAMPLES=${A_SAMPLES} -DNODE=${node} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}
            -DSCRIPT=${A_SCRIPT} "-DARGS=${args}" -DMODULES=${CMAKE_SOURCE_DIR}/tests/dds/wire/node_modules
            -P ${ONESTACK_NODE_CHECK_RUNNER})
endfunction()
