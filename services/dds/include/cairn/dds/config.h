#pragma once
// Cyclone DDS configurations for Cairn's nodes and tests (../shared/notes/dds.md, section 2).

#include <string>

namespace cairn::dds {

struct LoopbackOptions {
  // Largest UDP datagram and fragment size, bytes (fragment <= message <= 65507, UDP's limit).
  // Larger than Cyclone's defaults so that an RGB-D frame (about 1.5 MB at 640x480) goes in few
  // datagrams; fine on loopback only, since 64 KB datagrams would fragment on a 1500-byte MTU link.
  int max_message_size_bytes = 65000;
  int fragment_size_bytes = 62000;
  // Upper bound on the socket receive buffer ("max", not "min": a minimum the kernel cannot give
  // makes participant creation fail). Megabytes, > 0.
  int socket_receive_buffer_max_mb = 8;
  // Participants (processes) per domain on this host, >= 1 (Cyclone's default is 9).
  int max_auto_participant_index = 32;
};

// A configuration that keeps all traffic on the loopback interface: interface lo, no multicast,
// automatic participant index, the peer 127.0.0.1, and the sizes above. Suitable for
// Participant's config or CYCLONEDDS_URI; valid for any domain id.
std::string LoopbackConfig(const LoopbackOptions& options = {});

// The configuration a node uses when none is given: CYCLONEDDS_URI if it is set and not empty,
// else LoopbackConfig() (never Cyclone's built-in default, which would pick a multicast
// interface such as eth0).
std::string DefaultConfig();

}  // namespace cairn::dds
