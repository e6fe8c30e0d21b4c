# Server tests: unit tests of the server's parts, and API / WebSocket / restart / load tests against `nnm serve`
# started as a subprocess on a free loopback port.
add_library(nnm_server_test_support STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/support/server_process.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/clients.cpp)
target_link_libraries(nnm_server_test_support PUBLIC nnm_net nlohmann_json::nlohmann_json GTest::gtest)
target_include_directories(nnm_server_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(nnm_server_test_support PUBLIC
  NNM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NNM_BINARY="$<TARGET_FILE:nnm>" NNM_BUILD_DIR="${PROJECT_BINARY_DIR}")

# Every test_*.cpp but the load test in one executable (one link), each test still its own ctest process.
file(GLOB NNM_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM NNM_SERVER_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/test_load.cpp)
add_executable(server_tests ${NNM_SERVER_TESTS} ${PROJECT_SOURCE_DIR}/tests/support/test_main.cpp)
target_link_libraries(server_tests PRIVATE nnm_server nnm_server_test_support GTest::gtest)
add_dependencies(server_tests nnm)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS server TIMEOUT 300)

# The load test alone: its latency figures mean little with other tests competing for the two cores.
add_executable(test_load ${CMAKE_CURRENT_SOURCE_DIR}/test_load.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_main.cpp)
target_link_libraries(test_load PRIVATE nnm_server nnm_server_test_support GTest::gtest)
add_dependencies(test_load nnm)
add_test(NAME server_load COMMAND test_load)
set_tests_properties(server_load PROPERTIES LABELS "server;load" TIMEOUT 300 RUN_SERIAL TRUE)
