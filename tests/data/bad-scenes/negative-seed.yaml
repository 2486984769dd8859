# error: {file}:2:7: seed: '-4': expected a non-negative integer
seed: -4
joint: {type: flat}
