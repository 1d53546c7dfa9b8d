# local_mapping: the frontend's keyframes and covisibility constraints in the backend's incremental
# optimiser (ORB-SLAM's local mapping, RTAB-Map's local loop closures), the odometry following the
# optimised window. Above frontend and backend, which never depend on each other.
file(GLOB CAIRN_LOCAL_MAPPING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(local_mapping SOURCES ${CAIRN_LOCAL_MAPPING_SOURCES}
  PUBLIC_DEPS cairn::graph cairn::frontend cairn::backend)
