# error: {file}:3:1: sensr: unknown key (expected one of: sensor, log, capture, vision, robot)
log: {level: info}
sensr: {}
