%YAML:1.0
---
# Side-window camera of the Clarkson flume: PLACEHOLDER geometry, not a measured calibration.
# Made by 'w%YAML:1.0
---
# Sidavetank synth video' (960x420, ideal lens, wine-winddow x ow camera o