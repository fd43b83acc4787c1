%YAML:1.0
furrow_preset: 1
factor: "5B-3R-3G"
kind: linear
weights_rgb: [ -3., -3., 5. ]
offset: 0.
range: clamp
threshold: "local:9x9:1.5"
morphology: open-close
morph_kernel_px: 7
