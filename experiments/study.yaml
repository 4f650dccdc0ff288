# The reference study (docs/study.md): open_field under a network model in simulated time, delay
# 0-500 ms x loss 0-50 % on every link, both QoS sets, 10 seeds: 400 runs, all in process.
name: study
scenarios: [scenarios/open_field.yaml]
delay_ms: [0, 100, 200, 300, 500]
loss: [0, 0.1, 0.3, 0.5]
clock: simulated
qos: [reliable, best_effort]
max_time: 120                      # twice the delay-free time to goal (58.1 s)
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
