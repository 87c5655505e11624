# Views of a registration for the CLI's `register --view`: PNG renderings (libpng) and view.html (three.js).
# Apart from the library, which writes no images or pages.
find_package(PNG REQUIRED)
# The page's template, embedded as a string (re-read when it changes).
set(ROBICP_PAGE_TEMPLATE ${CMAKE_CURRENT_SOURCE_DIR}/page/view.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ROBICP_PAGE_TEMPLATE})
file(READ ${ROBICP_PAGE_TEMPLATE} ROBICP_PAGE_TEXT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/page_template.cpp
     "namespace robicp::view {\nextern const char* const kPageTemplate;\nconst char* const kPageTemplate = R\"ROBICPPAGE(${ROBICP_PAGE_TEXT})ROBICPPAGE\";\n}\n")

add_library(robicp_view src/image.cpp src/render.cpp src/scene.cpp src/page.cpp src/output.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/page_template.cpp)
target_include_directories(robicp_view PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(robicp_view PUBLIC robicp PRIVATE PNG::PNG)
target_compile_options(robicp_view PRIVATE -Wall -Wextra)
if(ROBICP_STATIC_CLI)  # the static robicp tool needs the archives of libpng and zlib
  robicp_prefer_archive(PNG::PNG libpng16.a ROBICP_STATIC_PNG)
  robicp_prefer_archive(ZLIB::ZLIB libz.a ROBICP_STATIC_ZLIB)
  if(NOT ROBICP_STATIC_ZLIB)
    set(ROBICP_STATIC_PNG OFF)
  endif()
  set(ROBICP_STATIC_PNG ${ROBICP_STATIC_PNG} PARENT_SCOPE)
endif()

# three.js for view.html, from its npm package into the build tree (never into the sources).
find_program(ROBICP_NPM npm)
if(ROBICP_NPM)
  set(ROBICP_VIEW_HTML_DEFAULT ON)
else()
  set(ROBICP_VIEW_HTML_DEFAULT OFF)
endif()
option(ROBICP_VIEW_HTML "Fetch three.js from the npm registry at build time for view.html" ${ROBICP_VIEW_HTML_DEFAULT})
set(ROBICP_THREE_VERSION 0.160.0 CACHE STRING "The three.js npm version inlined in view.html")
if(ROBICP_VIEW_HTML AND ROBICP_NPM)
  set(npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
  set(three_dir ${npm_dir}/node_modules/three)
  add_custom_command(OUTPUT ${three_dir}/build/three.module.min.js
    COMMAND ${CMAKE_COMMAND} -DNPM=${ROBICP_NPM} -DNPM_DIR=${npm_dir} -DVERSION=${ROBICP_THREE_VERSION}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fetch_three.cmake
    COMMENT "npm: three@${ROBICP_THREE_VERSION} for view.html" VERBATIM)
  add_custom_target(robicp_three DEPENDS ${three_dir}/build/three.module.min.js)
  add_dependencies(robicp_view robicp_three)
  target_compile_definitions(robicp_view PRIVATE ROBICP_THREE_DIR="${three_dir}")
endif()
