# error: {file}:3:1: log: duplicate key
log: {level: info}
log: {level: debug}
