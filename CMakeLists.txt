cmake_minimum_required(VERSION 3.25)
project(stride VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into the Python module (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(STRIDE_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(STRIDE_BUILD_TESTS "Build the unit and integration tests" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(STRIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(mujoco REQUIRED)

# Source root on the include path: includes read "core/types.hpp", "model/robot_model.hpp", ...
set(STRIDE_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(STRIDE_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/config)

add_subdirectory(src)
add_subdirectory(examples)  # the tutorial's example controller (docs/tutorials/)
add_subdirectory(tools/simavr_host)
add_subdirectory(python)  # the Python module `stride` (docs/python.md)

if(STRIDE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

find_package(benchmark QUIET)
