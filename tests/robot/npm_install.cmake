# Installs roslib for the conformance test when it is not there yet
# (`npm ci`: exactly the versions in package-lock.json).
if(NOT EXISTS "${JS_DIR}/node_modules/roslib/package.json")
  execute_process(COMMAND ${NPM} ci --no-audit --no-fund WORKING_DIRECTORY ${JS_DIR} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "npm ci in ${JS_DIR} failed (${rc}): the roslib conformance test needs the npm package roslib")
  endif()
endif()
