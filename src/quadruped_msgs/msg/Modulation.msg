# The ascending coordination's inputs to one foreleg's controller (Sec 5.3, Eq 5.2-5.4), published on
# /<LEG>/modulation (FL, FR) for each phase state of the hind legs it reads; zero when it has nothing to add.

std_msgs/Header header          # stamp: the stamp of the leg states this modulation answers; frame_id: empty
string<=2 leg                   # FL or FR: the leg it modulates

float64 omega_mod               # added to the oscillator's angular frequency omega^ (rad/s), Eq 5.4
float64 chi_mod                 # added to the stance-exit threshold chi^ (N), Eq 5.2-5.3
