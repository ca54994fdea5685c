# One joint's setpoint and gains for the simulator's PD law (Eq 4.12):
#   torque = stiffness * (position - theta) + damping * (velocity - theta_dot) + effort
# (ros2_control's command interfaces position / velocity / effort; the gains as Quad-SDK's MotorCommand has them)

float64 position                # angle setpoint theta^ (rad)
float64 velocity                # speed setpoint theta^_dot (rad/s)
float64 stiffness               # K_P (N m / rad), in [0, 1000]
float64 damping                 # K_D (N m s / rad), in [0, 20]
float64 effort                  # feed-forward torque (N m), in [-50, 50]
