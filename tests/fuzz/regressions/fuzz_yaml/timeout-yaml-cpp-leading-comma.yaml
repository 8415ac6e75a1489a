, 5, 6, 7, ¿8]
  fill.volume_ratio: [1, 1/3, 1/2, 2, 3, 1/4, 4, 5]
  run.revolutions: [1, 2, 3, 1e300]
