# Installs a folder's npm packages into the build tree (cmake -P script, run at build time):
# `npm ci` from the committed package-lock.json into NPM_DIR when the lock changed or CHECK (a file
# under NPM_DIR/node_modules that must exist afterwards) is missing, then touches STAMP. Test
# tooling uses it so that ctest itself never reaches the network.
# Inputs: NPM (program), SRC_DIR (holds package.json, package-lock.json), NPM_DIR, CHECK, STAMP, WHAT.
file(MAKE_DIRECTORY ${NPM_DIR})
if(NOT EXISTS ${NPM_DIR}/node_modules/${CHECK} OR ${SRC_DIR}/package-lock.json IS_NEWER_THAN ${NPM_DIR}/package-lock.json)
  file(COPY ${SRC_DIR}/package.json ${SRC_DIR}/package-lock.json DESTINATION ${NPM_DIR})
  execute_process(COMMAND ${NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error
                  WORKING_DIRECTORY ${NPM_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${NPM_DIR}/node_modules/${CHECK})
    message(FATAL_ERROR "${WHAT}: 'npm ci' in ${NPM_DIR} failed (exit ${rc}), so ${CHECK} is missing.\n${out}${err}\n"
                        "Check that npm can reach its registry (npm ping), or run tools/setup.sh.")
  endif()
endif()
file(TOUCH ${STAMP})  # npm keeps the packages' (old) file times; the stamp tells Ninja we are done
