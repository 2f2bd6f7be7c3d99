# Example plugins: exercise every runtime feature; used by tests and configs/example_pipeline.yaml.
onestack_add_plugin(example_plugins SOURCES src/example_plugins.cpp)
onestack_add_plugin(example_stages SOURCES src/example_stages.cpp)
add_library(onestack_example_msgs INTERFACE)
target_include_directories(onestack_example_msgs INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
