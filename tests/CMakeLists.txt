# One test executable per layer; each folder registers its own.
function(stride_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE STRIDE_CONFIG_DIR="${STRIDE_CONFIG_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir config protocol msg model control servo sensing sim render log bus hw runtime evaluate app firmware simavr
            examples policy python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Formatting is part of the suite (DESIGN: clang-format, Google base, checked in CI).
find_program(STRIDE_CLANG_FORMAT clang-format)
if(STRIDE_CLANG_FORMAT)
  file(GLOB_RECURSE STRIDE_FORMATTED_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/src/*.cpp ${CMAKE_SOURCE_DIR}/src/*.hpp ${CMAKE_SOURCE_DIR}/src/*.h
       ${CMAKE_SOURCE_DIR}/tests/*.cpp ${CMAKE_SOURCE_DIR}/tests/*.hpp
       ${CMAKE_SOURCE_DIR}/examples/*.cpp ${CMAKE_SOURCE_DIR}/examples/*.hpp)
  add_test(NAME clang_format_check
           COMMAND ${STRIDE_CLANG_FORMAT} --dry-run --Werror ${STRIDE_FORMATTED_SOURCES})
endif()

# The layering rule (docs/architecture.md): includes per layer, and no library below the
# back-ends linking MuJoCo, GL or Fast-DDS (read from a throwaway configure's target graph).
add_test(NAME layering_check
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layers.py ${CMAKE_SOURCE_DIR}
                 --links)
set_tests_properties(layering_check PROPERTIES TIMEOUT 120)
# ... and the checker sees a violation when there is one.
add_test(NAME layering_check_catches_a_violation
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layers.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/support/layers_violation)
set_tests_properties(layering_check_catches_a_violation PROPERTIES
                     PASS_REGULAR_EXPRESSION "runtime may not depend on sim")
