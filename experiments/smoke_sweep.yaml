# The sweep the integration test runs: 4 runs of open_field.
name: smoke_sweep
scenarios: [scenarios/open_field.yaml]
loss: [0, 0.3]
qos: [reliable, best_effort]
seeds: [1]
