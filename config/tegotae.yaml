# Tegotae leg controllers (Owaki et al. 2013; Owaki & Ishiguro 2017) on the thesis's model:
#   ros2 run tegotae_controller tegotae_controller --ros-args -p leg:=FL --params-file config/tegotae.yaml
# The papers' robots are not this model, so their numbers do not carry over; these values were chosen once
# and are kept fixed (docs/tegotae.md): the foot's path (L_str, h_sw, h_st) from a 48-trial grid as the one
# that kept stepping 25 s from two starts; omega and sigma in the walk region `quadruped experiment
# tegotae_gaits` found (results/tegotae_gaits.md), which walked from three starts and after a swap from the
# thesis's walk.
/**:
  ros__parameters:
    omega: 30.0        # rad/s (a 0.21 s cycle without feedback)
    sigma: 0.5         # rad/(N s)
    L_str: 0.04        # m
    h_sw: 0.02         # m
    h_st: 0.0          # m: pressing the stance foot down (0.01 m) tipped the model in every case tried
