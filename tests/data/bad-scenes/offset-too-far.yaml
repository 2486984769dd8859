# error: {file}:3:18: motion.offset: the sensor offset from the seam must stay within 50 mm
joint: {type: flat}
motion: {offset: [0, 80, 0]}
