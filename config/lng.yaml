# LNG walking pattern (thesis Sec 5.4): REF with a longer swing. Use after ref.yaml:
#   --params-file config/ref.yaml --params-file config/lng.yaml
/**:
  ros__parameters:
    T_sw: 0.25            # s
