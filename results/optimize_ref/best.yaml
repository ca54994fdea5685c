# quadruped optimize: thesis, target 0.185 m/s, survives 4 N at each leg's swing onset
# (trial 22 of runs/opt_ref/study.db (results/optimize_ref/trials.csv here): value 0.3676, speed 0.185 m/s, CoT 0.368). On top of the REF pattern:
#   quadruped trial --out DIR --pattern results/optimize_ref/best.yaml
leg_controller_HL:
  ros__parameters:
    T_sw: 0.217313
    beta: 0.646389
    L_str: 0.08157
    c: 1.542562
leg_controller_FL:
  ros__parameters:
    T_sw: 0.217313
    beta: 0.646389
    L_str: 0.08157
    c: 1.542562
leg_controller_HR:
  ros__parameters:
    T_sw: 0.217313
    beta: 0.646389
    L_str: 0.08157
    c: 1.542562
leg_controller_FR:
  ros__parameters:
    T_sw: 0.217313
    beta: 0.646389
    L_str: 0.08157
    c: 1.542562
