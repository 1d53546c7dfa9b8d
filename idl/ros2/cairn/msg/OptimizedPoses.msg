# rt/cairn/optimized_poses (ROS 2: /cairn/optimized_poses); mirrors cairn::msg::dds_::OptimizedPoses_.
# Every optimised keyframe pose after one backend update (whole, not a delta). Published reliable,
# transient-local, keep-last 1: subscribe with the same durability to get the latest at once.
std_msgs/Header header            # frame_id: the world frame
uint64 graph_revision             # increases with every update
KeyframePose[] poses
