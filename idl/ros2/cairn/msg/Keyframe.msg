# rt/cairn/keyframes (ROS 2: /cairn/keyframes); mirrors cairn::msg::dds_::Keyframe_.
std_msgs/Header header            # stamp: capture time; frame_id: the world frame
int32 robot_id
int64 keyframe_id                 # unique per robot
uint64 sequence_number            # per robot, +1 per sample
geometry_msgs/Pose pose_world_keyframe   # T_world_keyframe, the frontend's estimate
LandmarkCluster[] clusters
