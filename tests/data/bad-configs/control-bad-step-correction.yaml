# error: {file}:3:36: control.limits.max_step_correction_mm: '0': must be positive
control:
  limits: {max_step_correction_mm: 0}
