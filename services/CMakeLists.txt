# services: the `cairn` command-line program (and, later, the DDS nodes).
#   cairn         graph tools (optimize, graph-sim, eval, report, graph-demo): graph, backend,
#                 evaluation's trajectory parts and the graph simulator of datasets; OpenCV is not
#                 loaded (docs/programs.md)
#   cairn-sensor  sensor tools (synth, decode, odometry, landmarks, node, run, demo, loops): + frontend,
#                 datasets, nodes, OpenCV; `cairn synth ...` execs it
add_subdirectory(dds)  # cairn::dds, the C++ layer over Cyclone DDS
add_subdirectory(nodes)  # cairn::nodes, the backend and frontend nodes
set(CAIRN_CLI_COMMON cli/terminal.cpp cli/run_app.cpp cli/heap_pages.cpp)
add_executable(cairn cli/main.cpp ${CAIRN_CLI_COMMON} cli/optimize_command.cpp
  cli/graph_sim_command.cpp cli/eval_command.cpp cli/demo_command.cpp cli/report_command.cpp)
target_link_libraries(cairn PRIVATE cairn::evaluation cairn::backend cairn::datasets cairn::graph
                      CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
# cairn::evaluation and cairn::datasets bring OpenCV (through cairn::frontend) for the parts only
# cairn-sensor calls (graph-sim takes only the graph simulator's objects from the static
# cairn::datasets); --as-needed keeps the shared libraries that nothing in cairn refers to out of
# its start-up (tests/cli/programs_cli_test.cpp checks it).
target_link_options(cairn PRIVATE LINKER:--as-needed)
if(CAIRN_STATIC_SOLVER_STACK_ENABLED)
  # The archives (cmake/CairnStaticSolverStack.cmake) come right after cairn's own libraries and
  # ahead of the shared ones that cairn::backend brings, so they resolve the solver's symbols;
  # --as-needed then drops the shared libraries nothing refers to any more. libstdc++ goes in too
  # (its symbols are the loader's largest relocation work left). docs/process_tuning.md.
  target_link_libraries(cairn PRIVATE ${CAIRN_STATIC_SOLVER_STACK_LIBRARIES})
  target_link_options(cairn PRIVATE -static-libstdc++)
endif()

add_executable(cairn-sensor cli/sensor_main.cpp ${CAIRN_CLI_COMMON} cli/synth_command.cpp
  cli/decode_command.cpp cli/odometry_command.cpp
  cli/landmarks_command.cpp cli/node_command.cpp cli/shutdown_signals.cpp
  cli/node_frontend_command.cpp cli/run_command.cpp cli/pipeline_command.cpp
  cli/demo_pipeline_command.cpp cli/loops_command.cpp)
target_link_libraries(cairn-sensor PRIVATE cairn::evaluation cairn::nodes cairn::datasets cairn::frontend cairn::graph CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(cairn cairn-sensor)

foreach(target cairn cairn-sensor)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  cairn_target_options(${target})
endforeach()
install(TARGETS cairn cairn-sensor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
