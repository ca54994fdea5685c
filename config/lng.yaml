# LNG walking pattern (thesis Sec 5.4): REF with a longer swing, T_sw = 0.25 s, plus the
# adjustments Sec 4.6.1 says a longer period needs to keep the walk (Figs 4.10-4.11): the knee/ankle
# stance gains of fore and hind legs (c, Eq 4.17-4.18) and the forelegs' AEP offset, as the search for
# the thesis's target (gamma ~ 0.20, beta in [0.65, 0.70]) found them at T_sw 0.25 s:
# `quadruped experiment fig4_10_adjusted`, results/fig4_10_adjusted.csv (a test checks they agree).
# Without them T_sw = 0.25 s drifts to a pace here (results/fig4_10.csv), as Sec 4.6.1 predicts.
# Use after ref.yaml:  --params-file config/ref.yaml --params-file config/lng.yaml
/**:
  ros__parameters:
    T_sw: 0.25            # s
leg_controller_HL:
  ros__parameters:
    c: 0.32
leg_controller_HR:
  ros__parameters:
    c: 0.32
leg_controller_FL:
  ros__parameters:
    c: 0.36
    dy_aep: 0.02          # m
leg_controller_FR:
  ros__parameters:
    c: 0.36
    dy_aep: 0.02
