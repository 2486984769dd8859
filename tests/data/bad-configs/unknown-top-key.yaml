# error: {file}:3:1: sensr: unknown key (expected one of: sensor, log, capture, vision, robot, control, rt, status, weld)
log: {level: info}
sensr: {}
