# loop_closure: recognising a revisited place (seed 003). Landmark faces (colour regions of a
# keyframe lifted into 3D with their colour and shape signatures), the place database, candidate
# search, configuration reasoning and geometric verification into loop constraints. No DDS header:
# the batch tools and the tests run it without a network; the services put it on the topics.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d)  # features2d: bag of words
find_package(nanoflann REQUIRED)  # kd-tree over the faces' signatures
# Maximum cliques of the face-consistency graph (PCM's search), libigraph-dev. Through pkg-config:
# Debian's igraph CMake package names the shared BLAS, LAPACK, ARPACK, GLPK, GMP and libxml2 of
# igraph's own build for linking, which would need their -dev packages and would put a second
# BLAS beside OpenBLAS in the programs; the library itself brings them at run time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IGRAPH REQUIRED IMPORTED_TARGET igraph>=0.10)
file(GLOB CAIRN_LOOP_CLOSURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(loop_closure SOURCES ${CAIRN_LOOP_CLOSURE_SOURCES}
  PUBLIC_DEPS cairn::graph cairn::frontend ${OpenCV_LIBS}
  PRIVATE_DEPS nanoflann::nanoflann PkgConfig::IGRAPH)
target_include_directories(cairn_loop_closure SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
