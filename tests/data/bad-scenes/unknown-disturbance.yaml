# error: {file}:3:16: disturbances.rain: unknown key (expected one of: arc, spatter, smoke, reflection, dirt, scrap, dropout)
joint: {type: v_groove}
disturbances: {rain: {}}
