# error: {file}:2:1: joint: required key is missing
seed: 3
