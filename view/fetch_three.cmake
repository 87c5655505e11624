# Fetches three.js from the npm registry into NPM_DIR. A failure (offline) is a warning, not a build error:
# `register --view` then writes the PNG and says why view.html is missing.
execute_process(COMMAND ${NPM} install --no-audit --no-fund --no-save --prefix ${NPM_DIR} three@${VERSION}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(WARNING "three@${VERSION} not fetched, so register --view writes no view.html: ${err}")
endif()
