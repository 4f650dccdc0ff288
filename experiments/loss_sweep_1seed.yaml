name: loss_sweep_1seed
scenarios: [scenarios/open_field.yaml, scenarios/corridor.yaml]   # relative to the current directory, else to this file's directory (or its parent)
loss: [0, 0.05, 0.1, 0.2, 0.3, 0.5]     # Bernoulli loss on the wire, every link; loss 0 runs in-process (docs/sweeps.md)
qos: [reliable, best_effort]
seeds: [1]                               # one repetition (loss_sweep.yaml has 3): 24 runs
link: {from: any, to: any}               # optional: which link gets the loss
max_time: 300                            # simulated s: each run's simulation.max_time (it ends there, not reached)
