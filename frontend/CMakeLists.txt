# frontend: frames and frame sources (TUM RGB-D, fringe sequences), sensor decoding (three-step
# phase shift, time-of-flight accuracy), keypoints, landmark clusters, registration, odometry. The
# simulator is in datasets/ (which depends on frontend, never the other way round).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d ximgproc)
find_package(opengv REQUIRED)     # three-point rigid transform inside RANSAC
find_package(nanoflann REQUIRED)  # kd-tree for ICP associations and normals
file(GLOB_RECURSE CAIRN_FRONTEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(frontend SOURCES ${CAIRN_FRONTEND_SOURCES}
  PUBLIC_DEPS cairn::graph ${OpenCV_LIBS}
  PRIVATE_DEPS nlohmann_json::nlohmann_json opengv nanoflann::nanoflann)
target_include_directories(cairn_frontend SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
