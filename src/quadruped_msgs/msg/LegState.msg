# One leg as the simulator measured it, every control period (Sec 4.3; its sensors: App. E.2): what its controller reads.
# Published on /<LEG>/leg_state. Joints in the order hip, knee, ankle; angles as App. C defines them
# (the URDF's joint axes: quadruped_description/model.py).

std_msgs/Header header          # stamp: simulation time of the measurement (the command that answers it carries it
                                # back); frame_id: the leg's foot-sensor link (<LEG>_sensor), where f_n is measured
string<=2 leg                   # FL, FR, HL or HR

float64[3] position             # joint angle theta (rad)
float64[3] velocity             # joint speed (rad/s)
float64[3] effort               # torque the joint's actuator applied at the last physics step (N m)
float64 foot_force              # normal force of the ground on the foot f_n (N, >= 0; 0 in the air), App. E.2
