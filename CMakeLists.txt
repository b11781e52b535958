cmake_minimum_required(VERSION 3.16)
project(dirfield VERSION 0.1.0 DESCRIPTION "Direction fields over point-sampled geometry" LANGUAGES CXX)
# The headers carry the version too (dirfield/version.h, for users without CMake): the two must agree.
file(STRINGS include/dirfield/version.h dirfield_header_version REGEX "^#define DIRFIELD_VERSION \"")
if(NOT dirfield_header_version MATCHES "\"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "include/dirfield/version.h (${dirfield_header_version}) disagrees with the project version ${PROJECT_VERSION}")
endif()

set(DIRFIELD_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(DIRFIELD_TOP_LEVEL ON)
endif()

option(DIRFIELD_WITH_TBB "Run dirfield's parallel loops with TBB (through CGAL::TBB_support)" ON)
option(DIRFIELD_BUILD_TESTS "Build the Catch2 test suite" ${DIRFIELD_TOP_LEVEL})
option(DIRFIELD_BUILD_EXAMPLES "Build the examples and the dirfield command-line program" ${DIRFIELD_TOP_LEVEL})
option(DIRFIELD_BUILD_BENCHMARKS "Build the benchmark programs" ${DIRFIELD_TOP_LEVEL})
option(DIRFIELD_BUILD_FUZZERS "Build the libFuzzer target (clang; the fuzz preset, scripts/fuzz.sh)" OFF)

if(DIRFIELD_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  endif()
endif()

# CTest first: find_package(CGAL) declares BUILD_TESTING OFF otherwise (doc/design.md, "CGAL facts relied on").
if(DIRFIELD_BUILD_TESTS)
  include(CTest)
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED)
include(CGAL_Eigen3_support)
find_package(Boost 1.74 REQUIRED)
find_package(PNG REQUIRED)  # for dirfield/IO/PNG.h (Boost.GIL's PNG support)
if(DIRFIELD_WITH_TBB)
  find_package(TBB QUIET)
  include(CGAL_TBB_support)
  if(NOT TARGET CGAL::TBB_support)
    message(WARNING "dirfield: TBB not found; parallel loops run sequentially")
  endif()
endif()

add_library(dirfield INTERFACE)
add_library(dirfield::dirfield ALIAS dirfield)
target_include_directories(dirfield INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(dirfield INTERFACE cxx_std_17)
target_link_libraries(dirfield INTERFACE CGAL::CGAL CGAL::Eigen3_support Boost::boost PNG::PNG)
set(DIRFIELD_USES_TBB OFF)
if(TARGET CGAL::TBB_support)
  target_link_libraries(dirfield INTERFACE CGAL::TBB_support)
  set(DIRFIELD_USES_TBB ON)
endif()

# Where tests, examples and benchmarks look for the real data (scripts/get-data.sh puts it there);
# $DIRFIELD_DATA_DIR overrides it at run time.
set(DIRFIELD_DATA_DIR "${PROJECT_SOURCE_DIR}/build/data" CACHE PATH "Folder with the test data")

if(DIRFIELD_TOP_LEVEL)
  # What the project's own programs (examples, tests, benchmarks) share: warnings, the data helper.
  add_library(dirfield_programs INTERFACE)
  target_compile_options(dirfield_programs INTERFACE -Wall -Wextra -Wpedantic)
  target_include_directories(dirfield_programs INTERFACE ${PROJECT_SOURCE_DIR}/examples/common)
  target_compile_definitions(dirfield_programs INTERFACE DIRFIELD_DEFAULT_DATA_DIR="${DIRFIELD_DATA_DIR}")
  target_link_libraries(dirfield_programs INTERFACE dirfield::dirfield)
endif()

include(GNUInstallDirs)
if(DIRFIELD_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DIRFIELD_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(test)
endif()
if(DIRFIELD_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
if(DIRFIELD_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()

# Installation: headers, the command-line program, and a package config for find_package(dirfield).
include(CMakePackageConfigHelpers)
install(DIRECTORY include/dirfield DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS dirfield EXPORT dirfieldTargets)
install(EXPORT dirfieldTargets NAMESPACE dirfield:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dirfield)
configure_package_config_file(cmake/dirfieldConfig.cmake.in ${PROJECT_BINARY_DIR}/dirfieldConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dirfield)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dirfieldConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/dirfieldConfig.cmake ${PROJECT_BINARY_DIR}/dirfieldConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dirfield)
