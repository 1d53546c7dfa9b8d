# services/nodes: cairn::nodes, the DDS nodes (backend, frontend) as classes, so that `cairn node`
# runs one per process, and the pipeline (pipeline.h) that runs both in one process, still over DDS,
# and writes a run folder (`cairn run` / `cairn demo`).
file(GLOB CAIRN_NODES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(nodes SOURCES ${CAIRN_NODES_SOURCES}
  PUBLIC_DEPS cairn::dds cairn::store cairn::backend cairn::frontend cairn::graph
  PRIVATE_DEPS cairn::evaluation nlohmann_json::nlohmann_json Threads::Threads)
