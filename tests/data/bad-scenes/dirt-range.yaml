# error: {file}:5:19: disturbances.dirt.patches[0].s: expected [from, to] with from < to
joint: {type: v_groove}
disturbances:
  dirt:
    patches: [{s: [50, 40], y: [-1, 1]}]
