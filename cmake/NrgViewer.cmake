# The HTML viewer (viewer/): three.js and esbuild come from the npm registry, pinned by
# viewer/package-lock.json and installed with `npm ci` into the build tree. viewer/build.mjs
# bundles the page and writes it as a C++ source (viewer_page.cpp) that nrg compiles in, so
# `nrg view` needs no files at run time. With NRG_BUILD_VIEWER=OFF nrg has no viewer page.
set(NRG_VIEWER_SOURCE_DIR ${PROJECT_SOURCE_DIR}/viewer)
set(NRG_VIEWER_WORK_DIR ${PROJECT_BINARY_DIR}/viewer)

if(NOT NRG_BUILD_VIEWER)
  set(NRG_VIEWER_PAGE_SOURCE ${PROJECT_SOURCE_DIR}/src/nrg/view/viewer_page_unavailable.cpp)
  return()
endif()

find_program(NRG_NODE node)
find_program(NRG_NPM npm)
if(NOT NRG_NODE OR NOT NRG_NPM)
  message(FATAL_ERROR "nrg: the viewer needs Node.js and npm (Debian packages 'nodejs' and 'npm'; or run "
                      "sudo scripts/install-deps.sh), or configure with -DNRG_BUILD_VIEWER=OFF")
endif()
# esbuild and playwright-core (pinned in package-lock.json) need Node.js 18 (Debian 12's) or newer.
execute_process(COMMAND ${NRG_NODE} -p "process.versions.node.split('.')[0]" OUTPUT_VARIABLE NRG_NODE_MAJOR
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NRG_NODE_MAJOR LESS 18)
  message(FATAL_ERROR "nrg: the viewer needs Node.js 18 or newer; ${NRG_NODE} is version ${NRG_NODE_MAJOR}")
endif()

file(GLOB_RECURSE NRG_VIEWER_JS CONFIGURE_DEPENDS ${NRG_VIEWER_SOURCE_DIR}/src/* ${NRG_VIEWER_SOURCE_DIR}/test/*)
file(MAKE_DIRECTORY ${NRG_VIEWER_WORK_DIR})
set(NRG_VIEWER_MODULES_STAMP ${NRG_VIEWER_WORK_DIR}/node_modules/.package-lock.json)
add_custom_command(
  OUTPUT ${NRG_VIEWER_MODULES_STAMP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${NRG_VIEWER_WORK_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy ${NRG_VIEWER_SOURCE_DIR}/package.json ${NRG_VIEWER_SOURCE_DIR}/package-lock.json
          ${NRG_VIEWER_WORK_DIR}
  COMMAND ${NRG_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${NRG_VIEWER_WORK_DIR}
  DEPENDS ${NRG_VIEWER_SOURCE_DIR}/package.json ${NRG_VIEWER_SOURCE_DIR}/package-lock.json
  COMMENT "viewer: npm ci (three.js, esbuild, playwright-core) from viewer/package-lock.json"
  VERBATIM)

set(NRG_VIEWER_PAGE_SOURCE ${PROJECT_BINARY_DIR}/generated/viewer_page.cpp)
add_custom_command(
  OUTPUT ${NRG_VIEWER_PAGE_SOURCE} ${NRG_VIEWER_WORK_DIR}/viewer-template.html
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${NRG_VIEWER_WORK_DIR}/src ${NRG_VIEWER_WORK_DIR}/test
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${NRG_VIEWER_SOURCE_DIR}/src ${NRG_VIEWER_WORK_DIR}/src
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${NRG_VIEWER_SOURCE_DIR}/test ${NRG_VIEWER_WORK_DIR}/test
  COMMAND ${CMAKE_COMMAND} -E copy ${NRG_VIEWER_SOURCE_DIR}/build.mjs ${NRG_VIEWER_SOURCE_DIR}/template.html
          ${NRG_VIEWER_WORK_DIR}
  COMMAND ${NRG_NODE} ${NRG_VIEWER_WORK_DIR}/build.mjs --cpp ${NRG_VIEWER_PAGE_SOURCE}
          --html ${NRG_VIEWER_WORK_DIR}/viewer-template.html
  DEPENDS ${NRG_VIEWER_MODULES_STAMP} ${NRG_VIEWER_JS} ${NRG_VIEWER_SOURCE_DIR}/build.mjs
          ${NRG_VIEWER_SOURCE_DIR}/template.html
  COMMENT "viewer: bundling the page (esbuild) into viewer_page.cpp"
  VERBATIM)
# The rule lives in this directory; the target lets the nrg library (in src/) depend on it.
add_custom_target(nrg_viewer_page DEPENDS ${NRG_VIEWER_PAGE_SOURCE})
