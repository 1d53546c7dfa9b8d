# One GoogleTest executable per module; each test is registered with CTest by gtest_discover_tests.
include(GoogleTest)

function(cairn_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(cairn_${name}_tests ${sources})
  target_include_directories(cairn_${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cairn_${name}_tests PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock
                        GTest::gtest_main)
  target_compile_definitions(cairn_${name}_tests PRIVATE
    CAIRN_SHARED_DATASETS_DIR="${CAIRN_SHARED_DATASETS}"
    CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAIRN_BINARY="$<TARGET_FILE:cairn>")
  cairn_target_options(cairn_${name}_tests)
  # Each test carries its suite's name as a CTest label (`ctest -L frontend`).
  gtest_discover_tests(cairn_${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${name})
endfunction()

cairn_add_test_suite(graph LIBS cairn::graph)
cairn_add_test_suite(backend LIBS cairn::backend cairn::datasets cairn::graph)
cairn_add_test_suite(store LIBS cairn::store cairn::backend cairn::graph)
# The frontend's tests run it on synthetic frames (cairn::datasets); the library itself never
# depends on datasets.
cairn_add_test_suite(frontend LIBS cairn::frontend cairn::evaluation cairn::datasets cairn::graph nlohmann_json::nlohmann_json)
cairn_add_test_suite(datasets LIBS cairn::datasets cairn::frontend cairn::graph nlohmann_json::nlohmann_json)
cairn_add_test_suite(local_mapping LIBS cairn::local_mapping cairn::datasets cairn::graph)
cairn_add_test_suite(loop_closure LIBS cairn::loop_closure cairn::datasets cairn::frontend cairn::graph)
cairn_add_test_suite(evaluation LIBS cairn::evaluation cairn::datasets cairn::graph)
cairn_add_test_suite(dds LIBS cairn::dds cairn::graph)
cairn_add_test_suite(cli LIBS cairn::evaluation cairn::backend cairn::datasets cairn::graph nlohmann_json::nlohmann_json)
cairn_add_test_suite(nodes LIBS cairn::nodes cairn::datasets cairn::dds cairn::store cairn::backend cairn::graph
                     nlohmann_json::nlohmann_json)
foreach(suite cairn_cli_tests cairn_datasets_tests cairn_nodes_tests)  # they run the built programs
  if(TARGET ${suite})
    add_dependencies(${suite} cairn cairn-sensor)
  endif()
endforeach()

# The DDS tests start a helper process (tests/dds/helper/) for their cross-process cases.
if(TARGET cairn_dds_tests)
  add_executable(cairn_dds_test_helper dds/helper/dds_test_helper.cpp)
  target_include_directories(cairn_dds_test_helper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cairn_dds_test_helper PRIVATE cairn::dds)
  cairn_target_options(cairn_dds_test_helper)
  add_dependencies(cairn_dds_tests cairn_dds_test_helper)
  target_compile_definitions(cairn_dds_tests PRIVATE
    CAIRN_DDS_TEST_HELPER="$<TARGET_FILE:cairn_dds_test_helper>")
endif()

# The backend tests exercise internal residual headers and need Ceres directly.
if(TARGET cairn_backend_tests)
  target_link_libraries(cairn_backend_tests PRIVATE Ceres::ceres)
  target_include_directories(cairn_backend_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()
# The graph store tests write foreign and future-version database files with SQLite itself.
if(TARGET cairn_store_tests)
  target_link_libraries(cairn_store_tests PRIVATE SQLite::SQLite3)
endif()
