# libFuzzer targets (preset fuzz: clang, ASan+UBSan). Each is also a ctest test that fuzzes for NNM_FUZZ_SECONDS from
# its seed corpus (corpus/<target>, only read: new inputs go to the build tree) with the dictionary dict/<target>.dict.
# `./nnmlab test` runs them 15 s with seed 1, so that a green CI stays green on a slower machine (the same inputs,
# fewer of them); `./nnmlab fuzz SECONDS` runs them longer with seed 0 (libFuzzer picks one).
set(NNM_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz target runs as a ctest test")
set(NNM_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the ctest runs (0: a new one each run)")

add_library(nnm_fuzz_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cpp)
target_link_libraries(nnm_fuzz_support PUBLIC nnm_api)
target_compile_definitions(nnm_fuzz_support PRIVATE NNM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# nnm_add_fuzz_target(NAME MAX_LEN SOURCES...): the executable NAME from tests/fuzz/NAME.cpp and SOURCES, and its ctest
# test, with inputs up to MAX_LEN bytes. A finding's input is written to findings/NAME/ in the build tree.
function(nnm_add_fuzz_target name max_len)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE nnm_fuzz_support)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(scratch_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(findings ${CMAKE_CURRENT_BINARY_DIR}/findings/${name})
  file(MAKE_DIRECTORY ${scratch_corpus} ${findings})
  add_test(NAME ${name}
           COMMAND ${name} -max_total_time=${NNM_FUZZ_SECONDS} -seed=${NNM_FUZZ_SEED} -timeout=10 -rss_limit_mb=2048
                   -max_len=${max_len} -print_final_stats=1 -artifact_prefix=${findings}/
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict ${scratch_corpus} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  math(EXPR test_timeout "${NNM_FUZZ_SECONDS} + 120")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${test_timeout}
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
endfunction()

# A model file and its URDF: the David-like arm's pair is 5.5 kB.
nnm_add_fuzz_target(fuzz_model_loader 16384)
nnm_add_fuzz_target(fuzz_rest_body 4096)
nnm_add_fuzz_target(fuzz_scenario_file 4096)
nnm_add_fuzz_target(fuzz_ws_message 1024 ${PROJECT_SOURCE_DIR}/server/ws/client_message.cpp)
