# What one leg controller did this control period: its phase, its oscillator and its thresholds
# (the phase oscillator and transitions of Sec 4.4; the coordination of Sec 5.3 reads it).
# Published by the active controller on /<LEG>/phase_state with the stamp of the LegState it answers.

std_msgs/Header header          # stamp: the stamp of the LegState this phase state answers; frame_id: <LEG>_sensor
string<=2 leg                   # FL, FR, HL or HR

bool stance                     # true in stance, false in swing
bool touchdown                  # true on the period where swing -> stance happened (foot contact, Sec 4.4.3)
bool liftoff                    # true on the period where stance -> swing happened (f_n < chi, Sec 4.4.3)
float64 phi                     # oscillator phase (rad), Eq 4.3 / 4.7
float64 omega                   # oscillator angular frequency in use (rad/s), Eq 4.3
float64 f_n                     # foot normal force the controller used (N)
float64 chi                     # stance-exit threshold in use, chi^ + chi_mod (N), Eq 5.2-5.3
float64 f_n_lo                  # f_n at the last lift-off (N), Eq 5.4
float64 chi_hat                 # nominal threshold chi^ in force (N)
float64 omega_hat               # nominal angular frequency omega^ in force (rad/s), Eq 4.1
float64 phi_aep                 # phase at the end of swing phi^_AEP in force (rad), Eq 4.2
