study: [1, 2]
drum: 7
run: {frames_per_revolution: -3}
