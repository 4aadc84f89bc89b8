name: x
? [a, b]
: 1
path: {heading_deg: 180}
