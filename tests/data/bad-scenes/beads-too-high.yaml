# error: {file}:2:65: joint.beads.fill: '7.5': beads must stay below the groove edges (fill < depth - root_face)
joint: {type: multi_pass, depth: 8, root_face: 1, beads: {fill: 7.5}}
