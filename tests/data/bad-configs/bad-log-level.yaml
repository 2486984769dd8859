# error: {file}:2:14: log.level: 'loud': expected one of trace, debug, info, warn, error, critical, off
log: {level: loud}
