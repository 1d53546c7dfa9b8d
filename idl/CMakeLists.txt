# idl: Cairn's DDS message types, compiled with Cyclone's idlc at build time into one STATIC
# library (cairn::idl). The generated .c is compiled once, here: the idlc INTERFACE target is linked
# PRIVATE (it would otherwise add its sources to every consumer), its include dir is PUBLIC.
# idlc_generate comes with find_package(CycloneDDS) (top level); idlc itself is in cyclonedds-tools.

# Every output depends on every listed file, so the included cairn_ros_base.idl is tracked too.
idlc_generate(TARGET cairn_idl_generated
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/cairn_ros_base.idl ${CMAKE_CURRENT_SOURCE_DIR}/cairn_msgs.idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  DEFAULT_EXTENSIBILITY final)

add_library(cairn_idl STATIC)
add_library(cairn::idl ALIAS cairn_idl)
set_target_properties(cairn_idl PROPERTIES EXPORT_NAME idl POSITION_INDEPENDENT_CODE ON
                      LINKER_LANGUAGE C)
# BUILD_INTERFACE: the generated target exists only in the build tree (and must not be exported).
target_link_libraries(cairn_idl PRIVATE $<BUILD_INTERFACE:cairn_idl_generated>
                      PUBLIC CycloneDDS::ddsc)
target_include_directories(cairn_idl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cairn/idl>)

install(TARGETS cairn_idl EXPORT cairnTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cairn_ros_base.h ${CMAKE_CURRENT_BINARY_DIR}/cairn_msgs.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cairn/idl)
