# error: {file}:3:33: disturbances.dropout.count: '9': must be in [0, 8]
joint: {type: v_groove}
disturbances: {dropout: {count: 9}}
