# Reference walk of thesis Table 4.3 (Sec 4.5.4.3): the leg controllers' parameters.
# ROS 2 parameter file: `ros2 run leg_controller leg_controller --ros-args -p leg:=FL
#   --params-file config/ref.yaml` (installed as share/leg_controller/config/ref.yaml).
# Table 4.3 is the parameter table's defaults (leg_controller/params.py; every value, range
# and unit in docs/interfaces.md), so this file holds only what differs between legs: the
# forelegs' AEP offset. LNG and FST (Sec 5.4) apply on top of it.
leg_controller_HL:
  ros__parameters:
    leg: HL
leg_controller_HR:
  ros__parameters:
    leg: HR
leg_controller_FL:
  ros__parameters:
    leg: FL
    dy_aep: 0.01          # m (forelegs; hind legs 0)
leg_controller_FR:
  ros__parameters:
    leg: FR
    dy_aep: 0.01
