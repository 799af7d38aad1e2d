# The run page template: tools/web/runpage/ bundled by esbuild (node + tools/web/node_modules,
# installed by scripts/install-deps.sh) into one HTML file whose path is baked into `stride`.
find_program(STRIDE_NODE node)
set(STRIDE_RUNPAGE_DIR ${CMAKE_SOURCE_DIR}/tools/web/runpage)
set(STRIDE_RUNPAGE_TEMPLATE ${CMAKE_BINARY_DIR}/runpage/runpage_template.html)
if(STRIDE_NODE AND EXISTS ${CMAKE_SOURCE_DIR}/tools/web/node_modules/esbuild/package.json)
  add_custom_command(
    OUTPUT ${STRIDE_RUNPAGE_TEMPLATE}
    COMMAND ${STRIDE_NODE} ${STRIDE_RUNPAGE_DIR}/build.mjs ${STRIDE_RUNPAGE_TEMPLATE}
    DEPENDS ${STRIDE_RUNPAGE_DIR}/build.mjs ${STRIDE_RUNPAGE_DIR}/main.js
            ${STRIDE_RUNPAGE_DIR}/style.css ${STRIDE_RUNPAGE_DIR}/template.html
            ${CMAKE_SOURCE_DIR}/tools/web/package-lock.json
    WORKING_DIRECTORY ${STRIDE_RUNPAGE_DIR}
    COMMENT "Bundling the run page (esbuild)")
  add_custom_target(stride_runpage ALL DEPENDS ${STRIDE_RUNPAGE_TEMPLATE})
  set(STRIDE_HAVE_RUNPAGE ON)
else()
  message(WARNING "node or tools/web/node_modules missing: `stride page` will say so; run "
                  "./scripts/install-deps.sh and reconfigure")
  set(STRIDE_HAVE_RUNPAGE OFF)
endif()
