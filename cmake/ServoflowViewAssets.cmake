# Assembles servoflow view's page in the build tree (cmake -P script, run by tools/CMakeLists.txt):
# npm installs uPlot (pinned by tools/view/package-lock.json) into NPM_DIR, then the page
# (tools/view/index.html, view.js) and uPlot's JS/CSS are copied into OUT_DIR, which the server
# serves. The browser fetches nothing from the network at run time.
# Inputs: NPM (program), SRC_DIR (tools/view), NPM_DIR, OUT_DIR, STAMP.
file(MAKE_DIRECTORY ${NPM_DIR} ${OUT_DIR})
set(uplot ${NPM_DIR}/node_modules/uplot/dist)
if(NOT EXISTS ${uplot}/uPlot.iife.min.js OR ${SRC_DIR}/package-lock.json IS_NEWER_THAN ${NPM_DIR}/package-lock.json)
  file(COPY ${SRC_DIR}/package.json ${SRC_DIR}/package-lock.json DESTINATION ${NPM_DIR})
  execute_process(COMMAND ${NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error
                  WORKING_DIRECTORY ${NPM_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${uplot}/uPlot.iife.min.js)
    message(FATAL_ERROR "servoflow view: 'npm ci' in ${NPM_DIR} failed (exit ${rc}), so uPlot (the page's plot "
                        "library, tools/view/package.json) is missing.\n${out}${err}\n"
                        "Check that npm can reach its registry (npm ping), or run tools/setup.sh.")
  endif()
endif()
foreach(f ${SRC_DIR}/index.html ${SRC_DIR}/view.js ${uplot}/uPlot.iife.min.js ${uplot}/uPlot.min.css
          ${NPM_DIR}/node_modules/uplot/LICENSE)
  get_filename_component(name ${f} NAME)
  if(name STREQUAL "LICENSE")
    set(name uPlot.LICENSE)
  endif()
  configure_file(${f} ${OUT_DIR}/${name} COPYONLY)
endforeach()
file(TOUCH ${STAMP})  # npm keeps the package's (old) file times; the stamp tells Ninja we are done
