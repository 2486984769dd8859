# Square butt joint, 1.5 mm gap, 0.3 mm mismatch. During welding: arc glow, spatter, smoke, reflections, dirty patches, sensor noise.
name: butt_welding
seed: 2
frames: 50
joint: {type: butt, gap: 1.5, thickness: 6, mismatch: 0.3}
path: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}
motion: {speed: 10, fps: 25, start: 20}
optics: {fwhm_px: 3.0, peak: 200, speckle: 0.15, background: 6, gradient: [0.005, 0.01], shot_noise: 0.3, read_noise: 1.5}
disturbances:
  arc: {behind: 25, intensity: 400, radius: 2, halo_radius: 12, halo_intensity: 60, flicker: 0.3}
  spatter: {count: 12, length_px: 18, intensity: 300}
  smoke: {density: 0.25, veil: 30}
  reflection: {ratio: 0.25}
  dirt: {patches_per_m: 15, length: [3, 10], reflectance: 0.1}
