# The web viewer's script (src/viewer/): three.js and the viewer bundled by esbuild into one file,
# which src/io/web_viewer_assets.cpp compiles into the program. npm installs the pinned packages of
# src/viewer/package-lock.json into BUILD/viewer-npm once (also playwright-core and pngjs, which the
# viewer's headless test uses). Sets PENUMBRA_VIEWER_SCRIPT_FILE and PENUMBRA_VIEWER_NODE_MODULES.
find_program(PENUMBRA_NODE node)
find_program(PENUMBRA_NPM npm)
if(NOT PENUMBRA_NODE OR NOT PENUMBRA_NPM)
  message(FATAL_ERROR "node and npm are needed for the web viewer (penumbra view): run scripts/setup, "
                      "or configure with -DPENUMBRA_WEB_VIEWER=OFF")
endif()
set(viewer_source ${PROJECT_SOURCE_DIR}/src/viewer)
set(viewer_npm ${CMAKE_BINARY_DIR}/viewer-npm)
set(PENUMBRA_VIEWER_NODE_MODULES ${viewer_npm}/node_modules)
set(viewer_stamp ${viewer_npm}/installed.stamp)
add_custom_command(OUTPUT ${viewer_stamp}
  COMMAND ${CMAKE_COMMAND} -E copy ${viewer_source}/package.json ${viewer_source}/package-lock.json ${viewer_npm}/
  COMMAND ${PENUMBRA_NPM} ci --prefix ${viewer_npm} --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${viewer_stamp}
  DEPENDS ${viewer_source}/package.json ${viewer_source}/package-lock.json
  COMMENT "npm: installing three.js, esbuild, playwright-core and pngjs into ${viewer_npm}")
set(PENUMBRA_VIEWER_SCRIPT_FILE ${CMAKE_BINARY_DIR}/viewer/penumbra-viewer.js)
add_custom_command(OUTPUT ${PENUMBRA_VIEWER_SCRIPT_FILE}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${PENUMBRA_VIEWER_NODE_MODULES}
          ${PENUMBRA_VIEWER_NODE_MODULES}/.bin/esbuild ${viewer_source}/main.js --bundle --format=iife --minify
          --target=es2020 --legal-comments=eof --log-level=warning --outfile=${PENUMBRA_VIEWER_SCRIPT_FILE}
  DEPENDS ${viewer_stamp} ${viewer_source}/main.js
  COMMENT "esbuild: bundling the web viewer")
add_custom_target(penumbra_viewer_bundle DEPENDS ${PENUMBRA_VIEWER_SCRIPT_FILE})
