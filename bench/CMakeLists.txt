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
