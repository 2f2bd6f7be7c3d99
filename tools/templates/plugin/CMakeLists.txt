# A partner plugin, built out of tree against an installed onestack:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<onestack prefix> && cmake --build build
#   onestack plugins --plugin-path build
cmake_minimum_required(VERSION 3.25)
project(my_onestack_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(onestack 0.1 REQUIRED)
onestack_add_plugin(my_planner SOURCES src/my_planner.cpp)
