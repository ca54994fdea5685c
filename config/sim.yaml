# The simulator's parameters (`ros2 run quadruped_sim simulator --ros-args --params-file
# config/sim.yaml`; installed as share/quadruped_sim/config/sim.yaml). The defaults are the
# thesis's App. E timing (h_p 0.5 ms, h_c 2 ms) and ground contact (3.0e4 N/m, 2.0e3 N s/m),
# declared once in quadruped_sim/params.py and listed in docs/interfaces.md; this file sets
# what a trial chooses.
# `joints: erp_cfm` (the default) gives App. E.2's soft joints: "the computation of the constraining forces
# associated to predefined constraints or collisions involves two parameters: ERP and CFM" (docs/deviations.md,
# "Soft joints"); `joints: rigid` gives PyBullet's exact joints, the default until 2026-12.
simulator:
  ros__parameters:
    mode: lockstep
    terrain: "{type: flat}"
