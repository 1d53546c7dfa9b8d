# evaluation: accuracy against ground truth and its presentation — trajectory metrics (ATE, RPE),
# decoded-depth error, the frontend's run statistics, and the run report (model, HTML, Markdown,
# SVG plots). Read by the command-line tools, the benchmarks and the tests; no production code
# path depends on it.
file(GLOB CAIRN_EVALUATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(evaluation SOURCES ${CAIRN_EVALUATION_SOURCES}
  PUBLIC_DEPS cairn::graph cairn::frontend nlohmann_json::nlohmann_json)
