# error: {file}:4:4: YAML syntax: end of map flow not found
sensor:
  image: {width: 768, height: 576
log: {}
