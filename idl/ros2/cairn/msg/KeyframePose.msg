# One optimised keyframe pose; mirrors cairn::msg::dds_::KeyframePose_.
int32 robot_id
int64 keyframe_id
geometry_msgs/Pose pose_world_keyframe   # T_world_keyframe, optimised
