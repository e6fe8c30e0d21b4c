# The engine's folders form a stack, each a static library that links only folders below it:
#
#   sim
#   control, design
#   modes
#   plant, inspect
#   dynamics
#   model
#   elastic, sundials, ode, metrics
#   common
#
# Each folder's headers are reachable as engine/<folder>/... only through its own include root (build/engine/layers/
# <folder>/engine/<folder> links to the folder), which a target sees only by linking that folder: an include of a
# folder above or beside fails to compile ("No such file"), it does not just link. tests/layering checks that it does.

# NLopt (the design's local polish) and Boost.Random's Sobol sequence (headers only) for engine/design.
find_package(NLopt REQUIRED)
find_package(Boost 1.74 REQUIRED)

# SUNDIALS (CVODE's BDF from libsundials_cvodes, its dense matrix) for engine/sundials, which the tests and benchmarks
# use as an independent integrator beside engine/ode; the linear solver is our own.
find_library(NNM_SUNDIALS_CVODES sundials_cvodes REQUIRED)
find_library(NNM_SUNDIALS_NVECSERIAL sundials_nvecserial REQUIRED)
find_library(NNM_SUNDIALS_SUNMATRIXDENSE sundials_sunmatrixdense REQUIRED)

# nnm_engine_layer(<folder> [LINKS targets...]): the library nnm_<folder> of engine/<folder>/*.cpp.
function(nnm_engine_layer folder)
  cmake_parse_arguments(PARSE_ARGV 1 LAYER "" "" "LINKS")
  set(include_root ${CMAKE_CURRENT_BINARY_DIR}/layers/${folder})
  file(MAKE_DIRECTORY ${include_root}/engine)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${include_root}/engine/${folder} SYMBOLIC)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(nnm_${folder} STATIC ${sources})
  target_include_directories(nnm_${folder} PUBLIC ${include_root})
  target_link_libraries(nnm_${folder} PUBLIC Eigen3::Eigen ${LAYER_LINKS})
  # The optimised engine file by file: in unity batches gcc inlined differently in the hot loops (ESP tracking's RTF
  # 4 % lower). The sanitizer and fuzz builds, whose speed nobody measures, batch it.
  if(NOT (NNM_SANITIZE OR NNM_SANITIZE_THREAD OR NNM_FUZZ))
    set_target_properties(nnm_${folder} PROPERTIES UNITY_BUILD OFF)
  endif()
endfunction()

nnm_engine_layer(common)
nnm_engine_layer(elastic LINKS nnm_common)
nnm_engine_layer(sundials LINKS nnm_common ${NNM_SUNDIALS_CVODES} ${NNM_SUNDIALS_NVECSERIAL}
                 ${NNM_SUNDIALS_SUNMATRIXDENSE})
# GCC vectorises the N_Vector, matrix and LU kernels' short loops (4n + 2 entries) despite their remainder.
set_source_files_properties(sundials/nvector_ops.cpp common/dense_lu.cpp sundials/dense_matrix.cpp
                            PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>)
nnm_engine_layer(ode LINKS nnm_common)
nnm_engine_layer(metrics LINKS nnm_common)
nnm_engine_layer(model LINKS nnm_elastic nlohmann_json::nlohmann_json PkgConfig::URDFDOM PkgConfig::TINYXML)
nnm_engine_layer(dynamics LINKS nnm_model)
nnm_engine_layer(inspect LINKS nnm_dynamics)
nnm_engine_layer(plant LINKS nnm_dynamics)
nnm_engine_layer(modes LINKS nnm_plant Threads::Threads)
nnm_engine_layer(control LINKS nnm_modes)
nnm_engine_layer(design LINKS nnm_modes NLopt::nlopt Boost::headers)
nnm_engine_layer(sim LINKS nnm_control nnm_metrics nnm_ode)

# The whole engine for server/ and tests/, which include their own headers by path from the project root.
add_library(nnm_engine INTERFACE)
target_link_libraries(nnm_engine INTERFACE nnm_sim nnm_inspect nnm_design)
target_include_directories(nnm_engine INTERFACE ${PROJECT_SOURCE_DIR})
