# One leg's joint command, published by the leg's active controller on /<LEG>/joint_command, once for
# each LegState it answers (the lock-step protocol: docs/interfaces.md). The simulator refuses a command
# with a value out of range or not finite, for another leg, or with a stamp it did not publish.

std_msgs/Header header          # stamp: the stamp of the LegState this command answers; frame_id: empty (joint space)
string<=2 leg                   # FL, FR, HL or HR
JointCommand[3] joints          # hip, knee, ankle
