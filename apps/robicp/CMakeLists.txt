# The command line tool: each sub-command parses its options and calls the library that does the work.
find_package(CLI11 REQUIRED)
file(GLOB ROBICP_APP_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(robicp_cli ${ROBICP_APP_SOURCES})
set_target_properties(robicp_cli PROPERTIES OUTPUT_NAME robicp RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(robicp_cli PRIVATE robicp robicp_study robicp_mapping CLI11::CLI11)
install(TARGETS robicp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
