# error: {file}:3:20: control.limits.action: 'stop': expected clip or hold
control:
  limits: {action: stop}
