# error: {file}:3:21: control.kp[1]: expected 3 elements, found 2
control:
  kp: [[0.5, 0, 0], [0, 0.5], [0, 0, 0.5]]
