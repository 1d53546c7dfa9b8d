// RgbdFrame_ and Keyframe_ conversions (conversions.h).

#include <cstdint>
#include <string>

#include "cairn/dds/conversions.h"
#include "field_check.h"

namespace cairn::dds {

using internal::Borrow;
using internal::BorrowSequence;
using internal::FieldCheck;
using internal::String;

namespace {

// Bytes per pixel of an encoding; 0 for an unknown one.
std::uint64_t ColourBytesPerPixel(const std::string& encoding) {
  if (encoding == "rgb8" || encoding == "bgr8") return 3;
  if (encoding == "mono8") return 1;
  return 0;
}
std::uint64_t DepthBytesPerPixel(const std::string& encoding) {
  if (encoding == "16UC1") return 2;
  if (encoding == "32FC1") return 4;
  return 0;
}

void CheckPositive(const FieldCheck& check, double value, const std::string& field) {
  if (!(check.Finite(value, field) > 0)) check.Fail(field, "must be positive");
}

}  // namespace

Outgoing<msg::RgbdFrame> ToIdl(const RgbdFrameRecord& record) {
  Outgoing<msg::RgbdFrame> out;
  msg::RgbdFrame& m = out.msg;
  m.header = internal::HeaderToIdl(record.header);
  m.robot_id = record.robot;
  m.sequence_number = record.sequence;
  m.width = record.width;
  m.height = record.height;
  m.colour_encoding = Borrow(record.colour_encoding);
  m.depth_encoding = Borrow(record.depth_encoding);
  m.colour = BorrowSequence<dds_sequence_octet>(record.colour);
  m.depth = BorrowSequence<dds_sequence_octet>(record.depth);
  m.depth_scale = record.depth_scale;
  m.fx = record.fx;
  m.fy = record.fy;
  m.cx = record.cx;
  m.cy = record.cy;
  return out;
}

RgbdFrameRecord FromIdl(const msg::RgbdFrame& m) {
  const FieldCheck check("RgbdFrame_");
  RgbdFrameRecord r;
  r.header = check.HeaderFrom(m.header);
  r.robot = m.robot_id;
  r.sequence = check.Sequence(m.sequence_number, "sequence_number");
  if (m.width == 0) check.Fail("width", "is 0");
  if (m.height == 0) check.Fail("height", "is 0");
  r.width = m.width;
  r.height = m.height;
  r.colour_encoding = String(m.colour_encoding);
  r.depth_encoding = String(m.depth_encoding);
  const std::uint64_t colour_bpp = ColourBytesPerPixel(r.colour_encoding);
  if (colour_bpp == 0)
    check.Fail("colour_encoding",
               "unknown encoding \"" + r.colour_encoding + "\" (expected rgb8, bgr8 or mono8)");
  const std::uint64_t depth_bpp = DepthBytesPerPixel(r.depth_encoding);
  if (depth_bpp == 0)
    check.Fail("depth_encoding",
               "unknown encoding \"" + r.depth_encoding + "\" (expected 16UC1 or 32FC1)");
  const std::uint64_t pixels = std::uint64_t{m.width} * m.height;
  if (m.colour._length != pixels * colour_bpp)
    check.Fail("colour", std::to_string(m.colour._length) + " bytes, expected " +
                             std::to_string(pixels * colour_bpp) + " for " +
                             std::to_string(m.width) + "x" + std::to_string(m.height) + " " +
                             r.colour_encoding);
  if (m.depth._length != pixels * depth_bpp)
    check.Fail("depth", std::to_string(m.depth._length) + " bytes, expected " +
                            std::to_string(pixels * depth_bpp) + " for " + std::to_string(m.width) +
                            "x" + std::to_string(m.height) + " " + r.depth_encoding);
  const std::uint8_t* colour = check.Elements(m.colour, "colour");
  const std::uint8_t* depth = check.Elements(m.depth, "depth");
  CheckPositive(check, m.depth_scale, "depth_scale");
  CheckPositive(check, m.fx, "fx");
  CheckPositive(check, m.fy, "fy");
  r.depth_scale = m.depth_scale;
  r.fx = m.fx;
  r.fy = m.fy;
  r.cx = check.Finite(m.cx, "cx");
  r.cy = check.Finite(m.cy, "cy");
  r.colour.assign(colour, colour + m.colour._length);
  r.depth.assign(depth, depth + m.depth._length);
  return r;
}

Outgoing<msg::Keyframe, msg::LandmarkCluster> ToIdl(const KeyframeRecord& record) {
  Outgoing<msg::Keyframe, msg::LandmarkCluster> out;
  out.elements.reserve(record.clusters.size());
  for (const ClusterSummary& c : record.clusters) {
    msg::LandmarkCluster e{};
    e.id = c.id;
    e.centroid = internal::PointToIdl(c.centroid);
    e.extent = internal::Vector3ToIdl(c.extent);
    e.keypoint_count = c.keypoint_count;
    out.elements.push_back(e);
  }
  msg::Keyframe& m = out.msg;
  m.header = internal::HeaderToIdl(record.stamp, kWorldFrameId);
  m.robot_id = record.robot;
  m.keyframe_id = record.keyframe;
  m.sequence_number = record.sequence;
  m.pose_world_keyframe = ToIdl(record.T_world_keyframe);
  m.clusters = BorrowSequence<dds_sequence_cairn_msg_dds__LandmarkCluster_>(out.elements);
  return out;
}

KeyframeRecord FromIdl(const msg::Keyframe& m) {
  const FieldCheck check("Keyframe_");
  KeyframeRecord r;
  r.stamp = check.HeaderFrom(m.header).stamp.ToSeconds();
  r.robot = m.robot_id;
  r.keyframe = m.keyframe_id;
  r.sequence = check.Sequence(m.sequence_number, "sequence_number");
  r.T_world_keyframe = internal::UncheckedPoseFromIdl(m.pose_world_keyframe);
  const msg::LandmarkCluster* clusters = check.Elements(m.clusters, "clusters");
  r.clusters.reserve(m.clusters._length);
  for (std::uint32_t i = 0; i < m.clusters._length; ++i) {
    const msg::LandmarkCluster& e = clusters[i];
    ClusterSummary c;
    c.id = e.id;
    c.centroid = internal::FromIdl(e.centroid);
    c.extent = internal::FromIdl(e.extent);
    c.keypoint_count = e.keypoint_count;
    r.clusters.push_back(c);
  }
  check.Check(Validate(r));
  r.T_world_keyframe.rotation.normalize();
  return r;
}

}  // namespace cairn::dds
