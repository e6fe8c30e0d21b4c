# The engine's layers (engine/CMakeLists.txt) are enforced by include roots: a file built against engine/control that
# includes a header of engine/sim, above it, must fail to compile. The probe is built only by this test, which passes
# when the compiler reports that header as not found.
add_library(nnm_layering_probe OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/control_includes_sim.cpp)
target_link_libraries(nnm_layering_probe PRIVATE nnm_control)
add_test(NAME engine_layering COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target nnm_layering_probe)
set_tests_properties(engine_layering PROPERTIES LABELS engine
                     PASS_REGULAR_EXPRESSION "engine/sim/simulate\\.hpp: No such file")
