# error: {file}:3:1: sensr: unknown key (expected one of: sensor, log, capture, robot)
log: {level: info}
sensr: {}
