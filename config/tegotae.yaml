# Tegotae leg controllers (Owaki et al. 2013; Owaki & Ishiguro 2017) on the thesis's model:
#   ros2 run tegotae_controller tegotae_controller --ros-args -p leg:=FL --params-file config/tegotae.yaml
# The papers' robots are not this model, so their numbers do not carry over; these values were chosen once
# (docs/tegotae.md: a 96-trial grid over omega, sigma, L_str, h_sw, h_st from two starts) as the one that kept
# walking 25 s from both starts and through a swap from the thesis's walk, and are kept fixed.
/**:
  ros__parameters:
    omega: 15.7        # rad/s: a 0.40 s cycle without feedback, the thesis's REF period
    sigma: 3.0         # rad/(N s)
    L_str: 0.04        # m
    h_sw: 0.02         # m
    h_st: 0.0          # m: pressing the stance foot down (0.01 m) tipped the model in every case tried
