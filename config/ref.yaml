# Reference walk of thesis Table 4.3 (Sec 4.5.4.3): the leg controllers' parameters.
# ROS 2 parameter file: `ros2 run leg_controller leg_controller --ros-args -p leg:=FL
#   --params-file config/ref.yaml`. "/**" holds what the four legs share; each
# leg_controller_<LEG> section what differs. Keys: leg_controller/params.py.
/**:
  ros__parameters:
    T_sw: 0.15            # s
    beta: 0.75
    H: 0.18               # m
    L_str: 0.10           # m
    dy_aep: 0.0           # m (hind legs)
    chi: 10.0             # N
    kp_stance: [40.0, 20.0, 10.0]   # hip, knee, ankle (N m/rad)
    kd_stance: [0.56, 0.40, 0.28]   # (N m s/rad)
    kp_swing: [20.0, 10.0, 5.0]
    kd_swing: [0.40, 0.28, 0.20]
    c: 1.0
leg_controller_HL:
  ros__parameters:
    leg: HL
leg_controller_HR:
  ros__parameters:
    leg: HR
leg_controller_FL:
  ros__parameters:
    leg: FL
    dy_aep: 0.01          # m (forelegs)
leg_controller_FR:
  ros__parameters:
    leg: FR
    dy_aep: 0.01
