# Square butt joint, 2 mm gap over a backing bar: the stripe steps down into the gap. Clean stripe, straight seam.
name: butt_backing
seed: 1
frames: 50
joint: {type: butt, gap: 2, thickness: 4, backing: true}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200}
