# Helpers of the programs built on the library (study, mapping): a progress bar and a gnuplot runner.
# Their own library, as the scan sources in robicp_datasets need neither.
add_library(robicp_support src/progress.cpp src/gnuplot.cpp)
target_include_directories(robicp_support PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(robicp_support PUBLIC robicp)
target_compile_options(robicp_support PRIVATE -Wall -Wextra)
