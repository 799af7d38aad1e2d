# DDS tests. Every one runs through isolated.sh: its own network namespace (only lo) and a private
# /dev/shm, so nothing leaves the machine and parallel tests cannot see each other.
set(STRIDE_BUS_ISOLATED ${CMAKE_CURRENT_SOURCE_DIR}/isolated.sh)

# --- bus_test (d): config, wrappers on each transport, QoS matching, BusBackend ---
# The emulator property (read when gtest_discover_tests is called) prefixes every test command.
set(CMAKE_CROSSCOMPILING_EMULATOR ${STRIDE_BUS_ISOLATED})
stride_add_test(bus_test SOURCES bus_test.cpp LIBS stride_bus stride_runtime)
unset(CMAKE_CROSSCOMPILING_EMULATOR)

# --- (a) an independent subscriber from the public sensor_msgs/msg/JointState IDL ---
# fastddsgen -typeros2 generates its types at build time; the program links Fast-DDS only.
find_program(STRIDE_FASTDDSGEN fastddsgen REQUIRED)
set(STRIDE_JS_GEN ${CMAKE_CURRENT_BINARY_DIR}/jointstate_gen)
add_custom_command(
  OUTPUT ${STRIDE_JS_GEN}/JointState.cxx ${STRIDE_JS_GEN}/JointStatePubSubTypes.cxx
  COMMAND ${CMAKE_COMMAND} -E make_directory ${STRIDE_JS_GEN}
  COMMAND ${STRIDE_FASTDDSGEN} -typeros2 -replace -d ${STRIDE_JS_GEN}
          ${CMAKE_CURRENT_SOURCE_DIR}/idl/JointState.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/JointState.idl
  COMMENT "fastddsgen -typeros2 idl/JointState.idl")
add_executable(jointstate_listener jointstate_listener.cpp ${STRIDE_JS_GEN}/JointState.cxx
                                   ${STRIDE_JS_GEN}/JointStatePubSubTypes.cxx)
target_include_directories(jointstate_listener PRIVATE ${STRIDE_JS_GEN})
target_link_libraries(jointstate_listener PRIVATE fastrtps fastcdr)
# Generated code is not ours to warn about.
set_source_files_properties(${STRIDE_JS_GEN}/JointState.cxx
                            ${STRIDE_JS_GEN}/JointStatePubSubTypes.cxx
                            PROPERTIES COMPILE_OPTIONS "-w")
add_test(NAME bus_ros2_jointstate_interop
         COMMAND ${STRIDE_BUS_ISOLATED} sh ${CMAKE_CURRENT_SOURCE_DIR}/ros2_jointstate_interop_test.sh
                 $<TARGET_FILE:stride> $<TARGET_FILE:jointstate_listener>)
set_tests_properties(bus_ros2_jointstate_interop PROPERTIES TIMEOUT 60)

# --- (b) split sim + controller under stride launch == in-process stride sim ---
add_test(NAME bus_split_run_matches_in_process
         COMMAND ${STRIDE_BUS_ISOLATED} sh ${CMAKE_CURRENT_SOURCE_DIR}/split_run_test.sh
                 $<TARGET_FILE:stride> 8)
set_tests_properties(bus_split_run_matches_in_process PROPERTIES TIMEOUT 90)

# --- (c) stride launch stops all nodes cleanly on SIGINT ---
add_test(NAME bus_launch_stops_on_sigint
         COMMAND ${STRIDE_BUS_ISOLATED} sh ${CMAKE_CURRENT_SOURCE_DIR}/launch_sigint_test.sh
                 $<TARGET_FILE:stride>)
set_tests_properties(bus_launch_stops_on_sigint PROPERTIES TIMEOUT 60)
add_dependencies(bus_test stride jointstate_listener)

# --- stride topic list|echo|hz on a live pair; the sim node's reaction to a killed controller ---
add_test(NAME bus_topic_tools
         COMMAND ${STRIDE_BUS_ISOLATED} sh ${CMAKE_CURRENT_SOURCE_DIR}/topic_tools_test.sh
                 $<TARGET_FILE:stride>)
set_tests_properties(bus_topic_tools PROPERTIES TIMEOUT 60)
add_test(NAME bus_sim_node_controller_lost
         COMMAND ${STRIDE_BUS_ISOLATED} sh ${CMAKE_CURRENT_SOURCE_DIR}/controller_lost_test.sh
                 $<TARGET_FILE:stride>)
set_tests_properties(bus_sim_node_controller_lost PROPERTIES TIMEOUT 60)
add_test(NAME bus_launch_fails_when_a_node_fails
         COMMAND ${STRIDE_BUS_ISOLATED} sh ${CMAKE_CURRENT_SOURCE_DIR}/launch_failure_test.sh
                 $<TARGET_FILE:stride>)
set_tests_properties(bus_launch_fails_when_a_node_fails PROPERTIES TIMEOUT 60)
add_test(NAME bus_bench_dds_smoke
         COMMAND ${STRIDE_BUS_ISOLATED} sh ${CMAKE_CURRENT_SOURCE_DIR}/bench_dds_smoke_test.sh
                 $<TARGET_FILE:stride>)
set_tests_properties(bus_bench_dds_smoke PROPERTIES TIMEOUT 60)
