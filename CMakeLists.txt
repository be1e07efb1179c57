cmake_minimum_required(VERSION 3.25)
project(cyclo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CYCLO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CYCLO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CYCLO_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(CYCLO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(optimiser)
add_subdirectory(camgen)
add_subdirectory(api)
add_subdirectory(service)

if(CYCLO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
