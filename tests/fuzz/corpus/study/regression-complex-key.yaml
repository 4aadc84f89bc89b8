directions: {heading_deg: [180], pitch_deg: [0]}
? [a, b]
: 1
