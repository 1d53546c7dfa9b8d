#include "cairn/graph/keyframe_records.h"

namespace cairn {

const char* ToString(StreamKind kind) {
  switch (kind) {
    case StreamKind::kKeyframes:
      return "keyframes";
    case StreamKind::kConstraints:
      return "constraints";
  }
  return "unknown";
}

}  // namespace cairn
