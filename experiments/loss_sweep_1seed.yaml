name: loss_sweep_1seed
scenarios: [scenarios/open_field.yaml, scenarios/corridor.yaml]   # relative to the current directory, else to this file's directory (or its parent)
loss: [0, 0.05, 0.1, 0.2, 0.3, 0.5]     # Bernoulli loss on every link (from: any, to: any)
qos: [reliable, best_effort]
seeds: [1]                               # one repetition: the README figures (loss_sweep.yaml has 3)
link: {from: any, to: any}               # optional: which link gets the loss
max_time: 300                            # optional: accepted; herd run has no flag to pass it on
