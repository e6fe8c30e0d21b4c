# server/api: JSON <-> engine types, shared by the CLI and the HTTP server.
file(GLOB NNM_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/*.cpp)
add_library(nnm_api STATIC ${NNM_API_SOURCES})
target_link_libraries(nnm_api PUBLIC nnm_engine)
# The fuzz build needs nothing past server/api (no Boost, SQLite or assimp).
if(NNM_FUZZ)
  return()
endif()

# `nnm design` under mpirun / srun (server/cluster): Open MPI's C API, the design's tasks as exact JSON.
find_package(MPI REQUIRED COMPONENTS C)
file(GLOB NNM_CLUSTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cluster/*.cpp)
add_library(nnm_cluster STATIC ${NNM_CLUSTER_SOURCES})
target_link_libraries(nnm_cluster PUBLIC nnm_engine nlohmann_json::nlohmann_json PRIVATE MPI::MPI_C Threads::Threads)
# The C API only: mpi.h would otherwise pull in the deprecated C++ bindings, which MPI::MPI_C does not link.
target_compile_definitions(nnm_cluster PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

# The command line's option parser and output files, also `nnm serve`'s and `nnm import`'s (server/app).
add_library(nnm_cli_options STATIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/options.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_file.cpp)
target_link_libraries(nnm_cli_options PUBLIC nnm_engine)

# The nnm command line: thin subcommands over server/api and the engine.
file(GLOB NNM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM NNM_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/options.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_file.cpp)
add_executable(nnm ${NNM_CLI_SOURCES})
target_link_libraries(nnm PRIVATE nnm_api nnm_cluster nnm_cli_options)

# The server of `nnm serve` (server/http, ws, jobs, store, assets, app): Boost.Beast, SQLite, assimp.
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(SQLite3 REQUIRED)
find_package(assimp REQUIRED)
# Uploaded mesh zips (server/app/zip_extract.cpp).
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)

# Boost.Asio and Boost.Beast compiled once, for the server and the tests' clients.
add_library(nnm_net STATIC ${CMAKE_CURRENT_SOURCE_DIR}/http/separate_compilation.cpp)
target_compile_definitions(nnm_net PUBLIC BOOST_ASIO_SEPARATE_COMPILATION BOOST_BEAST_SEPARATE_COMPILATION BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(nnm_net PUBLIC Boost::system Threads::Threads)

file(GLOB NNM_SERVER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/http/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ws/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/jobs/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/assets/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
list(REMOVE_ITEM NNM_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/http/separate_compilation.cpp)
add_library(nnm_server STATIC ${NNM_SERVER_SOURCES})
target_link_libraries(nnm_server PUBLIC nnm_api nnm_net nnm_cli_options SQLite::SQLite3 assimp::assimp PkgConfig::MINIZIP)
target_compile_definitions(nnm_server PRIVATE NNM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# docs/openapi.json built in (GET /api/openapi.json): the served contract is the one in the repository, never a copy.
set(NNM_OPENAPI_SOURCE ${PROJECT_SOURCE_DIR}/docs/openapi.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${NNM_OPENAPI_SOURCE})
file(READ ${NNM_OPENAPI_SOURCE} NNM_OPENAPI_JSON)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/app/openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)
target_sources(nnm_server PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp)
target_link_libraries(nnm PRIVATE nnm_server)
