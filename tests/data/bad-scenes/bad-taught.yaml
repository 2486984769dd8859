# error: {file}:3:18: motion.taught: 'wander': expected follow or straight
joint: {type: flat}
motion: {taught: wander}
