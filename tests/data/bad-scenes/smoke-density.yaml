# error: {file}:3:33: disturbances.smoke.density: '1.5': must be in [0, 0.95]
joint: {type: v_groove}
disturbances: {smoke: {density: 1.5}}
