# services: the `cairn` command-line program (and, later, the DDS nodes).
#   cairn         graph tools (optimize, graph-sim, eval, demo): graph + backend, no OpenCV
#   cairn-sensor  sensor tools (synth, decode): + frontend/OpenCV; `cairn synth` execs it
add_subdirectory(dds)  # cairn::dds, the C++ layer over Cyclone DDS
set(CAIRN_CLI_COMMON cli/terminal.cpp cli/run_app.cpp)
add_executable(cairn cli/main.cpp ${CAIRN_CLI_COMMON} cli/optimize_command.cpp
  cli/graph_sim_command.cpp cli/eval_command.cpp cli/demo_command.cpp cli/svg_plot.cpp
  cli/trajectory_plots.cpp cli/report_command.cpp cli/report_model.cpp cli/report_html.cpp
  cli/report_markdown.cpp)
target_link_libraries(cairn PRIVATE cairn::backend cairn::graph CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)

add_executable(cairn-sensor cli/sensor_main.cpp ${CAIRN_CLI_COMMON} cli/synth_command.cpp
  cli/decode_command.cpp cli/odometry_command.cpp
  cli/landmarks_command.cpp)
target_link_libraries(cairn-sensor PRIVATE cairn::frontend cairn::graph CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(cairn cairn-sensor)

foreach(target cairn cairn-sensor)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  cairn_target_options(${target})
endforeach()
install(TARGETS cairn cairn-sensor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
