#pragma once
// The meniscus on the window hides the top of a thin floating pile; its draft gives it back.
//
// Water wets the glass and rises on it in a meniscus, a bright line a few mm high just above
// the waterline (the capillary rise on a vertical wetting wall is at most sqrt(2) l_c = 3.8 mm,
// l_c = sqrt(sigma / (rho_w g)) = 2.7 mm for clean water). A floating pile of thickness h
// shows (1 - rho_i / rho_w) h above the water (0.1 h for 900/1000 kg/m^3), so below
// h ~ 20 mm its top lies inside that line: the segmentation joins the line to the pile and
// reads the top at the meniscus. The waterline across the pile is still seen (ice below it is
// seen through the tinted water), and with it the draft z_w - z_b; a floating pile's thickness
// is then draft / (rho_i / rho_w). The draft estimate replaces top - bottom only where the
// measured top lies within the meniscus band above the waterline (and at the line's own
// height, the median over the frame's candidates, not clearly above it) and the measured thickness
// exceeds the floating one by more than `margin_m` (the freeboard is too big to be ice: it is
// the meniscus). Everywhere else (thick piles, piles resting on others, columns whose waterline
// is not seen) top - bottom stands.

#include <vector>

namespace wavetank::video {

struct MeniscusOptions {
  // rho_i / rho_w of the floes (run.yaml floes.density_kg_m3 / water_density_kg_m3; default
  // 900 / 1000: PHYSICS.md gives no density for the tank plastic).
  double density_ratio = 0.9;
  // Highest a meniscus can stand on wetted glass: sqrt(2) x the capillary length of water.
  double band_m = 0.0038;
  // Excess of top - bottom over draft / ratio that counts as a hidden top (about a quarter of
  // a sample: the waterline's own scatter stays below it).
  double margin_m = 0.0004;
  // A top hidden in the line is read at the line's top, so the hidden tops stand at one
  // height above the waterline, the line's: the median over the frame's candidate columns.
  // Tops more than this above it are ice (a rafted floe riding high), not the line.
  double line_tolerance_m = 0.0008;
};

/// Validates the options (InputError naming the field).
void validate(const MeniscusOptions& options);

/// Per column: replaces `top_z_m` by bottom + draft / ratio where the rule above applies.
/// NaN entries are left alone. Returns the number of columns corrected.
int correct_meniscus(std::vector<float>& top_z_m, const std::vector<float>& bottom_z_m,
                     const std::vector<float>& waterline_z_m, const MeniscusOptions& options);

}  // namespace wavetank::video
