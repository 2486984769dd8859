# error: {file}:2:27: vision.stripe.centre: 'mode': expected centroid or crossings
vision: {stripe: {centre: mode}}
