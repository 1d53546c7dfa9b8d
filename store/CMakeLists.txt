# store: the backend service's durable graph store (SQLite, WAL) and its core without DDS (the
# graph service: validation, sequence tracking, the incremental optimiser of cairn::backend).
file(GLOB CAIRN_STORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(store SOURCES ${CAIRN_STORE_SOURCES}
  PUBLIC_DEPS cairn::backend cairn::graph
  PRIVATE_DEPS SQLite::SQLite3)
