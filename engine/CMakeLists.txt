# Every .cpp below engine/ belongs to the one engine library.
file(GLOB_RECURSE NNM_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(nnm_engine STATIC ${NNM_ENGINE_SOURCES})
target_include_directories(nnm_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnm_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::URDFDOM Threads::Threads)

# SUNDIALS (CVODES with forward sensitivities, dense linear algebra) for engine/sundials.
find_library(NNM_SUNDIALS_CVODES sundials_cvodes REQUIRED)
find_library(NNM_SUNDIALS_NVECSERIAL sundials_nvecserial REQUIRED)
find_library(NNM_SUNDIALS_SUNMATRIXDENSE sundials_sunmatrixdense REQUIRED)
find_library(NNM_SUNDIALS_SUNLINSOLDENSE sundials_sunlinsoldense REQUIRED)
target_link_libraries(nnm_engine PUBLIC ${NNM_SUNDIALS_CVODES} ${NNM_SUNDIALS_NVECSERIAL}
                      ${NNM_SUNDIALS_SUNMATRIXDENSE} ${NNM_SUNDIALS_SUNLINSOLDENSE})
