cmake_minimum_required(VERSION 3.16)
project(robicp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROBICP_BUILD_TESTS "Build the unit tests" ON)
option(ROBICP_BUILD_BENCH "Build the benchmarks" ON)
option(ROBICP_BUILD_APPS "Build the robicp command line tool" ON)
# The Python package (python/): needs pybind11-dev and python3-dev; ON when pybind11 is found.
set(PYBIND11_FINDPYTHON ON)  # CMake's FindPython: honours -DPython_EXECUTABLE
find_package(pybind11 CONFIG QUIET)
option(ROBICP_BUILD_PYTHON "Build the Python package robicp (pybind11)" ${pybind11_FOUND})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
# One registration on several cores: src/util/parallel.cpp's pool of threads.
find_package(Threads REQUIRED)

# The robicp tool links statically where the archives of its libraries exist: a dynamic one spends more time
# in the loader (resolving libstdc++, yaml-cpp and SQLite symbols) than a registration of two small scans takes.
option(ROBICP_STATIC_CLI "Link the robicp tool statically (with libyaml-cpp.a and libsqlite3.a)" ON)
# Points an imported library target at its static archive, when the archive exists; ok_var: whether it did.
function(robicp_prefer_archive target archive ok_var)
  find_library(ROBICP_ARCHIVE_${archive} NAMES ${archive})
  if(NOT ROBICP_ARCHIVE_${archive} OR NOT TARGET ${target})
    set(${ok_var} OFF PARENT_SCOPE)
    return()
  endif()
  get_target_property(configs ${target} IMPORTED_CONFIGURATIONS)
  set_target_properties(${target} PROPERTIES IMPORTED_LOCATION ${ROBICP_ARCHIVE_${archive}})
  foreach(config ${configs})
    set_target_properties(${target} PROPERTIES IMPORTED_LOCATION_${config} ${ROBICP_ARCHIVE_${archive}}
                                               IMPORTED_SONAME_${config} "")
  endforeach()
  set(${ok_var} ON PARENT_SCOPE)
endfunction()
if(ROBICP_STATIC_CLI)
  robicp_prefer_archive(yaml-cpp libyaml-cpp.a ROBICP_STATIC_YAML)
endif()

include(GNUInstallDirs)

# One object library per pipeline stage, so a stage and its tests build alone; `robicp` joins them.
set(ROBICP_PARTS core io filters matching outliers minimizers checkers pipeline)
set(ROBICP_OBJECTS)
foreach(part ${ROBICP_PARTS})
  if(part STREQUAL "core")
    file(GLOB part_sources CONFIGURE_DEPENDS src/*.cpp src/util/*.cpp)
  else()
    file(GLOB part_sources CONFIGURE_DEPENDS src/${part}/*.cpp)
  endif()
  if(NOT part_sources)
    continue()
  endif()
  add_library(robicp_${part} OBJECT ${part_sources})
  target_include_directories(robicp_${part} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # private headers across stages
  target_link_libraries(robicp_${part} PUBLIC Eigen3::Eigen PRIVATE nanoflann::nanoflann yaml-cpp)
  target_compile_options(robicp_${part} PRIVATE -Wall -Wextra)
  list(APPEND ROBICP_OBJECTS $<TARGET_OBJECTS:robicp_${part}>)
endforeach()
# The kd-tree's searches have an AVX2 copy, chosen at run time (src/matching/search_avx2.cpp), on x86-64 only.
# ROBICP_PORTABLE_SEARCH builds only the plain C++ copy (simd_lanes_portable.hpp, what non-x86 CPUs run).
option(ROBICP_PORTABLE_SEARCH "kd-tree searches in plain C++ only, no SSE2 / AVX2" OFF)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx2 ROBICP_HAVE_MAVX2)
check_cxx_compiler_flag(-ffp-contract=off ROBICP_HAVE_FP_CONTRACT_OFF)
if(ROBICP_HAVE_FP_CONTRACT_OFF)  # no fused multiply-add in the lane loops: the same bits as the SSE copy
  target_compile_options(robicp_matching PRIVATE -ffp-contract=off)
endif()
if(ROBICP_PORTABLE_SEARCH)
  target_compile_definitions(robicp_matching PRIVATE ROBICP_PORTABLE_SEARCH)
elseif(ROBICP_HAVE_MAVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(src/matching/search_avx2.cpp PROPERTIES COMPILE_OPTIONS -mavx2)
  target_compile_definitions(robicp_matching PRIVATE ROBICP_KDTREE_AVX2)
endif()
add_library(robicp ${ROBICP_OBJECTS})
add_library(robicp::robicp ALIAS robicp)
target_include_directories(robicp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(robicp PUBLIC Eigen3::Eigen PRIVATE yaml-cpp Threads::Threads)

# Apart from the library: helpers (progress bar, gnuplot runner), scan sources and the simulator, the study,
# mapping, the views (PNG, HTML) of a registration, the CLI. Mapping reads datasets, never the study.
add_subdirectory(support)
add_subdirectory(datasets)
add_subdirectory(study)
add_subdirectory(tune)
add_subdirectory(mapping)
add_subdirectory(view)
if(ROBICP_BUILD_APPS)
  add_subdirectory(apps/robicp)
endif()

if(ROBICP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROBICP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(ROBICP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
option(ROBICP_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
if(ROBICP_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# CMake package: find_package(robicp) gives robicp::robicp
include(CMakePackageConfigHelpers)
install(TARGETS robicp EXPORT robicpTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# include/ holds the public headers only; private ones sit next to their .cpp in src/.
install(DIRECTORY include/robicp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT robicpTargets NAMESPACE robicp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/robicp)
configure_package_config_file(cmake/robicpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/robicpConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/robicp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/robicpConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/robicpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/robicpConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/robicp)
