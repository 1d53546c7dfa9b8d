# rt/cairn/rgbd (ROS 2: /cairn/rgbd). One registered RGB-D frame; mirrors cairn::msg::dds_::RgbdFrame_
# in idl/cairn_msgs.idl field for field (same names, types and order). Change both or neither.
#
# colour and depth: row-major, no row padding, width x height pixels each.
# colour_encoding: "rgb8", "bgr8" (3 bytes/pixel) or "mono8" (1).
# depth_encoding: "16UC1" (uint16 little-endian; metres = value / depth_scale; 0 = no depth) or
#                 "32FC1" (float32 metres, little-endian; 0 or NaN = no depth).
# depth_scale: raw depth units per metre for 16UC1 (TUM RGB-D: 5000); 1 for 32FC1.
# fx, fy, cx, cy: pinhole intrinsics in pixels, distortion already removed.
std_msgs/Header header
int32 robot_id
uint64 sequence_number
uint32 width
uint32 height
string colour_encoding
string depth_encoding
byte[] colour
byte[] depth
float64 depth_scale
float64 fx
float64 fy
float64 cx
float64 cy
