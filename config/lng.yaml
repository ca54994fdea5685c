# LNG walking pattern (thesis Sec 5.4): REF with a longer swing, T_sw = 0.25 s, plus the
# adjustments Sec 4.6.1 says a longer period needs to keep the walk (Fig 4.11):
#  - knee/ankle stance gains ~ 1/T_tot^2: c = c_ref (T_ref / T_tot)^2 = 1.1 (0.408 / 0.63)^2 = 0.46
#    (Fig 4.11(b) caption: c_ref = 1.1, T_ref = 0.408 s; T_tot = 0.63 s is LNG's period, Sec 5.2.3);
#  - dy_AEP of the forelegs linear in the period: 0.01 m (Table 4.3, T_tot 0.40 s) x 0.63 / 0.40 = 0.016 m.
# Without them T_sw = 0.25 s drifts to a pace here (gamma 0.09), as Sec 4.6.1 predicts.
# Use after ref.yaml:  --params-file config/ref.yaml --params-file config/lng.yaml
/**:
  ros__parameters:
    T_sw: 0.25            # s
    c: 0.46
leg_controller_FL:
  ros__parameters:
    dy_aep: 0.016         # m
leg_controller_FR:
  ros__parameters:
    dy_aep: 0.016
