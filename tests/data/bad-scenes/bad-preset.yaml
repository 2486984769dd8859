# error: {file}:3:18: optics.preset: 'photo': expected ideal or realistic
joint: {type: flat}
optics: {preset: photo}
