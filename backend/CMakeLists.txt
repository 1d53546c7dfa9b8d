# backend: the pose-graph optimiser: residuals, chordal initialisation, batch and incremental
# optimisers (Ceres, CHOLMOD), Cairn's sparse Levenberg-Marquardt for 2D graphs.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# Debian's Ceres links ATLAS' generic BLAS (libf77blas); OpenBLAS goes on the link line ahead of Ceres,
# so CHOLMOD's supernodal dgemm/dsyrk/dtrsm resolve to its tuned kernels (2x faster factorisation).
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
# CHOLMOD runs OpenMP loops; the backend sets their thread count (linear_algebra_threads.h).
find_package(OpenMP REQUIRED COMPONENTS CXX)
file(GLOB CAIRN_BACKEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(backend SOURCES ${CAIRN_BACKEND_SOURCES}
  PUBLIC_DEPS cairn::graph
  PRIVATE_DEPS BLAS::BLAS OpenMP::OpenMP_CXX Ceres::ceres ${CHOLMOD_LIBRARY})
target_include_directories(cairn_backend PRIVATE ${CHOLMOD_INCLUDE_DIR})
