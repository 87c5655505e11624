# The paper's experiment as a product: plan, grid, runner, results database, cluster shards, report.
find_package(SQLite3 REQUIRED)
file(GLOB_RECURSE ROBICP_STUDY_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(robicp_study ${ROBICP_STUDY_SOURCES})
target_include_directories(robicp_study PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(robicp_study PUBLIC robicp robicp_datasets robicp_support PRIVATE SQLite::SQLite3 yaml-cpp)
target_compile_options(robicp_study PRIVATE -Wall -Wextra)
