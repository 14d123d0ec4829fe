# An out-of-tree controller for usvbench, built against an installed usvbench
# (cmake -DCMAKE_PREFIX_PATH=PREFIX): the same controller as a plug-in for
# `usvbench --plugin` and as a program of its own. See README.md.
cmake_minimum_required(VERSION 3.20)
project(los_pid_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(usvbench CONFIG REQUIRED)

# The plug-in: the headers only (usvbench::plugin). It must not link
# libusvbench.a: its calls resolve to the usvbench executable that loads it.
add_library(los_pid_plugin MODULE plugin.cpp los_pid.cpp)
target_link_libraries(los_pid_plugin PRIVATE usvbench::plugin)
target_compile_options(los_pid_plugin PRIVATE -Wall -Wextra -Wpedantic)

# The program of its own: the library and the command line.
add_executable(los_usvbench main.cpp los_pid.cpp)
target_link_libraries(los_usvbench PRIVATE usvbench::cli usvbench::usvbench)
target_compile_options(los_usvbench PRIVATE -Wall -Wextra -Wpedantic)
