# server/api: JSON <-> engine types, shared by the CLI and the HTTP server.
file(GLOB NNM_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/*.cpp)
add_library(nnm_api STATIC ${NNM_API_SOURCES})
target_link_libraries(nnm_api PUBLIC nnm_engine)

# The nnm command line: thin subcommands over server/api and the engine.
file(GLOB NNM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(nnm ${NNM_CLI_SOURCES})
target_link_libraries(nnm PRIVATE nnm_api)
