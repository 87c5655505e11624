# Sources of scans with ground truth: ETH, KITTI, scan lists, pairs derived from one scan, pose files, overlap,
# the lidar simulator; and the paper's start perturbations and error metrics. Used by the study and mapping.
file(GLOB_RECURSE ROBICP_DATASETS_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(robicp_datasets ${ROBICP_DATASETS_SOURCES})
target_include_directories(robicp_datasets PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${PROJECT_SOURCE_DIR}/src)  # io's text scanner (src/io/text_scanner.hpp)
target_link_libraries(robicp_datasets PUBLIC robicp)
target_compile_options(robicp_datasets PRIVATE -Wall -Wextra)

# The simulator's picture generator for docs/environments.md (docs/img/env_*.png, needs gnuplot).
add_executable(render_environments tools/render_environments.cpp)
target_link_libraries(render_environments PRIVATE robicp_datasets)
set_target_properties(render_environments PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_options(render_environments PRIVATE -Wall -Wextra)
