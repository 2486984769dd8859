# error: {file}:3:33: disturbances.spatter.count: '9000': must be in [0, 500]
joint: {type: v_groove}
disturbances: {spatter: {count: 9000}}
