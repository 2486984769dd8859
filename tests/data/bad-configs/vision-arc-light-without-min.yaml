# error: {file}:2:55: vision.preprocess.arc_light: 'true': needs temporal_min: true (the minimum vets the frames)
vision: {preprocess: {temporal_min: false, arc_light: true}}
