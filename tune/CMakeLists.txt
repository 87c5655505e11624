# `robicp tune`: the study's analysis on a user's own scans, ending in configs to use.
file(GLOB_RECURSE ROBICP_TUNE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(robicp_tune ${ROBICP_TUNE_SOURCES})
target_include_directories(robicp_tune PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(robicp_tune PUBLIC robicp_study)
target_compile_options(robicp_tune PRIVATE -Wall -Wextra)
