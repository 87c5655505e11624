find_package(benchmark REQUIRED)
foreach(b bench_register bench_stages)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE robicp robicp_datasets benchmark::benchmark)
  target_compile_definitions(${b} PRIVATE ROBICP_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
endforeach()

# Side by side with Open3D and PCL (bench/peers; needs libopen3d-dev and libpcl-dev). Off by default.
option(ROBICP_BUILD_PEERS "Build bench/peers: robicp vs Open3D vs PCL" OFF)
if(ROBICP_BUILD_PEERS)
  add_subdirectory(peers)
endif()

# KISS-ICP's odometry beside `robicp map` (bench/peers/kiss), apart from the Open3D/PCL peers: built only when
# ROBICP_KISS_ICP_DIR names a KISS-ICP source tree (and ROBICP_SOPHUS_DIR a Sophus one). Off by default.
set(ROBICP_KISS_ICP_DIR "" CACHE PATH "KISS-ICP source tree: builds bench/peers/kiss_map")
set(ROBICP_SOPHUS_DIR "" CACHE PATH "Sophus source tree (header-only), for kiss_map")
if(ROBICP_KISS_ICP_DIR)
  add_subdirectory(peers/kiss)
endif()

# Module by module against libpointmatcher (bench/libpointmatcher/bench_modules.cpp), built only when
# ROBICP_LIBPOINTMATCHER_DIR names a directory with libpointmatcherConfig.cmake (its build or install tree).
set(ROBICP_LIBPOINTMATCHER_DIR "" CACHE PATH "Directory with libpointmatcherConfig.cmake: builds bench_modules")
if(ROBICP_LIBPOINTMATCHER_DIR)
  # A build tree of libpointmatcher remembers where its libnabo is.
  if(NOT libnabo_DIR AND EXISTS "${ROBICP_LIBPOINTMATCHER_DIR}/CMakeCache.txt")
    load_cache("${ROBICP_LIBPOINTMATCHER_DIR}" READ_WITH_PREFIX LPM_ libnabo_DIR)
    set(libnabo_DIR "${LPM_libnabo_DIR}" CACHE PATH "libnabo's CMake config directory")
  endif()
  add_subdirectory(libpointmatcher)
endif()
