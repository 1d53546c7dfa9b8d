# services/dds: cairn::dds, a small C++17 RAII layer over Cyclone DDS's C API (participant, topic,
# writer, reader with loans, waitset, QoS profiles, loopback configuration) and the conversions
# between the IDL messages (cairn::idl) and Cairn's types. The core libraries never see DDS.
cairn_add_module(dds
  SOURCES src/error.cpp src/entity.cpp src/participant.cpp src/qos.cpp src/config.cpp
          src/waitset.cpp src/records.cpp src/conversions_common.cpp src/conversions_sensor.cpp
          src/conversions_graph.cpp src/conversions_status.cpp
  PUBLIC_DEPS cairn::idl cairn::graph CycloneDDS::ddsc)
