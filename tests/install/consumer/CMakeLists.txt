# A project outside the usvbench tree, built against an installed prefix only
# (tests/install/consumer_test.sh): find_package(usvbench) and usvbench::usvbench.
cmake_minimum_required(VERSION 3.20)
project(usvbench_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The version the test asks for; a 1.x request must be refused by the 0.x
# package (SameMajorVersion).
set(USV_REQUIRE_VERSION 0.1 CACHE STRING "usvbench version to require")
find_package(usvbench ${USV_REQUIRE_VERSION} CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE usvbench::usvbench)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic)
# The package's data folder, as its config file gives it.
target_compile_definitions(consumer PRIVATE CONSUMER_DATA_DIR="${usvbench_DATA_DIR}")
