# datasets: what the project ships to run without downloads. The simulator (synthetic rubble scenes,
# renderer, depth-sensor models with their noise, the structured-light rig's fringe simulation,
# camera trajectories, sequences written in the TUM layout) and the synthetic pose-graph
# benchmarks; the scene files in synthetic/. Depends on frontend (Frame, cameras, the rig) and graph.
file(GLOB_RECURSE CAIRN_DATASETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(datasets SOURCES ${CAIRN_DATASETS_SOURCES}
  PUBLIC_DEPS cairn::frontend cairn::graph
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
