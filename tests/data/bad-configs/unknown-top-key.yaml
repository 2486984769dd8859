# error: {file}:3:1: sensr: unknown key (expected one of: sensor, log, vision)
log: {level: info}
sensr: {}
