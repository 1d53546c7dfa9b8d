# Summary of one landmark cluster of a keyframe, in the keyframe's camera frame; mirrors
# cairn::msg::dds_::LandmarkCluster_.
uint32 id                         # unique within the keyframe
geometry_msgs/Point centroid      # metres
geometry_msgs/Vector3 extent      # axis-aligned size along x, y, z, metres (>= 0)
uint32 keypoint_count             # 2D keypoints inside the cluster boundary
