# services/nodes: cairn::nodes, the DDS nodes (backend, frontend) as classes, so that `cairn node`
# runs one per process and `cairn run` / `cairn demo` run them in one process, still over DDS.
file(GLOB CAIRN_NODES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(nodes SOURCES ${CAIRN_NODES_SOURCES}
  PUBLIC_DEPS cairn::dds cairn::store cairn::backend cairn::frontend cairn::graph
  PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
