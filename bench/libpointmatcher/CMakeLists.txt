# bench_modules: robicp vs libpointmatcher module by module (ROBICP_LIBPOINTMATCHER_DIR). Off by default.
find_package(libpointmatcher REQUIRED CONFIG PATHS "${ROBICP_LIBPOINTMATCHER_DIR}" NO_DEFAULT_PATH)
add_executable(bench_modules bench_modules.cpp)
target_link_libraries(bench_modules PRIVATE robicp pointmatcher)
# TrackedKnn, the ICP loop's search, is a private header of src/.
target_include_directories(bench_modules PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_modules PRIVATE ROBICP_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_compile_options(bench_modules PRIVATE -Wall -Wextra)
