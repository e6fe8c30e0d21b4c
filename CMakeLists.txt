cmake_minimum_required(VERSION 3.25)
project(nnmlab VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NNM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NNM_SANITIZE_THREAD "Build with ThreadSanitizer (not together with NNM_SANITIZE)" OFF)
option(NNM_BUILD_TESTS "Build tests and benchmarks" ON)
option(NNM_FUZZ "Build only the engine, server/api and the libFuzzer targets of tests/fuzz (clang)" OFF)
# Each target in unity batches of 8 files, which parse and instantiate Eigen, Beast and GoogleTest once a batch: a clean
# `./nnmlab test` builds four configurations on two cores (file by file it took 2.5x as long for the tests). OFF builds
# file by file, e.g. to find a file that misses an include.
option(NNM_UNITY_BUILD "Compile each target in batches of 8 source files" ON)
if(NNM_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_compile_options(-Wall -Wextra -Werror)
if(NNM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NNM_FUZZ)
  # The libraries get coverage hooks only; each fuzz target links libFuzzer's main (-fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NNM_SANITIZE_THREAD)
  if(NNM_SANITIZE)
    message(FATAL_ERROR "NNM_SANITIZE_THREAD and NNM_SANITIZE cannot be combined: ThreadSanitizer excludes AddressSanitizer")
  endif()
  # gcc 12 warns that TSan does not model atomic_thread_fence, which Boost.Asio's signal handling uses: a warning about
  # the tool, not the code, so it must not stop the build (a race it hides would show on the surrounding accesses).
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # the URDF's numbers, read strictly
find_package(Threads REQUIRED)

add_subdirectory(engine)
add_subdirectory(server)
if(NNM_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
elseif(NNM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
