# FST walking pattern (thesis Sec 5.4): REF with a lower duty ratio. Use after ref.yaml:
#   --params-file config/ref.yaml --params-file config/fst.yaml
/**:
  ros__parameters:
    beta: 0.60
