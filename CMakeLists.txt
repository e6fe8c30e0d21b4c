cmake_minimum_required(VERSION 3.25)
project(nnmlab VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NNM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NNM_BUILD_TESTS "Build tests and benchmarks" ON)

add_compile_options(-Wall -Wextra -Werror)
if(NNM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(Threads REQUIRED)

add_subdirectory(engine)
add_subdirectory(server)
if(NNM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
