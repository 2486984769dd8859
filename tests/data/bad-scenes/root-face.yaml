# error: {file}:2:46: joint.root_face: '8': root face must be smaller than the groove depth
joint: {type: v_groove, depth: 8, root_face: 8}
