# The simulator's parameters (quadruped_sim/params.py): App. E timing and contact.
simulator:
  ros__parameters:
    mode: lockstep
    physics_step: 0.0005      # s, h_p
    control_period: 0.002     # s, h_c
    torque_limit: 20.0        # N m
    contact_stiffness: 30000.0  # N/m
    contact_damping: 2000.0     # N s/m
    friction: 1.0
    terrain: "{type: flat}"
