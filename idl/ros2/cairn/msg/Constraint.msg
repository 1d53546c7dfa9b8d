# rt/cairn/constraints (ROS 2: /cairn/constraints); mirrors cairn::msg::dds_::Constraint_.
# A relative-pose measurement T_from_to between two keyframes (possibly of two robots).

uint8 KIND_ODOMETRY=0             # consecutive keyframes of one robot
uint8 KIND_LOOP=1                 # a verified loop closure
uint8 KIND_PRIOR=2                # absolute pose: both ends name the same keyframe, pose_from_to is T_world_keyframe

std_msgs/Header header            # stamp: when the `to` keyframe was captured
int32 producer_id                 # the robot (node) whose constraint stream sequence_number counts
int32 from_robot_id
int64 from_keyframe_id
int32 to_robot_id
int64 to_keyframe_id
uint8 kind                        # KIND_*
geometry_msgs/Pose pose_from_to   # T_from_to: pose of keyframe `to` in the frame of keyframe `from`
# 6x6 information (inverse covariance), row-major, tangent order [translation x, y, z, rotation x, y, z]
# (the order of geometry_msgs/PoseWithCovariance): information[6 * row + col]. Symmetric PSD.
float64[36] information
uint64 sequence_number            # of the producer's constraint stream, from 1, +1 per sample
bool fallback                     # a fallback or degenerate estimate (information reflects it)
