#include "cairn/dds/config.h"

#include <cstdlib>
#include <sstream>

namespace cairn::dds {

std::string LoopbackConfig(const LoopbackOptions& options) {
  // ../shared/notes/dds.md, "Recommended loopback config": the Interfaces, AllowMulticast and
  // ParticipantIndex lines are the minimum for discovery (without multicast and without an
  // automatic participant index the ports are random and peers never meet).
  std::ostringstream xml;
  xml << "<CycloneDDS><Domain Id=\"any\">"
      << "<General>"
      << "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
      << "<AllowMulticast>false</AllowMulticast>"
      << "<MaxMessageSize>" << options.max_message_size_bytes << "B</MaxMessageSize>"
      << "<FragmentSize>" << options.fragment_size_bytes << "B</FragmentSize>"
      << "</General>"
      << "<Discovery>"
      << "<ParticipantIndex>auto</ParticipantIndex>"
      << "<MaxAutoParticipantIndex>" << options.max_auto_participant_index
      << "</MaxAutoParticipantIndex>"
      << "<Peers><Peer address=\"127.0.0.1\"/></Peers>"
      << "</Discovery>"
      << "<Internal><SocketReceiveBufferSize max=\"" << options.socket_receive_buffer_max_mb
      << "MB\"/></Internal>"
      << "</Domain></CycloneDDS>";
  return xml.str();
}

std::string DefaultConfig() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') return uri;
  return LoopbackConfig();
}

}  // namespace cairn::dds
