find_package(GTest REQUIRED)
include(GoogleTest)

# The ThreadSanitizer build runs the server's tests only (the engine computes on one thread per job).
option(NNM_TESTS_SERVER_ONLY "Only the server's tests" OFF)
if(NNM_TESTS_SERVER_ONLY)
  add_subdirectory(server)
  return()
endif()
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)

# Test data beside the project (../shared/fixtures); tests skip, saying so, when it is absent.
set(NNM_SHARED_FIXTURES "${PROJECT_SOURCE_DIR}/../shared/fixtures")

# Helpers shared by tests and benchmarks (the KDL reference built from urdfdom, DOP853's monodromy).
add_library(nnm_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/kdl_from_urdf.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/support/child_process.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/support/reference_monodromy.cpp)
target_link_libraries(nnm_test_support PUBLIC nnm_engine nnm_sundials PkgConfig::OROCOS_KDL)
target_include_directories(nnm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Every tests/engine/test_*.cpp goes into one GoogleTest executable: one link instead of one per file (each link of
# the engine with ASan and debug info took about 20 s), and ctest still runs each test in its own process.
file(GLOB NNM_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_*.cpp)
add_executable(engine_tests ${NNM_ENGINE_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cpp)
# nnm_api: scenario files go through server/api/simulation_json (test_sim_scenarios).
target_link_libraries(engine_tests PRIVATE nnm_engine nnm_api nnm_test_support GTest::gtest PkgConfig::OROCOS_KDL)
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(engine_tests PRIVATE
  NNM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NNM_SHARED_FIXTURES="${NNM_SHARED_FIXTURES}")
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS engine)

# The dashboard in a real browser: Debian's chromium driven by playwright-core (web/node_modules, `npm ci` in web/)
# against `nnm serve` on a free port; screenshots of each state in web-screenshots/.
add_test(NAME web_dashboard COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/web/dashboard_test.mjs
         --nnm $<TARGET_FILE:nnm> --out ${CMAKE_CURRENT_BINARY_DIR}/web-screenshots)
set_tests_properties(web_dashboard PROPERTIES LABELS browser TIMEOUT 900 RUN_SERIAL TRUE)

# docs/model.schema.json against every shipped model file, the README's examples and broken variants (ajv from
# web/node_modules).
add_test(NAME model_schema COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/schema/model_schema_test.mjs)
set_tests_properties(model_schema PROPERTIES LABELS schema)

add_subdirectory(server)
add_subdirectory(layering)
# Benchmarks measure the optimised build only.
if(NOT NNM_SANITIZE)
  add_subdirectory(bench)
endif()
