# loop_closure: recognising a revisited place (seed 003). Landmark faces (colour regions of a
# keyframe lifted into 3D with their colour and shape signatures), the place database, candidate
# search, configuration reasoning and geometric verification into loop constraints. No DDS header:
# the batch tools and the tests run it without a network; the services put it on the topics.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
file(GLOB CAIRN_LOOP_CLOSURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
cairn_add_module(loop_closure SOURCES ${CAIRN_LOOP_CLOSURE_SOURCES}
  PUBLIC_DEPS cairn::graph cairn::frontend ${OpenCV_LIBS})
target_include_directories(cairn_loop_closure SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
