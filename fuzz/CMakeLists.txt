# libFuzzer targets (ROBICP_BUILD_FUZZ=ON): one per reader and one for the YAML config. The library must be
# compiled with -fsanitize=fuzzer-no-link,address,undefined in CMAKE_CXX_FLAGS; scripts/fuzz.sh does it all.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROBICP_BUILD_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link,address,undefined: the library is not instrumented")
endif()

foreach(target ply pcd vtk csv kitti_bin xyz config)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE robicp)
  target_compile_options(fuzz_${target} PRIVATE -Wall -Wextra)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Valid seeds written by robicp's own writers (run by scripts/fuzz.sh).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE robicp)
target_compile_options(fuzz_make_seeds PRIVATE -Wall -Wextra)
