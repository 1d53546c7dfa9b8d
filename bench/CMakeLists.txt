# Benchmarks (Google Benchmark and whole-process timing drivers). Results go to docs/benchmarks.md.
file(GLOB CAIRN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${CAIRN_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(cairn_${name} ${source})
  target_link_libraries(cairn_${name} PRIVATE cairn::datasets cairn::frontend cairn::store cairn::backend cairn::graph
                        benchmark::benchmark)
  target_compile_definitions(cairn_${name} PRIVATE CAIRN_SHARED_DATASETS_DIR="${CAIRN_SHARED_DATASETS}")
  cairn_target_options(cairn_${name})
endforeach()
# OpenCV's RGB-D odometry (contrib rgbd) as the reference the frontend is measured against.
find_package(OpenCV 4 REQUIRED COMPONENTS rgbd)
target_link_libraries(cairn_odometry_bench PRIVATE opencv_rgbd cairn::evaluation nlohmann_json::nlohmann_json)

# The backend node under load over loopback DDS.
target_link_libraries(cairn_backend_load_bench PRIVATE cairn::nodes nlohmann_json::nlohmann_json)

# Landmark cluster recall on the synthetic sequences, with the breakdown of the misses.
# Registration accuracy by baseline on the real frames.
target_link_libraries(cairn_registration_bench PRIVATE nlohmann_json::nlohmann_json)

# Landmark faces: segmentation purity against the simulator's face ids, the seed's two-visit test.
target_link_libraries(cairn_face_bench PRIVATE cairn::loop_closure nlohmann_json::nlohmann_json)
# Candidate retrieval over 1,000 and 10,000 places.
target_link_libraries(cairn_place_retrieval_bench PRIVATE cairn::loop_closure)

target_link_libraries(cairn_cluster_recall_bench PRIVATE cairn::evaluation nlohmann_json::nlohmann_json)
