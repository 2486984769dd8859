# error: {file}:4:37: rt.threads.servo.priority: '120': must be in [1, 99]
rt:
  threads:
    servo: {policy: fifo, priority: 120}
