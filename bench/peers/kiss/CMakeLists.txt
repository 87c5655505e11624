# kiss_map: KISS-ICP's odometry pipeline on robicp's mapping sequences, beside `robicp map`
# (bench/peers/map_vs_kiss.sh, docs/peers.md). Built only when ROBICP_KISS_ICP_DIR names a KISS-ICP source
# tree; its C++ core and pipeline sources are compiled into the tool from there. Needs Sophus's source tree
# (ROBICP_SOPHUS_DIR, header-only) and Debian 12's libeigen3-dev, libtbb-dev, robin-map-dev.
set(KISS_CPP "${ROBICP_KISS_ICP_DIR}/cpp")
if(NOT EXISTS "${KISS_CPP}/kiss_icp/pipeline/KissICP.cpp")
  message(FATAL_ERROR "ROBICP_KISS_ICP_DIR=${ROBICP_KISS_ICP_DIR} has no cpp/kiss_icp/pipeline/KissICP.cpp")
endif()
if(NOT EXISTS "${ROBICP_SOPHUS_DIR}/sophus/se3.hpp")
  message(FATAL_ERROR "ROBICP_SOPHUS_DIR=${ROBICP_SOPHUS_DIR} has no sophus/se3.hpp (set it to a Sophus source tree)")
endif()
find_package(TBB REQUIRED)
find_package(tsl-robin-map REQUIRED)

file(GLOB KISS_CORE_SOURCES "${KISS_CPP}/kiss_icp/core/*.cpp")
add_executable(kiss_map kiss_map.cpp kiss_odometry.cpp ${KISS_CORE_SOURCES} "${KISS_CPP}/kiss_icp/pipeline/KissICP.cpp")
target_include_directories(kiss_map SYSTEM PRIVATE "${KISS_CPP}" "${ROBICP_SOPHUS_DIR}")
target_link_libraries(kiss_map PRIVATE robicp_mapping robicp_datasets TBB::tbb tsl::robin_map)
set_target_properties(kiss_map PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench/peers")
set_source_files_properties(kiss_map.cpp kiss_odometry.cpp PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra")
