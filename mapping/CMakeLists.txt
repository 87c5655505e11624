# Scan-to-map ICP mapping with a moving-window map (the paper's indoor-outdoor test) and its run driver.
# Reads its sequences from robicp_datasets; does not depend on the study.
file(GLOB ROBICP_MAPPING_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(robicp_mapping ${ROBICP_MAPPING_SOURCES})
target_include_directories(robicp_mapping PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(robicp_mapping PUBLIC robicp robicp_datasets PRIVATE robicp_support)
target_compile_options(robicp_mapping PRIVATE -Wall -Wextra)
