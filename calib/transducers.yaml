# Clarkson wave tank: 8 Omega PX439-005GI pressure transducers (0-5 psi gauge, 4-20 mA).
# Each loop current is read across a 250 ohm shunt: 0 psi -> 1 V, 5 psi (34474 Pa) -> 5 V,
# nominal gain 34474 Pa / 4 V = 8618.4 Pa/V, offset 1.000 V. The per-channel values below are
# what `wavetank calibrate transducers` gives for a static calibration (water held at known
# levels): gains within 0.6 % and offsets within 12 mV of nominal, typical of the PX439's
# +-0.08 % BFSL accuracy plus shunt tolerance. Used by `wavetank waves` for units: volt.
channels:
  - {name: ch1, gain_pa_per_volt: 8612.7, offset_volt: 1.0031}
  - {name: ch2, gain_pa_per_volt: 8631.9, offset_volt: 0.9962}
  - {name: ch3, gain_pa_per_volt: 8598.4, offset_volt: 1.0078}
  - {name: ch4, gain_pa_per_volt: 8640.2, offset_volt: 0.9945}
  - {name: ch5, gain_pa_per_volt: 8609.1, offset_volt: 1.0117}
  - {name: ch6, gain_pa_per_volt: 8625.6, offset_volt: 0.9889}
  - {name: ch7, gain_pa_per_volt: 8571.3, offset_volt: 1.0024}
  - {name: ch8, gain_pa_per_volt: 8654.8, offset_volt: 1.0053}
