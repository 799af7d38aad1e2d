# stride_web: the run page (`stride page`) and the static file server (`stride serve`).
add_library(stride_web STATIC run_page.cpp http_server.cpp)
target_link_libraries(stride_web PUBLIC stride_runtime stride_sim nlohmann_json::nlohmann_json)
include(${CMAKE_SOURCE_DIR}/tools/web/runpage/runpage.cmake)
target_compile_definitions(stride_web PRIVATE STRIDE_RUNPAGE_TEMPLATE="${STRIDE_RUNPAGE_TEMPLATE}")
if(STRIDE_HAVE_RUNPAGE)
  add_dependencies(stride_web stride_runpage)
endif()
