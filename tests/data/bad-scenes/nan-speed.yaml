# error: {file}:3:17: motion.speed: '.nan': must be a finite number
joint: {type: flat}
motion: {speed: .nan}
