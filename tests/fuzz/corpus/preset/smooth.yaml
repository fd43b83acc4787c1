%YAML:1.0
---
furrow_preset: 1
factor: "3R+2G-4B"
kind: linear
weights_rgb: [ 3., 2., -4. ]
offset: 0.
range: clamp
threshold: otsu
morphology: none
morph_kernel_px: 5
flatten_light_sigma_px: 16.
smooth_sigma_px: 0.5
