# evaluation: accuracy against ground truth and its presentation — trajectory metrics (ATE, RPE),
# decoded-depth error, the frontend's run statistics, the run report (model, HTML, Markdown, SVG
# plots, the landmark picture), and the loop-closure evaluation (true loops, precision and
# recall). Used by the command-line tools, the in-process pipeline's run folder
# (services/nodes/pipeline.h), the benchmarks and the tests; the DDS nodes do not use it.
file(GLOB CAIRN_EVALUATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(evaluation SOURCES ${CAIRN_EVALUATION_SOURCES}
  PUBLIC_DEPS cairn::graph cairn::frontend cairn::local_mapping cairn::loop_closure
              nlohmann_json::nlohmann_json)
