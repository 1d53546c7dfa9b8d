cmake_minimum_required(VERSION 3.16)
project(cairn VERSION 0.1.0 DESCRIPTION "Factor-graph SLAM backend service" LANGUAGES C CXX)  # C: the idlc-generated type support

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAIRN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CAIRN_BUILD_BENCHMARKS "Build the benchmarks in bench/" ON)
option(CAIRN_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CairnCompilerOptions)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED COMPONENTS SuiteSparse)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(SQLite3 REQUIRED)                  # store/: the graph store
find_package(CycloneDDS 0.10 REQUIRED CONFIG)   # idl/ and the DDS nodes in services/
include(CairnStaticSolverStack)                  # the cairn program's link (services/)

# Where the tests and benchmarks look for the shared benchmark data (never copied into the tree).
set(CAIRN_SHARED_DATASETS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/datasets" CACHE PATH
    "Folder with the shared public datasets (posegraph/, rgbd/); tests skip when absent")

add_subdirectory(graph)
add_subdirectory(backend)
add_subdirectory(store)
add_subdirectory(frontend)
add_subdirectory(local_mapping)
add_subdirectory(loop_closure)
add_subdirectory(datasets)
add_subdirectory(evaluation)
add_subdirectory(idl)
add_subdirectory(services)

if(CAIRN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(CAIRN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# ---- exported CMake package: find_package(cairn) gives every module: cairn::graph, cairn::backend,
# cairn::store, cairn::frontend, cairn::local_mapping, cairn::loop_closure, cairn::datasets,
# cairn::evaluation, cairn::dds, cairn::nodes ----
include(CMakePackageConfigHelpers)
install(EXPORT cairnTargets NAMESPACE cairn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cairn)
configure_package_config_file(cmake/cairnConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cairnConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cairn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cairnConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cairnConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cairnConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cairn)
