# The Python package robicp: the extension robicp._robicp over the same library as the CLI, and the package's
# pure Python files, assembled in <build>/python/robicp so that PYTHONPATH=<build>/python imports it.
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)  # after PYBIND11_FINDPYTHON (top level)

file(GLOB binding_sources CONFIGURE_DEPENDS src/*.cpp)
pybind11_add_module(robicp_python ${binding_sources})
# The library's objects with the shared yaml-cpp: the archive the static CLI links is not position independent.
find_library(ROBICP_YAML_SHARED NAMES libyaml-cpp.so yaml-cpp REQUIRED)
target_sources(robicp_python PRIVATE ${ROBICP_OBJECTS} ${PROJECT_SOURCE_DIR}/datasets/src/perturbation.cpp)
target_include_directories(robicp_python PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/datasets/include)
target_compile_definitions(robicp_python PRIVATE ROBICP_VERSION="${PROJECT_VERSION}")
target_link_libraries(robicp_python PRIVATE Eigen3::Eigen ${ROBICP_YAML_SHARED} Threads::Threads)
target_compile_options(robicp_python PRIVATE -Wall -Wextra)
set(package_dir ${CMAKE_BINARY_DIR}/python/robicp)
set_target_properties(robicp_python PROPERTIES OUTPUT_NAME _robicp LIBRARY_OUTPUT_DIRECTORY ${package_dir})

file(GLOB package_files CONFIGURE_DEPENDS robicp/*.py robicp/*.pyi robicp/py.typed)
set(copied)
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${package_dir}/${name}
                     DEPENDS ${f} COMMENT "python/robicp/${name}")
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(robicp_python_files ALL DEPENDS ${copied})
add_dependencies(robicp_python robicp_python_files)

# Where `cmake --install build --component python` puts the package: the interpreter's own site directory for
# local installs (Debian: /usr/local/lib/python3.X/dist-packages), unless given.
if(NOT ROBICP_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE ROBICP_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS robicp_python LIBRARY DESTINATION ${ROBICP_PYTHON_INSTALL_DIR}/robicp COMPONENT python)
install(FILES ${package_files} DESTINATION ${ROBICP_PYTHON_INSTALL_DIR}/robicp COMPONENT python)

if(ROBICP_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ROBICP_CLI=$<TARGET_FILE:robicp_cli>;ROBICP_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
    TIMEOUT 600 RUN_SERIAL TRUE)  # serial: a test times two threads against one
endif()
