# Server tests: unit tests of the server's parts, and API / WebSocket / restart / load tests against `nnm serve`
# started as a subprocess on a free loopback port.
add_library(nnm_server_test_support STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/support/server_process.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/clients.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/answer_log.cpp)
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
# The plain build checks the API contract: every answer the server tests receive is logged (support/answer_log.hpp)
# and then validated against docs/openapi.json and docs/ws.schema.json (ajv from web/node_modules).
if(NNM_SANITIZE OR NNM_SANITIZE_THREAD)
  gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS server TIMEOUT 300)
else()
  set(NNM_API_ANSWERS ${CMAKE_CURRENT_BINARY_DIR}/api_answers)
  add_test(NAME api_answers_clear COMMAND ${CMAKE_COMMAND} -E rm -rf ${NNM_API_ANSWERS})
  set_tests_properties(api_answers_clear PROPERTIES FIXTURES_SETUP api_answers_fresh)
  gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS server TIMEOUT 300
    ENVIRONMENT NNM_API_ANSWERS=${NNM_API_ANSWERS} FIXTURES_SETUP api_answers FIXTURES_REQUIRED api_answers_fresh)
  add_test(NAME api_contract COMMAND node ${PROJECT_SOURCE_DIR}/tests/schema/api_contract_test.mjs ${NNM_API_ANSWERS})
  set_tests_properties(api_contract PROPERTIES LABELS "server;schema" FIXTURES_REQUIRED api_answers)
endif()

# The load test alone: its latency figures mean little with other tests competing for the two cores.
add_executable(test_load ${CMAKE_CURRENT_SOURCE_DIR}/test_load.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_main.cpp)
target_link_libraries(test_load PRIVATE nnm_server nnm_server_test_support GTest::gtest)
add_dependencies(test_load nnm)
add_test(NAME server_load COMMAND test_load)
set_tests_properties(server_load PROPERTIES LABELS "server;load" TIMEOUT 300 RUN_SERIAL TRUE)
